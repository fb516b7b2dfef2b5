#include "io/text_frame.hpp"

#include <vector>

namespace chutepost {
namespace {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) {
    return {};
  }
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> words(std::string_view s) {
  std::vector<std::string> out;
  std::string_view fields[64];
  const std::size_t n = split_fields(s, fields, 64);
  if (n > 64) {
    // more than 64 columns: split the slow way
    std::size_t p = 0;
    while (p < s.size()) {
      p = s.find_first_not_of(" \t\r", p);
      if (p == std::string_view::npos) {
        break;
      }
      const auto q = std::min(s.find_first_of(" \t\r", p), s.size());
      out.emplace_back(s.substr(p, q - p));
      p = q;
    }
    return out;
  }
  for (std::size_t k = 0; k < n; ++k) {
    out.emplace_back(fields[k]);
  }
  return out;
}

std::string_view value_line(ByteSource &src, std::string_view item) {
  std::string_view line;
  if (!src.next_line(line)) {
    throw TruncatedFrame(src.path(), src.line_number() + 1, false,
                         "the value of ITEM: " + std::string(item), "end of file");
  }
  return line;
}

void read_box(ByteSource &src, std::string_view flags_text, FrameHeader &h) {
  auto flags = words(flags_text);
  if (flags.size() >= 3 && flags[0] == "xy") {
    h.box.triclinic = true;
    flags.erase(flags.begin(), flags.begin() + 3);
  }
  for (int d = 0; d < 3; ++d) {
    // without flags (old dumps) the box is taken as periodic in x and y only
    h.box.periodic[d] = flags.size() == 3 ? flags[d].find('p') != std::string::npos : d < 2;
  }
  for (int d = 0; d < 3; ++d) {
    std::string_view fields[4];
    const std::string_view line = value_line(src, "BOX BOUNDS");
    const std::size_t n = split_fields(line, fields, 4);
    const std::size_t want = h.box.triclinic ? 3 : 2;
    if (n != want) {
      throw InputError(src.path(), src.line_number(), false,
                       std::to_string(want) + " numbers (box bounds)", quoted(line));
    }
    h.box.lo[d] = parse_double(fields[0], src, "box lower bound");
    h.box.hi[d] = parse_double(fields[1], src, "box upper bound");
    if (!(h.box.hi[d] > h.box.lo[d])) {
      throw InputError(src.path(), src.line_number(), false, "upper bound > lower bound",
                       quoted(line));
    }
  }
}

} // namespace

std::string quoted(std::string_view text) {
  constexpr std::size_t kMax = 60;
  std::string out;
  out.reserve(kMax + 5);
  out.push_back('\'');
  out.append(text.substr(0, kMax));
  if (text.size() > kMax) {
    out.append("...");
  }
  out.push_back('\'');
  return out;
}

bool read_text_header(ByteSource &src, std::string_view data_item, std::string_view count_item,
                      FrameHeader &h) {
  h = FrameHeader{};
  h.file = src.path();
  bool started = false, have_step = false, have_count = false, have_box = false;
  std::uint64_t count_line = 0;
  std::string_view line;
  std::string pending; // a line read ahead while skipping an unknown item
  std::string current; // owns `line` when it came from `pending`
  const std::string_view other = data_item == "ATOMS" ? "ENTRIES" : "ATOMS";
  for (;;) {
    if (!pending.empty()) {
      current = std::move(pending);
      pending.clear();
      line = current;
    } else if (!src.next_line(line)) {
      if (!started) {
        return false;
      }
      throw TruncatedFrame(src.path(), src.line_number() + 1, false, "the rest of the frame header",
                           "end of file");
    }
    const std::string_view t = trim(line);
    if (t.empty()) {
      continue;
    }
    if (t.substr(0, 5) != "ITEM:") {
      throw InputError(src.path(), src.line_number(), false,
                       started ? "an 'ITEM: ...' line"
                               : "'ITEM: TIMESTEP' (a LAMMPS/LIGGGHTS text dump)",
                       quoted(t));
    }
    if (!started) {
      started = true;
      h.line = src.line_number();
    }
    const std::string item(trim(t.substr(5)));
    if (item == "TIMESTEP") {
      h.step = parse_integer(trim(value_line(src, item)), src, "timestep");
      have_step = true;
    } else if (item == count_item) {
      const auto n = parse_integer(trim(value_line(src, item)), src, "number of atoms");
      if (n < 0) {
        throw InputError(src.path(), src.line_number(), false, "a count >= 0", std::to_string(n));
      }
      h.count = static_cast<std::uint64_t>(n);
      count_line = src.line_number();
      have_count = true;
    } else if (item.rfind("BOX BOUNDS", 0) == 0) {
      read_box(src, std::string_view(item).substr(10), h);
      have_box = true;
    } else if (item.rfind(data_item, 0) == 0) {
      if (!have_step || !have_count || !have_box) {
        throw InputError(src.path(), src.line_number(), false,
                         "ITEM: TIMESTEP, ITEM: " + std::string(count_item) +
                             " and ITEM: BOX BOUNDS before ITEM: " + std::string(data_item),
                         "ITEM: " + std::string(data_item) + " without them");
      }
      h.columns = words(std::string_view(item).substr(data_item.size()));
      if (h.columns.empty()) {
        throw InputError(src.path(), src.line_number(), false,
                         "column names after ITEM: " + std::string(data_item), "none");
      }
      // every row needs at least a character and a separator per column: a count the
      // rest of the file cannot hold is refused here, before anything is allocated
      const std::uint64_t room = src.most_bytes_left() / (2 * h.columns.size());
      if (h.count > room) {
        throw InputError(src.path(), count_line, false,
                         "a count the rest of the file can hold (at most " + std::to_string(room) +
                             " rows of " + std::to_string(h.columns.size()) + " columns)",
                         std::to_string(h.count));
      }
      return true;
    } else if (item.rfind(other, 0) == 0 ||
               item == (other == "ATOMS" ? "NUMBER OF ATOMS" : "NUMBER OF ENTRIES")) {
      throw InputError(
          src.path(), src.line_number(), false,
          "a " + std::string(data_item == "ATOMS" ? "dump custom (atom)" : "dump local") + " file",
          "ITEM: " + item + " (a " + (data_item == "ATOMS" ? "local" : "custom/atom") + " dump)");
    } else if (item == "TIME") {
      h.time = parse_double(trim(value_line(src, item)), src, "time");
      h.has_time = true;
    } else {
      // optional item (UNITS, LABEL, ...): skip its value line(s) up to the next ITEM
      std::string_view v;
      while (src.next_line(v)) {
        if (trim(v).substr(0, 5) == "ITEM:") {
          pending = std::string(v);
          break;
        }
      }
    }
  }
}

} // namespace chutepost

#include "io/contact_dump.hpp"

#include <algorithm>

#include "io/errors.hpp"
#include "io/text_frame.hpp"

namespace chutepost {
namespace {

struct Group {
  const char *keyword;
  int width;
  int ContactLayout::*slot;
};

// The order in which LIGGGHTS 3.8.0 writes the groups (LIGGGHTS-NOTES; checked on a
// dump of this project: force_normal + force_tangential = force).
const Group kGroups[] = {
    {"pos", 6, &ContactLayout::pos},
    {"vel", 6, &ContactLayout::vel},
    {"id", 3, &ContactLayout::id},
    {"force", 3, &ContactLayout::force},
    {"force_normal", 3, &ContactLayout::force_normal},
    {"force_tangential", 3, &ContactLayout::force_tangential},
    {"torque", 3, &ContactLayout::torque},
    {"contactArea", 1, &ContactLayout::contact_area},
    {"delta", 1, &ContactLayout::delta},
    {"contactPoint", 3, &ContactLayout::contact_point},
};

constexpr std::size_t kMaxColumns = 64;

} // namespace

const std::vector<std::string> &default_pair_keywords() {
  static const std::vector<std::string> k{
      "pos", "id", "force", "force_normal", "force_tangential", "delta", "contactPoint"};
  return k;
}

const std::vector<std::string> &default_wall_keywords() {
  static const std::vector<std::string> k{"pos", "vel", "id", "force"};
  return k;
}

ContactLayout contact_layout(const std::vector<std::string> &keywords, bool wall) {
  ContactLayout layout;
  layout.wall = wall;
  for (const auto &k : keywords) {
    layout.keywords += (layout.keywords.empty() ? "" : " ") + k;
    const bool known = std::any_of(std::begin(kGroups), std::end(kGroups),
                                   [&](const Group &g) { return k == g.keyword; });
    if (!known) {
      if (k == "history" || k == "heatFlux") {
        throw UsageError("contact keyword '" + k +
                         "': its columns' count or position is not known; dump without it");
      }
      throw UsageError("unknown contact keyword '" + k +
                       "' (known: pos vel id force force_normal force_tangential torque "
                       "contactArea delta contactPoint)");
    }
  }
  int col = 0;
  for (const auto &g : kGroups) {
    if (std::find(keywords.begin(), keywords.end(), g.keyword) != keywords.end()) {
      layout.*g.slot = col;
      col += g.width;
    }
  }
  layout.ncols = static_cast<std::size_t>(col);
  if (layout.id < 0 || layout.force < 0 || (layout.pos < 0 && !wall)) {
    throw UsageError("contact keywords '" + layout.keywords +
                     "': need at least pos, id and force to compute stresses");
  }
  if (wall && layout.pos < 0) {
    throw UsageError("wall contact keywords '" + layout.keywords +
                     "': need pos (contact point, centre)");
  }
  return layout;
}

ContactDumpReader::ContactDumpReader(const std::string &path, ContactLayout layout)
    : src_(path), layout_(std::move(layout)) {}

bool ContactDumpReader::next(ContactFrame &f) {
  if (!read_text_header(src_, "ENTRIES", "NUMBER OF ENTRIES", f.header)) {
    return false;
  }
  if (f.header.columns.size() != layout_.ncols) {
    throw InputError(src_.path(), src_.line_number(), false,
                     std::to_string(layout_.ncols) + " columns (contact keywords '" +
                         layout_.keywords + "')",
                     std::to_string(f.header.columns.size()));
  }
  const std::size_t n = f.header.count;
  const ContactLayout &L = layout_;
  f.is_wall = L.wall;
  f.has_contact_point = L.wall || L.contact_point >= 0;
  f.has_delta = L.delta >= 0;
  f.id_i.resize(n);
  f.id_j.resize(n);
  f.pos_i.resize(n);
  f.pos_j.resize(n);
  f.force.resize(n);
  f.contact_point.resize(f.has_contact_point ? n : 0);
  f.delta.resize(f.has_delta ? n : 0);
  std::string_view fields[kMaxColumns];
  std::string_view line;
  for (std::size_t c = 0; c < n; ++c) {
    if (!src_.next_line(line)) {
      throw TruncatedFrame(src_.path(), src_.line_number() + 1, false,
                           std::to_string(n) + " contact lines (frame of step " +
                               std::to_string(f.header.step) + ")",
                           "end of file after " + std::to_string(c));
    }
    if (src_.unterminated()) {
      throw TruncatedFrame(src_.path(), src_.line_number(), false, "a complete line",
                           "the file ending inside it (frame of step " +
                               std::to_string(f.header.step) + ")");
    }
    const std::size_t nf = split_fields(line, fields, kMaxColumns);
    if (nf != L.ncols) {
      throw InputError(src_.path(), src_.line_number(), false, std::to_string(L.ncols) + " fields",
                       line.substr(0, 5) == "ITEM:"
                           ? "the next ITEM after " + std::to_string(c) + " contacts"
                           : std::to_string(nf));
    }
    auto num = [&](int k) { return parse_double(fields[k], src_, "contact value"); };
    auto vec = [&](int k) { return std::array<double, 3>{num(k), num(k + 1), num(k + 2)}; };
    f.force[c] = vec(L.force);
    if (L.wall) {
      // wall/gran/local: pos = contact point, particle centre; id = mesh, triangle, atom
      f.contact_point[c] = vec(L.pos);
      f.pos_i[c] = vec(L.pos + 3);
      f.pos_j[c] = f.contact_point[c];
      f.id_i[c] = parse_integer(fields[L.id + 2], src_, "atom id");
      f.id_j[c] = -1;
    } else {
      f.pos_i[c] = vec(L.pos);
      f.pos_j[c] = vec(L.pos + 3);
      f.id_i[c] = parse_integer(fields[L.id], src_, "atom id i");
      f.id_j[c] = parse_integer(fields[L.id + 1], src_, "atom id j");
      if (L.contact_point >= 0) {
        f.contact_point[c] = vec(L.contact_point);
      }
    }
    if (L.delta >= 0) {
      f.delta[c] = num(L.delta);
    }
  }
  return true;
}

} // namespace chutepost

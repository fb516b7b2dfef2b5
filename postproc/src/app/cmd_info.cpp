// chutepost info: what a set of dump files holds (frames, steps, atoms or entries,
// columns, box), from the headers alone: data lines are counted, not parsed. With
// --check, atom dumps are also read value by value by the reader `profiles` uses, so
// that info refuses what profiles would refuse (a NaN, a word where a number belongs,
// steps that do not increase).
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>

#include "app/commands.hpp"
#include "app/inputs.hpp"
#include "io/atom_dump.hpp"
#include "io/dump_series.hpp"
#include "io/errors.hpp"
#include "io/text_frame.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

struct FileInfo {
  std::string kind;
  std::uint64_t frames = 0;
  std::int64_t first = 0, last = 0;
  FrameHeader head; // of the first frame
};

// "ATOMS" or "ENTRIES", from the count item of the first frame.
std::string text_kind(const std::string &path) {
  ByteSource src(path, 1 << 16);
  std::string_view line;
  for (int n = 0; n < 40 && src.next_line(line); ++n) {
    if (line.find("NUMBER OF ENTRIES") != std::string_view::npos) {
      return "ENTRIES";
    }
    if (line.find("NUMBER OF ATOMS") != std::string_view::npos) {
      return "ATOMS";
    }
  }
  throw InputError(path, src.line_number(), false,
                   "a LAMMPS/LIGGGHTS text dump (ITEM: NUMBER OF ATOMS or ENTRIES)",
                   "neither in the first lines");
}

FileInfo scan_text(const std::string &path) {
  const std::string item = text_kind(path);
  FileInfo info;
  info.kind = item == "ATOMS" ? "atoms (text)" : "local (text)";
  ByteSource src(path);
  FrameHeader h;
  while (read_text_header(src, item, "NUMBER OF " + item, h)) {
    std::string_view line;
    for (std::uint64_t i = 0; i < h.count; ++i) {
      if (!src.next_line(line)) {
        throw TruncatedFrame(path, src.line_number() + 1, false,
                             std::to_string(h.count) + " data lines",
                             "end of file after " + std::to_string(i));
      }
    }
    if (info.frames++ == 0) {
      info.head = h;
      info.first = h.step;
    }
    info.last = h.step;
  }
  return info;
}

FileInfo scan_binary(const std::string &path) {
  FileInfo info;
  info.kind = "atoms (binary)";
  ByteSource src(path, 1 << 16); // headers only: the values are skipped
  for (;;) {
    const std::uint64_t start = src.offset();
    std::int64_t step = 0, natoms = 0;
    if (!src.read_bytes(&step, 8)) {
      break;
    }
    std::int32_t tri = 0, boundary[6], size_one = 0, nchunk = 0;
    double box[6];
    src.read_bytes(&natoms, 8);
    src.read_bytes(&tri, 4);
    src.read_bytes(boundary, sizeof boundary);
    if (step < 0 || natoms < 0 || (tri != 0 && tri != 1)) {
      throw InputError(path, start, true, "a LIGGGHTS 3.8 binary dump frame", "something else");
    }
    src.read_bytes(box, tri ? 0 : sizeof box);
    if (tri) {
      throw InputError(path, start, true, "an orthogonal box", "a triclinic box (not supported)");
    }
    src.read_bytes(&size_one, 4);
    src.read_bytes(&nchunk, 4);
    for (int c = 0; c < nchunk; ++c) {
      std::int32_t n = 0;
      src.read_bytes(&n, 4);
      if (n < 0) {
        throw InputError(path, src.offset() - 4, true, "a chunk size >= 0", std::to_string(n));
      }
      if (!src.skip(8 * static_cast<std::uint64_t>(n))) {
        throw TruncatedFrame(path, src.offset(), true, "atom values", "end of file");
      }
    }
    if (info.frames++ == 0) {
      info.first = step;
      info.head.count = static_cast<std::uint64_t>(natoms);
      for (int d = 0; d < 3; ++d) {
        info.head.box.lo[d] = box[2 * d];
        info.head.box.hi[d] = box[2 * d + 1];
        info.head.box.periodic[d] = boundary[2 * d] == 0;
      }
      info.head.columns = {std::to_string(size_one) + " values per atom (names not stored)"};
    }
    info.last = step;
  }
  return info;
}

// Every frame of an atom dump through the reader profiles uses; throws what it throws.
void check_atoms(const std::string &path, const std::optional<std::vector<std::string>> &columns) {
  AtomReadOptions opt;
  opt.binary_columns = columns ? *columns : std::vector<std::string>{};
  if (is_binary_dump(path) && !columns) {
    throw UsageError(path + ": --check of a binary dump needs its column names (--columns)");
  }
  auto reader = open_atom_dump(path, opt);
  AtomFrame f;
  std::optional<std::int64_t> last;
  while (reader->next(f)) {
    if (last && f.header.step <= *last) {
      throw InputError(path, f.header.line, false,
                       "steps that increase (after step " + std::to_string(*last) + ")",
                       "step " + std::to_string(f.header.step));
    }
    last = f.header.step;
  }
}

int run_info(const std::vector<std::string> &args, bool check,
             const std::optional<std::vector<std::string>> &columns) {
  const auto files = expand_inputs(args);
  if (files.empty()) {
    throw UsageError("no files given");
  }
  std::uint64_t frames = 0;
  for (const auto &f : files) {
    FileInfo info;
    try {
      info = is_binary_dump(f) ? scan_binary(f) : scan_text(f);
      if (check && info.kind.rfind("atoms", 0) == 0) {
        check_atoms(f, columns);
      }
    } catch (const TruncatedFrame &e) {
      std::cout << f << ": truncated last frame: " << e.what() << '\n';
      continue;
    }
    if (info.frames == 0) {
      throw InputError(f, "empty file: expected at least one frame");
    }
    frames += info.frames;
    const Box &b = info.head.box;
    std::cout << f << ": " << info.kind << ", " << info.frames << " frame(s), steps " << info.first
              << ".." << info.last << ", " << info.head.count
              << (info.kind.rfind("local", 0) == 0 ? " entries" : " atoms")
              << " in the first\n  box";
    for (int d = 0; d < 3; ++d) {
      std::cout << " [" << b.lo[d] << ", " << b.hi[d] << (b.periodic[d] ? ") periodic" : "]");
    }
    std::cout << "\n  columns:";
    for (const auto &c : info.head.columns) {
      std::cout << ' ' << c;
    }
    std::error_code ec;
    std::cout << "\n  " << fs::file_size(f, ec) << " bytes\n";
  }
  std::cout << files.size() << " file(s), " << frames << " frame(s)"
            << (check ? "; atom dumps read value by value as profiles reads them\n"
                      : "; headers only: values were not parsed (--check reads every value as "
                        "profiles does)\n");
  return kOk;
}

} // namespace

Action add_info_command(CLI::App &app) {
  auto *cmd =
      app.add_subcommand("info", "frames, steps, atoms, columns and box of dump files (quick)");
  struct InfoOptions {
    std::vector<std::string> files;
    bool check = false;
    std::vector<std::string> columns;
  };
  auto o = std::make_shared<InfoOptions>();
  cmd->add_option("dumps", o->files, "dump files or globs")->required();
  cmd->add_flag("--check", o->check,
                "also read every value of the atom dumps as profiles does (slower)");
  add_list_option(*cmd, "--columns", o->columns, "column names of binary atom dumps (--check)");
  return [o] {
    return run_info(o->files, o->check,
                    o->columns.empty() ? std::nullopt
                                       : std::optional<std::vector<std::string>>(o->columns));
  };
}

} // namespace chutepost

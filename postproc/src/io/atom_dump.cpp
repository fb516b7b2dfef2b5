#include "io/atom_dump.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "io/errors.hpp"
#include "io/text_frame.hpp"

namespace chutepost {
namespace {

constexpr std::size_t kMaxColumns = 256;

bool ends_with(const std::string &s, const std::string &suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void require(int column, const char *name, const char *how, const std::string &file,
             std::uint64_t line, bool byte_offset) {
  if (column < 0) {
    throw InputError(file, line, byte_offset, std::string("column '") + name + "' (" + how + ")",
                     "no such column");
  }
}

// Wrap periodic coordinates into the box, apply scaling.
void finish_positions(AtomFrame &f, const AtomColumnMap &m) {
  std::vector<double> *coord[3] = {&f.x, &f.y, &f.z};
  const Box &box = f.header.box;
  for (int d = 0; d < 3; ++d) {
    const double lo = box.lo[d], len = box.length(d);
    for (double &c : *coord[d]) {
      if (m.scaled) {
        c = lo + c * len;
      }
      if (box.periodic[d] && (c < lo || c >= lo + len)) {
        c -= len * std::floor((c - lo) / len);
      }
    }
  }
}

void resize(AtomFrame &f, std::size_t n) {
  f.id.resize(n);
  f.type.resize(n);
  for (auto *v : {&f.x, &f.y, &f.z, &f.vx, &f.vy, &f.vz, &f.fx, &f.fy, &f.fz, &f.radius, &f.mass}) {
    v->resize(n);
  }
}

// Per-atom values from one row; row(k) returns column k as double.
template <class Row>
void store_row(AtomFrame &f, std::size_t i, const AtomColumnMap &m, const AtomReadOptions &opt,
               Row row) {
  f.x[i] = m.x >= 0 ? row(m.x) : 0.0;
  f.y[i] = m.y >= 0 ? row(m.y) : 0.0;
  f.z[i] = row(m.z);
  f.vx[i] = m.vx >= 0 ? row(m.vx) : 0.0;
  f.vy[i] = m.vy >= 0 ? row(m.vy) : 0.0;
  f.vz[i] = m.vz >= 0 ? row(m.vz) : 0.0;
  f.fx[i] = m.fx >= 0 ? row(m.fx) : 0.0;
  f.fy[i] = m.fy >= 0 ? row(m.fy) : 0.0;
  f.fz[i] = m.fz >= 0 ? row(m.fz) : 0.0;
  const double r = m.radius >= 0     ? row(m.radius)
                   : m.diameter >= 0 ? 0.5 * row(m.diameter)
                                     : *opt.radius;
  f.radius[i] = r;
  f.mass[i] = m.mass >= 0 ? row(m.mass) : opt.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

void check_ids(const AtomFrame &f, const std::string &file, std::uint64_t line, bool byte_offset) {
  if (f.id.empty()) {
    return;
  }
  const auto [lo, hi] = std::minmax_element(f.id.begin(), f.id.end());
  auto duplicate = [&](std::int64_t id) {
    throw InputError(file, line, byte_offset, "unique atom ids in the frame",
                     "atom id " + std::to_string(id) + " twice");
  };
  const auto range = static_cast<std::uint64_t>(*hi - *lo);
  if (range < 4 * f.id.size() + 1024) { // compact ids (the usual case): a bitmap
    std::vector<bool> seen(range + 1, false);
    for (const auto id : f.id) {
      const auto k = static_cast<std::size_t>(id - *lo);
      if (seen[k]) {
        duplicate(id);
      }
      seen[k] = true;
    }
    return;
  }
  std::vector<std::int64_t> sorted(f.id);
  std::sort(sorted.begin(), sorted.end());
  const auto twin = std::adjacent_find(sorted.begin(), sorted.end());
  if (twin != sorted.end()) {
    duplicate(*twin);
  }
}

class TextAtomReader final : public AtomDumpReader {
public:
  TextAtomReader(const std::string &path, AtomReadOptions opt) : src_(path), opt_(std::move(opt)) {}
  const ByteSource &source() const override { return src_; }

  bool next(AtomFrame &f) override {
    if (!read_text_header(src_, "ATOMS", "NUMBER OF ATOMS", f.header)) {
      return false;
    }
    if (f.header.box.triclinic) {
      throw InputError(src_.path(), src_.line_number(), false, "an orthogonal box",
                       "a triclinic box (not supported)");
    }
    if (f.header.columns != columns_) {
      columns_ = f.header.columns;
      map_ = map_atom_columns(columns_, opt_, src_.path(), src_.line_number(), false);
    }
    f.has_velocity = map_.vx >= 0 && map_.vy >= 0 && map_.vz >= 0;
    f.has_force = map_.fx >= 0 && map_.fy >= 0 && map_.fz >= 0;
    f.has_mass = map_.mass >= 0;
    const std::size_t n = f.header.count;
    resize(f, n);
    std::string_view fields[kMaxColumns];
    std::string_view line;
    for (std::size_t i = 0; i < n; ++i) {
      if (!src_.next_line(line)) {
        throw TruncatedFrame(src_.path(), src_.line_number() + 1, false,
                             std::to_string(n) + " atom lines (frame of step " +
                                 std::to_string(f.header.step) + ")",
                             "end of file after " + std::to_string(i));
      }
      if (src_.unterminated()) {
        throw TruncatedFrame(src_.path(), src_.line_number(), false, "a complete line",
                             "the file ending inside it (frame of step " +
                                 std::to_string(f.header.step) + ")");
      }
      const std::size_t nf = split_fields(line, fields, kMaxColumns);
      if (nf != map_.ncols) {
        if (line.substr(0, 5) == "ITEM:") {
          throw InputError(src_.path(), src_.line_number(), false,
                           std::to_string(n) + " atom lines (NUMBER OF ATOMS)",
                           "the next ITEM after " + std::to_string(i));
        }
        throw InputError(src_.path(), src_.line_number(), false,
                         std::to_string(map_.ncols) + " fields", std::to_string(nf));
      }
      f.id[i] = parse_integer(fields[map_.id], src_, "atom id");
      f.type[i] = static_cast<int>(parse_integer(fields[map_.type], src_, "atom type"));
      store_row(f, i, map_, opt_, [&](int k) {
        return parse_double(fields[k], src_, columns_[static_cast<std::size_t>(k)]);
      });
    }
    finish_positions(f, map_);
    check_ids(f, src_.path(), f.header.line, false);
    return true;
  }

private:
  ByteSource src_;
  AtomReadOptions opt_;
  std::vector<std::string> columns_;
  AtomColumnMap map_;
};

// LIGGGHTS 3.8 / classic LAMMPS binary dump: per frame int64 step, int64 natoms, int
// triclinic, int boundary[6], double box[6] (+3 tilts), int size_one, int nchunk, then
// nchunk times (int n, n doubles).
class BinaryAtomReader final : public AtomDumpReader {
public:
  BinaryAtomReader(const std::string &path, AtomReadOptions opt)
      : src_(path), opt_(std::move(opt)) {
    if (opt_.binary_columns.empty()) {
      throw UsageError(path + ": binary dumps carry no column names: give them with --columns "
                              "or the run's meta.json (--meta)");
    }
    map_ = map_atom_columns(opt_.binary_columns, opt_, path, 0, true);
  }
  const ByteSource &source() const override { return src_; }

  bool next(AtomFrame &f) override {
    const std::uint64_t start = src_.offset();
    std::int64_t step = 0, natoms = 0;
    if (!src_.read_bytes(&step, sizeof step)) {
      return false;
    }
    if (step < 0) {
      throw InputError(src_.path(), start, true, "a LIGGGHTS 3.8 / classic LAMMPS binary dump",
                       "a binary dump with a format header (newer LAMMPS); convert it with "
                       "LAMMPS' tools/binary2txt");
    }
    read(&natoms, sizeof natoms, "number of atoms");
    std::int32_t triclinic = 0, boundary[6], size_one = 0, nchunk = 0;
    read(&triclinic, sizeof triclinic, "triclinic flag");
    read(boundary, sizeof boundary, "boundary flags");
    if (natoms < 0 || natoms > (std::int64_t(1) << 40) || (triclinic != 0 && triclinic != 1)) {
      throw InputError(src_.path(), start, true, "a binary dump frame header",
                       "natoms " + std::to_string(natoms) + ", triclinic " +
                           std::to_string(triclinic) + " (not a binary dump, or wrong --columns)");
    }
    if (triclinic != 0) {
      throw InputError(src_.path(), start, true, "an orthogonal box",
                       "a triclinic box (not supported)");
    }
    double bounds[6];
    read(bounds, sizeof bounds, "box bounds");
    read(&size_one, sizeof size_one, "values per atom");
    read(&nchunk, sizeof nchunk, "number of chunks");
    if (static_cast<std::size_t>(size_one) != map_.ncols) {
      throw InputError(src_.path(), start, true,
                       std::to_string(map_.ncols) + " values per atom (the columns given)",
                       std::to_string(size_one));
    }
    if (nchunk < 0 || nchunk > (1 << 24)) {
      throw InputError(src_.path(), start, true, "a chunk count", std::to_string(nchunk));
    }
    FrameHeader &h = f.header;
    h = FrameHeader{};
    h.file = src_.path();
    h.line = start;
    h.step = step;
    h.count = static_cast<std::uint64_t>(natoms);
    h.columns = opt_.binary_columns;
    for (int d = 0; d < 3; ++d) {
      h.box.lo[d] = bounds[2 * d];
      h.box.hi[d] = bounds[2 * d + 1];
      h.box.periodic[d] = boundary[2 * d] == 0;
    }
    const std::size_t total = static_cast<std::size_t>(natoms) * map_.ncols;
    if (total * sizeof(double) > src_.most_bytes_left()) {
      throw InputError(src_.path(), src_.offset(), true,
                       "a number of atoms the rest of the file can hold (at most " +
                           std::to_string(src_.most_bytes_left() / (sizeof(double) * map_.ncols)) +
                           ")",
                       std::to_string(natoms));
    }
    values_.resize(total);
    std::size_t filled = 0;
    for (int c = 0; c < nchunk; ++c) {
      std::int32_t n = 0;
      read(&n, sizeof n, "chunk size");
      if (n < 0 || filled + static_cast<std::size_t>(n) > total || n % size_one != 0) {
        throw InputError(src_.path(), src_.offset() - sizeof n, true,
                         "a chunk of whole atoms within " + std::to_string(natoms) + " atoms",
                         std::to_string(n) + " values");
      }
      read(values_.data() + filled, sizeof(double) * static_cast<std::size_t>(n), "atom values");
      filled += static_cast<std::size_t>(n);
    }
    if (filled != total) {
      throw InputError(src_.path(), src_.offset(), true, std::to_string(natoms) + " atoms",
                       std::to_string(filled / map_.ncols));
    }
    fill(f, start);
    return true;
  }

private:
  void read(void *out, std::size_t n, const char *what) {
    if (!src_.read_bytes(out, n)) {
      throw TruncatedFrame(src_.path(), src_.offset(), true, what, "end of file");
    }
  }

  void fill(AtomFrame &f, std::uint64_t start) {
    const std::size_t n = f.header.count, nc = map_.ncols;
    resize(f, n);
    f.has_velocity = map_.vx >= 0 && map_.vy >= 0 && map_.vz >= 0;
    f.has_force = map_.fx >= 0 && map_.fy >= 0 && map_.fz >= 0;
    f.has_mass = map_.mass >= 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double *row = values_.data() + i * nc;
      for (std::size_t k = 0; k < nc; ++k) {
        if (!std::isfinite(row[k])) {
          throw InputError(src_.path(), start, true,
                           "finite values (frame of step " + std::to_string(f.header.step) + ")",
                           std::to_string(row[k]) + " in column " + opt_.binary_columns[k] +
                               " of atom " + std::to_string(i + 1));
        }
      }
      const double id = row[map_.id], type = row[map_.type];
      if (id != std::floor(id) || type != std::floor(type)) {
        throw InputError(src_.path(), start, true, "integer id and type",
                         std::to_string(id) + ", " + std::to_string(type));
      }
      f.id[i] = static_cast<std::int64_t>(id);
      f.type[i] = static_cast<int>(type);
      store_row(f, i, map_, opt_, [row](int k) { return row[k]; });
    }
    finish_positions(f, map_);
    check_ids(f, src_.path(), start, true);
  }

  ByteSource src_;
  AtomReadOptions opt_;
  AtomColumnMap map_;
  // row-major values of a frame; kept across files by the reading thread
  static thread_local std::vector<double> values_;
};

thread_local std::vector<double> BinaryAtomReader::values_;

} // namespace

AtomColumnMap map_atom_columns(const std::vector<std::string> &columns, const AtomReadOptions &opt,
                               const std::string &file, std::uint64_t line, bool byte_offset) {
  if (columns.size() > kMaxColumns) {
    throw InputError(file, line, byte_offset, "at most 256 columns",
                     std::to_string(columns.size()));
  }
  AtomColumnMap m;
  m.ncols = columns.size();
  auto find = [&](std::initializer_list<const char *> names, bool *flag = nullptr) {
    for (const char *name : names) {
      // first occurrence: LIGGGHTS tutorial dumps list `type` twice
      const auto it = std::find(columns.begin(), columns.end(), name);
      if (it != columns.end()) {
        if (flag != nullptr) {
          *flag = true;
        }
        return static_cast<int>(it - columns.begin());
      }
    }
    return -1;
  };
  m.id = find({"id"});
  m.type = find({"type"});
  m.x = find({"x", "xu"});
  m.y = find({"y", "yu"});
  m.z = find({"z", "zu"});
  if (m.z < 0) {
    bool scaled = false;
    m.x = find({"xs", "xsu"}, &scaled);
    m.y = find({"ys", "ysu"}, &scaled);
    m.z = find({"zs", "zsu"}, &scaled);
    m.scaled = scaled;
  }
  m.vx = find({"vx"});
  m.vy = find({"vy"});
  m.vz = find({"vz"});
  m.fx = find({"fx"});
  m.fy = find({"fy"});
  m.fz = find({"fz"});
  m.radius = find({"radius"});
  m.diameter = find({"diameter"});
  m.mass = find({"mass"});
  require(m.id, "id", "add 'id' to the dump custom line", file, line, byte_offset);
  require(m.type, "type", "add 'type' to the dump custom line", file, line, byte_offset);
  require(m.z, "z", "add 'x y z' (or xu/xs) to the dump custom line", file, line, byte_offset);
  if (opt.require_velocity) {
    require(std::min({m.vx, m.vy, m.vz}), "vx vy vz", "add 'vx vy vz' to the dump custom line",
            file, line, byte_offset);
  }
  if (m.radius < 0 && m.diameter < 0 && !opt.radius) {
    throw InputError(
        file, line, byte_offset,
        "column 'radius' or 'diameter' (add one to the dump custom line, or give --radius)",
        "neither");
  }
  return m;
}

bool is_binary_dump(const std::string &path) {
  return ends_with(path, ".bin") || ends_with(path, ".bin.gz");
}

std::unique_ptr<AtomDumpReader> open_atom_dump(const std::string &path,
                                               const AtomReadOptions &opt) {
  if (is_binary_dump(path)) {
    return std::make_unique<BinaryAtomReader>(path, opt);
  }
  return std::make_unique<TextAtomReader>(path, opt);
}

} // namespace chutepost

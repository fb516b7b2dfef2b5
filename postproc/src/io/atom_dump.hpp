// Atom dumps: LAMMPS/LIGGGHTS `dump custom` text (plain or .gz) and binary (*.bin).
// Text columns are mapped from the header by name; binary dumps of LIGGGHTS 3.8 carry
// no names, so their columns come from the run's metadata or the command line.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/byte_source.hpp"
#include "io/frames.hpp"

namespace chutepost {

struct AtomReadOptions {
  std::vector<std::string> binary_columns; // column names of binary dumps
  std::optional<double> radius;            // when the dump has neither radius nor diameter
  double density = 1.909859317102744;      // mass = density * volume when no mass column
  bool require_velocity = true;
};

// Where each quantity sits in a row (-1: absent).
struct AtomColumnMap {
  int id = -1, type = -1, x = -1, y = -1, z = -1, vx = -1, vy = -1, vz = -1, fx = -1, fy = -1,
      fz = -1, radius = -1, diameter = -1, mass = -1;
  bool scaled = false, unwrapped = false;
  std::size_t ncols = 0;
};

// Maps header names; throws an InputError naming a missing column and the dump option
// that adds it. where = file and line of the header, for messages.
AtomColumnMap map_atom_columns(const std::vector<std::string> &columns, const AtomReadOptions &opt,
                               const std::string &file, std::uint64_t line, bool byte_offset);

class AtomDumpReader {
public:
  virtual ~AtomDumpReader() = default;
  // Next frame into f; false at the end of the file. Throws InputError on bad data and
  // TruncatedFrame when the file ends inside a frame.
  virtual bool next(AtomFrame &f) = 0;
  virtual const ByteSource &source() const = 0;
};

bool is_binary_dump(const std::string &path);
std::unique_ptr<AtomDumpReader> open_atom_dump(const std::string &path, const AtomReadOptions &opt);

} // namespace chutepost

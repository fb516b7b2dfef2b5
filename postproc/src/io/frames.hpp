// One frame of an atom dump and of a contact (local) dump, as structures of arrays.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace chutepost {

struct Box {
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  std::array<bool, 3> periodic{false, false, false};
  bool triclinic = false;
  double length(int d) const { return hi[d] - lo[d]; }
};

// Header of a frame: what every dump style shares.
struct FrameHeader {
  std::int64_t step = 0;
  double time = 0.0; // from ITEM: TIME when present
  bool has_time = false;
  std::uint64_t count = 0; // atoms or entries
  Box box;
  std::vector<std::string> columns;
  std::string file;
  std::uint64_t line = 0; // line (text) or byte offset (binary) where the frame starts
};

struct AtomFrame {
  FrameHeader header;
  std::vector<std::int64_t> id;
  std::vector<int> type;
  std::vector<double> x, y, z, vx, vy, vz, fx, fy, fz, radius, mass;
  bool has_velocity = false, has_force = false, has_mass = false;
  std::size_t size() const { return id.size(); }
};

// A contact between atoms i and j (pair/gran/local) or between a particle and a wall
// (wall/gran/local: j = -1). force is the force on i; contact point where dumped.
struct ContactFrame {
  FrameHeader header;
  std::vector<std::int64_t> id_i, id_j;
  std::vector<std::array<double, 3>> pos_i, pos_j, force, contact_point;
  std::vector<double> delta;
  bool has_contact_point = false, has_delta = false, is_wall = false;
  std::size_t size() const { return id_i.size(); }
};

} // namespace chutepost

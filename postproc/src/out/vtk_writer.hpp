// VTK XML output through the VTK library: particles and force networks as polydata
// (one file per frame, .vtp), profiles as rectilinear grids over depth (.vtr), and
// .pvd collections so that ParaView opens a whole series with its time.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/frames.hpp"
#include "io/profile_table.hpp"

namespace chutepost {

struct NetworkLines {
  std::vector<std::array<double, 3>> a, b; // segment ends
  std::vector<double> fn, ft;
};

// Particles of a frame with radius, velocity, type, id and contact count.
void write_particles_vtp(const std::string &path, const AtomFrame &f,
                         const std::vector<int> &contacts);
// Contact lines between centres, drawn inside the box: a contact across a periodic
// boundary becomes two half-lines, each from a centre inside the box.
NetworkLines network_lines(const AtomFrame &atoms, const ContactFrame &contacts,
                           std::vector<int> *count);
void write_network_vtp(const std::string &path, const NetworkLines &lines);
// One rectilinear grid per phase: points along z at the bin centres, every profile
// column as a point array.
void write_profiles_vtr(const std::string &path, const ProfileTable &t, int phase);
// A .pvd collection of (time, file) pairs.
void write_pvd(const std::string &path, const std::vector<std::pair<double, std::string>> &entries);

} // namespace chutepost

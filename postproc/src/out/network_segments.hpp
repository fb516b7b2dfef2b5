// The picture of a frame's force network (study figures 5 and 10): its contacts as x-z
// segments (x1, z1, x2, z2, f_n) in depth coordinates, two half-branches per pair of flow
// particles so that every piece starts at a particle centre inside the periodic box
// (whole branches to base spheres and walls). Written to network_segments.csv.
#pragma once

#include <array>
#include <vector>

#include "cg/network_contacts.hpp"

namespace chutepost {

using NetworkSegment = std::array<double, 5>;

std::vector<NetworkSegment> network_segments(const std::vector<NetworkContact> &cs, double z0,
                                             const Box &box);

} // namespace chutepost

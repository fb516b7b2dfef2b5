// The contacts of one frame as the force network sees them: every contact that touches
// a flow particle, with its unit normal, normal and tangential force magnitudes, depth
// and branch vector (minimum image), indexed by compact flow-particle numbers. Built
// once per frame and shared by the statistics (cg/network.cpp) and the picture
// segments (out/network_segments.cpp); the walk over the dumps is cg/flow_contacts.hpp,
// shared with the profiles.
#pragma once

#include <vector>

#include "cg/frame_geometry.hpp"
#include "cg/profile_sums.hpp"
#include "io/frames.hpp"

namespace chutepost {

// The flow particles of a frame: atom index per compact number, compact number per atom
// (-1: not a flow particle), depth above the origin, and the highest depth.
struct FlowSet {
  std::vector<long> atom, slot;
  std::vector<double> depth;
  double zmax = 0;
  std::size_t size() const { return atom.size(); }
  bool empty() const { return atom.empty(); }
};

FlowSet flow_set(const AtomFrame &atoms, const ProfileSettings &s, double z0);

struct NetworkContact {
  long i = -1, j = -1; // flow particle numbers (j = -1: base sphere or wall)
  Vec3 n{};            // unit normal
  double fn = 0, ft = 0, z = 0;
  Vec3 from{}, branch{}; // centre of flow particle i and the branch to it (min. image)
};

// Particle-particle contacts with at least one flow particle (seen from the flow one when
// the other is a base sphere) and wall contacts of flow particles.
std::vector<NetworkContact> frame_contacts(const AtomFrame &atoms, const ContactFrame *contacts,
                                           const ContactFrame *walls, const FlowSet &flow,
                                           double z0);

} // namespace chutepost

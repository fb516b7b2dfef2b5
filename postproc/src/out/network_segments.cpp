#include "out/network_segments.hpp"

#include <cmath>

namespace chutepost {

std::vector<NetworkSegment> network_segments(const std::vector<NetworkContact> &cs, double z0,
                                             const Box &box) {
  std::vector<NetworkSegment> seg;
  for (const auto &c : cs) {
    const double h = c.j >= 0 ? 0.5 : 1.0;
    const double x1 = c.from[0], z1 = c.from[2] - z0;
    seg.push_back({x1, z1, x1 - h * c.branch[0], z1 - h * c.branch[2], c.fn});
    if (c.j >= 0) {
      // the partner's centre, wrapped back into the periodic box
      const double L = box.length(0), xj = x1 - c.branch[0];
      const double x2 = xj - L * std::floor((xj - box.lo[0]) / L);
      const double z2 = z1 - c.branch[2];
      seg.push_back({x2, z2, x2 + 0.5 * c.branch[0], z2 + 0.5 * c.branch[2], c.fn});
    }
  }
  return seg;
}

} // namespace chutepost

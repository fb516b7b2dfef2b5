// Coarse-graining kernel pieces (SPEC.md 4): depth bins, the exact volume of a sphere
// inside a slab, and the split of a branch vector over the bins it crosses.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace chutepost {

// Bins [zmin + k dz, zmin + (k + 1) dz), k = 0, 1, ... in the base's frame.
struct DepthBins {
  double zmin = 0.0, dz = 1.0;
  // Bin of depth z; negative below zmin.
  long index(double z) const { return static_cast<long>(std::floor((z - zmin) / dz)); }
  double lo(long k) const { return zmin + static_cast<double>(k) * dz; }
  double hi(long k) const { return lo(k + 1); }
};

// Volume of the part of a sphere (centre height zc, radius R) inside [a, b]:
// pi [R^2 s - s^3/3] between s1 = max(a - zc, -R) and s2 = min(b - zc, R).
inline double sphere_slab_volume(double zc, double R, double a, double b) {
  // std::max/min, not fmax/fmin: inputs are finite and these inline
  const double s1 = std::max(a - zc, -R), s2 = std::min(b - zc, R);
  if (s2 <= s1) {
    return 0.0;
  }
  auto F = [R](double s) { return R * R * s - s * s * s / 3.0; };
  return std::numbers::pi * (F(s2) - F(s1));
}

// Calls add(k, weight) for each bin k (>= 0) that the segment between heights z1 and z2
// crosses, weight = the fraction of the segment's z-extent inside bin k. A horizontal
// segment gives weight 1 to its bin. Weights over all bins (including k < 0, which are
// not reported) sum to 1.
template <class Add> void split_branch(double z1, double z2, const DepthBins &bins, Add add) {
  const double lo = std::min(z1, z2), hi = std::max(z1, z2), extent = hi - lo;
  const long k1 = bins.index(lo), k2 = bins.index(hi);
  if (k1 == k2 || extent <= 0.0) {
    if (k1 >= 0) {
      add(k1, 1.0);
    }
    return;
  }
  for (long k = std::max(k1, 0L); k <= k2; ++k) {
    const double part = std::min(hi, bins.hi(k)) - std::max(lo, bins.lo(k));
    if (part > 0.0) {
      add(k, part / extent);
    }
  }
}

} // namespace chutepost

// Exact sphere-slab volume and branch splitting (SPEC.md 4).
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "cg/slab.hpp"

using chutepost::DepthBins;
using chutepost::sphere_slab_volume;
using chutepost::split_branch;

// Volume of the sphere inside [a, b] by Simpson integration of the cross-section.
double numeric_slab_volume(double zc, double R, double a, double b) {
  const double lo = std::max(a, zc - R), hi = std::min(b, zc + R);
  if (hi <= lo) {
    return 0.0;
  }
  const int n = 2000;
  const double h = (hi - lo) / n;
  auto area = [&](double z) {
    return std::numbers::pi * std::max(0.0, R * R - (z - zc) * (z - zc));
  };
  double s = area(lo) + area(hi);
  for (int k = 1; k < n; ++k) {
    s += area(lo + k * h) * (k % 2 ? 4.0 : 2.0);
  }
  return s * h / 3.0;
}

TEST(SphereSlab, MatchesNumericalIntegration) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    const double R = 0.3 + 0.4 * (u(rng) + 1), zc = 2 * u(rng), a = u(rng),
                 b = a + 0.1 + (u(rng) + 1);
    EXPECT_NEAR(sphere_slab_volume(zc, R, a, b), numeric_slab_volume(zc, R, a, b), 1e-9)
        << "zc " << zc << " R " << R << " [" << a << ", " << b << "]";
  }
}

TEST(SphereSlab, WholeAndEmpty) {
  const double v = 4.0 / 3.0 * std::numbers::pi * 0.125;
  EXPECT_NEAR(sphere_slab_volume(0.0, 0.5, -1, 1), v, 1e-15);
  EXPECT_EQ(sphere_slab_volume(0.0, 0.5, 0.6, 1), 0.0);
  EXPECT_NEAR(sphere_slab_volume(0.0, 0.5, 0.0, 1), v / 2, 1e-15);
}

TEST(SphereSlab, BinsSumToSphereVolumeAnywhere) {
  const DepthBins bins{0.0, 0.7};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.6, 9.0);
  for (int t = 0; t < 500; ++t) {
    const double zc = u(rng), R = 0.5;
    double sum = 0;
    for (long k = bins.index(zc - R); k <= bins.index(zc + R); ++k) {
      sum += sphere_slab_volume(zc, R, bins.lo(k), bins.hi(k));
    }
    EXPECT_NEAR(sum, 4.0 / 3.0 * std::numbers::pi * R * R * R, 1e-13);
  }
}

TEST(BranchSplit, WeightsSumToOne) {
  const DepthBins bins{0.0, 1.0};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.01, 20.0);
  for (int t = 0; t < 500; ++t) {
    const double z1 = u(rng), z2 = z1 + (u(rng) - 10.0) * 0.15;
    double sum = 0;
    split_branch(z1, std::max(z2, 0.0), bins, [&](long k, double w) {
      EXPECT_GE(k, 0);
      EXPECT_GT(w, 0.0);
      sum += w;
    });
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(BranchSplit, SplitsByExtent) {
  const DepthBins bins{0.0, 1.0};
  std::vector<std::pair<long, double>> got;
  split_branch(2.75, 1.5, bins, [&](long k, double w) { got.emplace_back(k, w); });
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].first, 1);
  EXPECT_NEAR(got[0].second, 0.5 / 1.25, 1e-15);
  EXPECT_EQ(got[1].first, 2);
  EXPECT_NEAR(got[1].second, 0.75 / 1.25, 1e-15);
}

TEST(BranchSplit, HorizontalBranchGoesToItsBin) {
  std::vector<std::pair<long, double>> got;
  split_branch(3.2, 3.2, DepthBins{0.0, 1.0}, [&](long k, double w) { got.emplace_back(k, w); });
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], (std::pair<long, double>{3, 1.0}));
}

TEST(BranchSplit, PartBelowTheBinsIsNotReported) {
  double sum = 0;
  split_branch(-0.5, 0.5, DepthBins{0.0, 1.0}, [&](long k, double w) {
    EXPECT_EQ(k, 0);
    sum += w;
  });
  EXPECT_NEAR(sum, 0.5, 1e-15);
}

// cg/block_stats: the running statistics merge exactly, and the blocking analysis of a
// time series gives the known SE of an AR(1) series and flags one too short for its
// memory (the rule network.csv's errors and vibrochute/stats.py share).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cg/block_stats.hpp"

using chutepost::blocking_se;
using chutepost::RunningStats;

namespace {

std::vector<double> ar1(std::size_t n, double rho, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> e(0.0, 1.0);
  std::vector<double> x(n);
  double v = e(rng) / std::sqrt(1 - rho * rho);
  for (auto &xi : x) {
    v = rho * v + e(rng);
    xi = v;
  }
  return x;
}

double ar1_se(double rho, std::size_t n) {
  double var = static_cast<double>(n);
  for (std::size_t k = 1; k < n; ++k) {
    var += 2.0 * static_cast<double>(n - k) * std::pow(rho, static_cast<double>(k));
  }
  return std::sqrt(var / (1 - rho * rho)) / static_cast<double>(n);
}

} // namespace

TEST(RunningStats, MergeEqualsOneRun) {
  RunningStats all, a, b;
  for (int k = 0; k < 100; ++k) {
    const double x = std::sin(0.37 * k) + 0.01 * k;
    all.add(x);
    (k < 37 ? a : b).add(x);
  }
  a.merge(b);
  EXPECT_DOUBLE_EQ(a.n, all.n);
  EXPECT_NEAR(a.mean, all.mean, 1e-14);
  EXPECT_NEAR(a.variance(), all.variance(), 1e-13);
  EXPECT_TRUE(std::isnan(RunningStats{}.se()));
}

TEST(Blocking, Ar1WithinTwentyPercent) {
  for (double rho : {0.0, 0.9, 0.98}) {
    const std::size_t n = 20000;
    double sum2 = 0;
    const int runs = 40;
    for (int r = 0; r < runs; ++r) {
      const double se = blocking_se(ar1(n, rho, 1000 + static_cast<unsigned>(r))).se;
      sum2 += se * se;
    }
    EXPECT_NEAR(std::sqrt(sum2 / runs) / ar1_se(rho, n), 1.0, 0.2) << "rho " << rho;
  }
}

TEST(Blocking, ShortSeriesFlaggedLongOneNot) {
  const auto short_run = blocking_se(ar1(200, 0.995, 7));
  EXPECT_FALSE(short_run.plateau);
  EXPECT_TRUE(std::isfinite(short_run.se));
  const auto long_run = blocking_se(ar1(20000, 0.5, 7));
  EXPECT_TRUE(long_run.plateau);
  EXPECT_GT(long_run.block_len, 1.0);
  EXPECT_GE(long_run.blocks, static_cast<double>(chutepost::kMinBlocks));
}

TEST(Blocking, TooFewValuesHaveNoError) {
  EXPECT_TRUE(std::isnan(blocking_se({1.0, 2.0, 3.0}).se));
  EXPECT_TRUE(std::isfinite(blocking_se({1.0, 2.0, 3.0, 4.0}).se));
  EXPECT_TRUE(std::isnan(blocking_se({1.0, NAN, 2.0, 3.0}).se)); // three finite values
}

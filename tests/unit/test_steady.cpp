// Steady-state detection on synthetic series with known transients.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "cg/steady.hpp"

using namespace chutepost;

namespace {
std::vector<double> noisy(std::size_t n, unsigned seed, double sigma,
                          const std::function<double(double)> &mean) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> v;
  for (std::size_t k = 0; k < n; ++k) {
    v.push_back(mean(static_cast<double>(k)) + g(rng));
  }
  return v;
}
} // namespace

TEST(Steady, FindsTheEndOfAnExponentialTransient) {
  // relaxation with time constant 8 cycles over 120 cycles, noise 1 % of the plateau
  int found = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto v = noisy(120, seed, 0.01, [](double k) { return 1.0 - 0.5 * std::exp(-k / 8.0); });
    const SteadyResult r = detect_steady({{"u", v}}, SteadyCriteria{});
    ASSERT_TRUE(r.steady) << seed;
    // the transient has fallen below the noise after ~ 8 ln(50) = 31 cycles
    EXPECT_GE(r.from, 15u) << seed;
    EXPECT_LE(r.from, 60u) << seed;
    found += r.steady;
  }
  EXPECT_EQ(found, 20);
}

TEST(Steady, DoesNotCallASteadyDriftSteady) {
  // a drift of 10 noise standard deviations over the run (5 per half), never levelling off
  int called = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto v = noisy(200, seed, 0.01, [](double k) { return 1.0 + 0.02 * k / 200.0 * 5; });
    called += detect_steady({{"u", v}}, SteadyCriteria{}).steady;
  }
  EXPECT_LE(called, 1); // at most a rare false call
}

TEST(Steady, PureNoiseIsSteadyFromTheStart) {
  int at_start = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto v = noisy(60, seed, 0.05, [](double) { return 3.0; });
    const SteadyResult r = detect_steady({{"u", v}}, SteadyCriteria{});
    EXPECT_TRUE(r.steady);
    at_start += r.from <= 3;
  }
  EXPECT_GE(at_start, 17);
}

TEST(Steady, AllSeriesMustBeSteady) {
  const auto flat = noisy(80, 3, 0.01, [](double) { return 1.0; });
  const auto late = noisy(80, 4, 0.01, [](double k) { return k < 30 ? 0.5 + k / 60.0 : 1.0; });
  const SteadyResult r = detect_steady({{"a", flat}, {"b", late}}, SteadyCriteria{});
  ASSERT_TRUE(r.steady);
  EXPECT_GE(r.from, 25u);
  EXPECT_EQ(r.tests.size(), 2u);
}

TEST(Steady, RelativeToleranceAcceptsANegligibleButSignificantDrift) {
  // a compacting static bed: phi 0.5792 -> 0.5793 over 60 cycles with scatter 1e-6, a
  // change of 1.7e-4 of the mean that the significance test alone always flags
  const auto v = noisy(60, 3, 1e-6, [](double k) { return 0.5792 + 1e-4 * k / 60.0; });
  SteadyCriteria strict;
  EXPECT_FALSE(detect_steady({{"bvf", v}}, strict).steady);
  SteadyCriteria tolerant;
  tolerant.rel_tol = 1e-3;
  const SteadyResult r = detect_steady({{"bvf", v}}, tolerant);
  EXPECT_TRUE(r.steady);
  EXPECT_NEAR(r.tests[0].relative_drift, 1e-4 / 0.5792 * (60.0 - r.from) / 60.0, 2e-5);
  // a drift of 1 % of the mean over the run stays unsteady at rel_tol 1e-3
  const auto w = noisy(60, 3, 1e-6, [](double k) { return 0.5792 * (1 + 0.01 * k / 60.0); });
  EXPECT_FALSE(detect_steady({{"bvf", w}}, tolerant).steady);
}

TEST(Steady, EquivalenceTestRefusesATrendTheScatterHides) {
  // 15 blocks whose mean rises by 14 % with a block scatter of 9 % (the change's SE about
  // 8 %): the 19 degree paper case vibrated at f = 0.1 from a creeping bed looked like
  // this. The significance test passes most such series; the equivalence test none,
  // whichever window it tries (shorter windows are noisier still).
  SteadyCriteria equivalence;
  equivalence.rel_tol = 0.05;
  int significance_calls = 0, equivalence_calls = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto v = noisy(15, seed, 0.09, [](double k) { return 1.0 + 0.14 * k / 15.0; });
    significance_calls += detect_steady({{"u", v}}, SteadyCriteria{}).steady;
    equivalence_calls += detect_steady({{"u", v}}, equivalence).steady;
  }
  EXPECT_GE(significance_calls, 10);
  EXPECT_EQ(equivalence_calls, 0);
}

TEST(Steady, EquivalenceTestFindsTheEndOfAResolvedTransient) {
  // a 24 degree flow's approach: 20 % below its plateau, time constant 5 blocks, block
  // scatter 0.1 % of the plateau, 45 blocks: steady once the remaining approach is well
  // inside 0.5 % of the mean
  SteadyCriteria c;
  c.rel_tol = 0.005;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto v = noisy(45, seed, 0.001, [](double k) { return 1.0 - 0.2 * std::exp(-k / 5.0); });
    const SteadyResult r = detect_steady({{"u", v}}, c);
    ASSERT_TRUE(r.steady) << seed;
    EXPECT_TRUE(r.tests[0].resolved) << seed;
    EXPECT_LE(r.tests[0].relative_drift, 0.005) << seed;
    // 0.2 exp(-k / 5) falls below 0.5 % of the plateau at k = 18
    EXPECT_GE(r.from, 8u) << seed;
    EXPECT_LE(r.from, 22u) << seed;
  }
}

TEST(Steady, ABedAtRestIsSteady) {
  // u_x of a static bed: mean zero, scatter 2e-4 sqrt(g d): no mean to be relative to
  const auto v = noisy(20, 7, 2e-4, [](double) { return 0.0; });
  SteadyCriteria c;
  c.rel_tol = 0.005;
  EXPECT_FALSE(detect_steady({{"u", v}}, c).steady);
  Series resting{"u", v};
  resting.at_rest = kStaticVelocity;
  const SteadyResult r = detect_steady({resting}, c);
  EXPECT_TRUE(r.steady);
  EXPECT_TRUE(r.tests[0].at_rest);
  EXPECT_EQ(r.from, 0u);
  // ... but a bed that creeps at 1e-2 and slows down by a fifth is not at rest, nor one
  // whose creep doubles from 1e-3 to 2e-3
  Series creep{"u", noisy(20, 7, 2e-4, [](double k) { return 0.01 * (1 - 0.2 * k / 20); })};
  creep.at_rest = kStaticVelocity;
  EXPECT_FALSE(detect_steady({creep}, c).steady);
  Series doubling{"u", noisy(20, 7, 1e-5, [](double k) { return 1e-3 * (1 + k / 20); })};
  doubling.at_rest = kStaticVelocity;
  EXPECT_FALSE(detect_steady({doubling}, c).steady);
  // at rest means every block below the bound, not the mean: a ramp from 0 to 1.5e-3
  // (mean 7.6e-4) is not at rest
  Series ramp{"u", noisy(20, 7, 1e-5, [](double k) { return 8e-5 * k; })};
  ramp.at_rest = kStaticVelocity;
  c.min_fraction = 1.0;
  EXPECT_FALSE(detect_steady({ramp}, c).steady);
}

TEST(Steady, CorrelatedBlocksWidenTheChangesError) {
  // AR(1) block noise, rho = 0.8: a flat series whose blocks remember each other. The
  // plain least-squares SE understates the change's error; the widened one is larger,
  // and a window it does not resolve is not steady although the plain SE would resolve it
  SteadyCriteria c;
  c.rel_tol = 0.02;
  c.min_fraction = 1.0;
  int widened = 0, plain_resolved = 0, called = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 0.01);
    std::vector<double> v;
    double e = 0;
    for (int k = 0; k < 30; ++k) {
      e = 0.8 * e + g(rng);
      v.push_back(1.0 + e);
    }
    const TrendTest t = trend_test({"u", v}, 0, c);
    widened += t.se_inflation > 1.5;
    plain_resolved += t.relative_drift_se / t.se_inflation <= c.rel_tol;
    called += t.steady;
    double mean = 0;
    for (double x : v) {
      mean += x / 30.0;
    }
    // the widened SE is the plain one times the inflation
    EXPECT_NEAR(t.relative_drift_se / t.se_inflation, t.slope_se * 30 / mean, 1e-12);
  }
  EXPECT_GE(widened, 14);
  EXPECT_LT(called, plain_resolved);
}

TEST(Steady, AFlatSeriesTooNoisyForTheToleranceIsNotSteady) {
  // no trend at all, but a block scatter of 5 % over 10 blocks: the change's SE (about
  // 5 % x sqrt(12 / 10) = 5.5 %) does not resolve 2 %
  SteadyCriteria c;
  c.rel_tol = 0.02;
  int called = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    called += detect_steady({{"u", noisy(10, seed, 0.05, [](double) { return 1.0; })}}, c).steady;
  }
  EXPECT_EQ(called, 0);
}

TEST(Steady, TheVolumeFractionsToleranceIsCapped) {
  // phi falls by 2 % (0.012) over the window, resolved: within a 10 % tolerance, not
  // within the 0.5 % cap
  const auto phi = noisy(20, 9, 1e-4, [](double k) { return 0.59 * (1 - 0.02 * k / 20); });
  SteadyCriteria c;
  c.rel_tol = 0.1;
  c.min_fraction = 1.0;
  EXPECT_TRUE(detect_steady({{"bvf", phi}}, c).steady);
  Series capped{"bvf", phi};
  capped.max_rel_tol = 0.005;
  EXPECT_FALSE(detect_steady({capped}, c).steady);
}

TEST(Steady, AnEnergyHasTwiceTheVelocitiesTolerance) {
  // KE rising by 0.8 % over the window (u by 0.4 %), resolved: within 2 x 0.5 % (the
  // whole series is the one window)
  const auto ke = noisy(20, 5, 1e-4, [](double k) { return 1.0 + 0.008 * k / 20.0; });
  SteadyCriteria c;
  c.rel_tol = 0.005;
  c.min_fraction = 1.0;
  EXPECT_FALSE(detect_steady({{"ke", ke}}, c).steady);
  EXPECT_TRUE(detect_steady({{"ke", ke, 2.0}}, c).steady);
}

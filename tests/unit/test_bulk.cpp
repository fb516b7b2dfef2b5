// Bulk series (cg/bulk): the free surface, and errors of depth and cycle means taken from
// the blocks, with the correlation of the bins and phases in them as it is.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <tuple>

#include "cg/block_stats.hpp"
#include "cg/bulk.hpp"
#include "out/profile_csv.hpp"
#include "synthetic.hpp"

using namespace chutepost;

namespace {

constexpr std::int64_t kPeriod = 10000;                        // steps at dt 1e-4: f = 1
constexpr double kSphere = std::numbers::pi / 6, kArea = 24.0; // volume, box 6 x 4

ProfileSettings settings() {
  ProfileSettings s;
  s.bins = DepthBins{0.0, 1.0};
  s.base_top = 0.0;
  s.flow_types = {2};
  return s;
}

// n particles wholly inside bin k (centre k + 0.5, radius 0.5).
void put(std::vector<double> &z, int k, int n) {
  z.insert(z.end(), static_cast<std::size_t>(n), k + 0.5);
}

// Eight cycles of two phases, one frame each, of a bed of bins 0-4 (4 particles each)
// under a sparse bin 5 (1 particle): in cycle c, bin 1 holds 4 + s_c at phase 0 and
// 4 - s_c at phase 1 (the bed compacts at one phase as it dilates at the other); bin 2
// holds 4 - s_c at both phases if `with_bin2`, else 4.
BulkByPhase trading_bed(bool with_bin2, FieldTable *fields = nullptr) {
  const int s[8] = {1, -1, 2, 0, -2, 1, 0, -1};
  ProfileAccumulator acc(settings(), PhaseClock(1e-4, 1.0, 2, 0, kPeriod));
  for (int c = 0; c < 8; ++c) {
    for (int q = 0; q < 2; ++q) {
      std::vector<double> z;
      put(z, 0, 4);
      put(z, 1, q == 0 ? 4 + s[c] : 4 - s[c]);
      put(z, 2, with_bin2 ? 4 - s[c] : 4);
      put(z, 3, 4);
      put(z, 4, 4);
      put(z, 5, 1);
      acc.add(test::column(c * kPeriod + q * kPeriod / 2, z), nullptr, nullptr);
    }
  }
  const FieldTable t = compute_fields(acc, 1.0);
  if (fields != nullptr) {
    *fields = t;
  }
  return bulk_by_phase(acc, t, shown_bins(t, acc.settings().bins, 1e9), 1.0);
}

double phi_of(double n) {
  return n * kSphere / kArea;
}

} // namespace

// The surface: the highest bin with phi at least half the bulk's (bin 4; bin 5 holds a
// quarter of it); BVF the mean of bins 1-3 (the highest bulk bin left out); the cycle
// mean over the two phases.
TEST(Bulk, FindsTheSurfaceAndTheBulkVolumeFraction) {
  const BulkByPhase b = trading_bed(false);
  ASSERT_EQ(b.phases.size(), 2u);
  for (const auto &r : b.phases) {
    EXPECT_NEAR(r.surface, 5.0, 1e-12);
    EXPECT_NEAR(r.bvf, phi_of(12.0) / 3, 1e-12); // the s_c sum to 0 over the cycles
  }
  EXPECT_NEAR(b.cycle.bvf, phi_of(12.0) / 3, 1e-12);
  EXPECT_EQ(b.cycles, 8u);
}

// Bin 1 at phase 0 and at phase 1 swing against each other: the cycle mean of BVF does
// not move (error 0), though each phase's BVF does, and the mean of the two phases'
// errors (what the findings took, "an upper bound") is far from 0.
TEST(Bulk, CycleMeanErrorComesFromTheCycles) {
  const BulkByPhase b = trading_bed(false);
  const double se = b.phases[0].bvf_se;
  EXPECT_GT(se, 1e-3);
  EXPECT_NEAR(b.phases[1].bvf_se, se, 1e-12);
  EXPECT_LT(b.cycle.bvf_se, 1e-12);
}

// With bin 2 at 4 - s_c: at phase 0 bins 1 and 2 trade particles, BVF does not move
// (error 0, where the mean of the bins' SEs says 2/3 of a bin's); at phase 1 they move
// together and bin 3 not at all, BVF's error is 2/3 of a bin's, not the sqrt(2)/3 of the
// bins taken as independent.
TEST(Bulk, DepthMeanErrorComesFromTheBlocks) {
  FieldTable t;
  const BulkByPhase b = trading_bed(true, &t);
  const std::size_t phi = t.field("phi");
  for (int q = 0; q < 2; ++q) {
    EXPECT_GT(t.err(q, 1, phi), 1e-3);
    EXPECT_NEAR(t.err(q, 2, phi), t.err(q, 1, phi), 1e-12);
  }
  EXPECT_LT(b.phases[0].bvf_se, 1e-12);
  EXPECT_NEAR(b.phases[1].bvf_se, 2.0 / 3.0 * t.err(1, 1, phi), 1e-12);
}

// A profiles CSV alone (chutepost balance --bulk) gives the same values and surface; its
// errors, without the blocks, are the mean of the bins' SEs: 2/3 of a bin's at phase 0,
// where the blocks say 0.
TEST(Bulk, ProfilesCsvAloneGivesTheSameValues) {
  test::TempDir dir;
  FieldTable t;
  const BulkByPhase blocks = trading_bed(true, &t);
  write_profiles_csv(dir.file("profiles.csv"), t, settings().bins, 1e9);
  const BulkByPhase csv = bulk_from_table(ProfileTable(dir.file("profiles.csv")));
  ASSERT_EQ(csv.phases.size(), 2u);
  for (int q = 0; q < 2; ++q) {
    const BulkRow &a = blocks.phases[q], &b = csv.phases[q];
    EXPECT_NEAR(b.bvf, a.bvf, 1e-9); // the CSV's 10 digits
    EXPECT_NEAR(b.bns, a.bns, 1e-9);
    EXPECT_EQ(b.surface, a.surface);
  }
  EXPECT_NEAR(csv.phases[0].bvf_se, 2.0 / 3.0 * t.err(0, 1, t.field("phi")), 1e-9);
  // a plateau is said of the blocks' errors only, and only of an SE they gave
  EXPECT_TRUE(std::isnan(csv.phases[0].plateau[1]));
  const BulkRow &r = blocks.phases[0];
  const double se[] = {r.bns_se,    r.bvf_se,      r.u_surface_se,      r.mu_zz_se,
                       r.u_mean_se, r.a_over_b_se, r.a_over_b_force_se, r.c_over_d_se};
  static_assert(sizeof(se) / sizeof(se[0]) == std::tuple_size_v<decltype(r.plateau)>);
  int flagged = 0;
  for (std::size_t i = 0; i < r.plateau.size(); ++i) {
    const double flag = r.plateau[i];
    if (std::isfinite(se[i])) {
      EXPECT_TRUE(flag == 0.0 || flag == 1.0) << i;
      ++flagged;
    } else {
      EXPECT_TRUE(std::isnan(flag)) << i;
    }
  }
  EXPECT_GE(flagged, 2); // BNS and BVF have their SEs
}

namespace {

constexpr int kPhases = 8;
constexpr std::int64_t kShortPeriod = 1000; // f = 10 at dt 1e-4
const double kSpread[8] = {1.0, 1.2, 0.9, 1.1, 1.3, 0.8, 1.0, 1.05};

// Eight cycles of 8 phases of a bed of bins 0-5 (4 particles each) under a sparse bin 6,
// bouncing as a whole (u_z = U sin(2 pi phase)), the particles of bin k spread in v_z by
// +-s_c 0.1 k in cycle c, in v_x by (0.5 + 0.1 k) times that about u_x = 0.1 k: a kinetic
// stress, no contacts (an empty contact frame, so that stresses are defined), the same a_z
// in every cycle, A scaling as s_c^2, the stress ratio -(0.5 + 0.1 k) in every cycle.
BulkByPhase spread_bed(FieldTable &t, std::array<double, 3> gravity = {0, 0, -1}) {
  ProfileSettings s = settings();
  s.gravity = gravity;
  ProfileAccumulator acc(s, PhaseClock(1e-4, 10.0, kPhases, 0, kShortPeriod));
  const ContactFrame none;
  for (int c = 0; c < 8; ++c) {
    for (int q = 0; q < kPhases; ++q) {
      std::vector<double> z;
      for (int k = 0; k <= 5; ++k) {
        put(z, k, 4);
      }
      put(z, 6, 1);
      auto f = test::column(c * kShortPeriod + q * kShortPeriod / kPhases, z);
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double k = std::floor(f.z[i]);
        const double spread = (i % 2 ? 1.0 : -1.0) * kSpread[c] * 0.1 * k;
        f.vz[i] = 1e-3 * std::sin(2 * std::numbers::pi * q / kPhases) + spread;
        f.vx[i] = 0.1 * k + (0.5 + 0.1 * k) * spread; // u_x = 0.1 k, tau / s_zz = -(0.5 + 0.1 k)
      }
      acc.add(f, &none, nullptr);
    }
  }
  t = compute_fields(acc, 1.0);
  return bulk_by_phase(acc, t, shown_bins(t, acc.settings().bins, 1e9), 1.0);
}

// The blocking error of a ratio that scales as s_c^2 from cycle to cycle, r over the run.
double cycle_scaled_se(double r) {
  double mean_s2 = 0;
  for (double s : kSpread) {
    mean_s2 += s * s / 8;
  }
  std::vector<double> cycles;
  for (double s : kSpread) {
    cycles.push_back(r * s * s / mean_s2);
  }
  return blocking_se(cycles).se;
}

} // namespace

// The normal balance over the bulk, sum A / sum B over bins 2-4, is the table's own
// (A = -d sigma_zz/dz, B = rho_p phi (g cos theta + a_z)); its error comes from the
// cycles: each cycle's ratio is s_c^2 / mean(s^2) times the whole run's, and the error is
// that series' blocking error (a mean of the bins' or phases' errors is not).
TEST(Bulk, MomentumBalanceOverTheBulkTakesItsErrorFromTheCycles) {
  FieldTable t;
  const BulkByPhase b = spread_bed(t);
  for (int q = 0; q < kPhases; ++q) {
    double a = 0, B = 0;
    for (std::size_t k = 2; k <= 4; ++k) {
      a -= t.at(q, k, t.field("dszz_dz"));
      B += t.at(q, k, t.field("phi")) * (1.0 + t.at(q, k, t.field("az")));
    }
    const BulkRow &r = b.phases[static_cast<std::size_t>(q)];
    ASSERT_GT(std::fabs(a), 1e-3);
    EXPECT_NEAR(r.a_over_b, a / B, 1e-12) << q;
    EXPECT_NEAR(r.a_over_b_se, cycle_scaled_se(a / B), 1e-9) << q;
    EXPECT_GT(r.a_over_b_se, 1e-3) << q;
    // the highest bulk bin is 5: u_surface from bin 4, the stress ratio over bins 1-5
    EXPECT_NEAR(r.surface, 6.0, 1e-12);
    EXPECT_NEAR(r.u_surface, 0.4, 1e-9) << q;
    EXPECT_NEAR(r.mu_zz, -0.8, 1e-9) << q;
    EXPECT_LT(r.mu_zz_se, 1e-9) << q;
  }
  EXPECT_NEAR(b.cycle.u_surface, 0.4, 1e-9);
  // u_mean: the mass-weighted u_x of bins 1-6 (the base's bin 0, at rest, left out)
  double mass = 0, momentum = 0;
  for (std::size_t k = 1; k < t.nbins; ++k) {
    const double rho = t.at(0, k, t.field("rho"));
    if (rho > 0) {
      mass += rho;
      momentum += rho * t.at(0, k, t.field("ux"));
    }
  }
  EXPECT_NEAR(b.phases[0].u_mean, momentum / mass, 1e-12);
  EXPECT_GT(b.phases[0].u_mean, 0.26); // 0.28; with bin 0's 4 particles at rest 0.24
}

// The tangential balance over the same bins, sum C / sum D (C = d sigma_zx / dz, D = rho_p
// phi g sin theta: g_x = 0.5 here), with its error from the cycles as A/B's: sigma_zx
// scales as s_c^2 as sigma_zz does.
TEST(Bulk, TangentialBalanceOverTheBulkTakesItsErrorFromTheCycles) {
  FieldTable t;
  const BulkByPhase b = spread_bed(t, {0.5, 0, -0.8});
  for (int q = 0; q < kPhases; ++q) {
    double c = 0, d = 0;
    for (std::size_t k = 2; k <= 4; ++k) {
      c += t.at(q, k, t.field("dszx_dz"));
      d += t.at(q, k, t.field("phi")) * 0.5;
    }
    const BulkRow &r = b.phases[static_cast<std::size_t>(q)];
    ASSERT_GT(std::fabs(c), 1e-3);
    EXPECT_NEAR(r.c_over_d, c / d, 1e-12) << q;
    EXPECT_NEAR(r.c_over_d_se, cycle_scaled_se(c / d), 1e-9) << q;
    EXPECT_TRUE(r.plateau[7] == 0.0 || r.plateau[7] == 1.0) << q;
  }
  // without a slope (g_x = 0) D is 0: no ratio, not a crash
  FieldTable flat;
  EXPECT_FALSE(std::isfinite(spread_bed(flat).phases[0].c_over_d));
}

// Unvibrated, blocks of 2 frames of 9 (the last block cut): the cycle mean is the one
// phase, its errors from the same whole blocks.
TEST(Bulk, UnvibratedCycleMeanIsThePhase) {
  ProfileSettings s = settings();
  s.frames_per_block = 2;
  ProfileAccumulator acc(s, PhaseClock::none(1e-4));
  const int n[9] = {5, 3, 6, 4, 2, 4, 5, 3, 7};
  for (int i = 0; i < 9; ++i) {
    std::vector<double> z;
    put(z, 0, 4);
    put(z, 1, n[i]);
    for (int k = 2; k <= 4; ++k) {
      put(z, k, 4);
    }
    put(z, 5, 1);
    acc.add(test::column(i * 100, z), nullptr, nullptr);
  }
  const FieldTable t = compute_fields(acc, 1.0);
  const BulkByPhase b = bulk_by_phase(acc, t, shown_bins(t, s.bins, 1e9), 1.0);
  EXPECT_GT(b.phases[0].bvf_se, 1e-3);
  EXPECT_EQ(b.cycle.bvf_se, b.phases[0].bvf_se);
  EXPECT_EQ(b.cycle.bvf, b.phases[0].bvf);
  EXPECT_EQ(b.cycle.plateau[1], b.phases[0].plateau[1]);
  EXPECT_EQ(b.cycles, 4u);
}

// Profile accumulation and fields (SPEC.md 4): conservation of volume and of the
// contact virial under binning, kinetic stress about the phase-resolved mean, periodic
// branch vectors, method-of-planes traction, block errors.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "cg/profile_fields.hpp"
#include "synthetic.hpp"

using namespace chutepost;
using test::column;

namespace {

ProfileSettings settings() {
  ProfileSettings s;
  s.bins = DepthBins{0.0, 1.0};
  s.gravity = {0.0, 0.0, -1.0};
  s.base_top = 0.0;
  s.flow_types = {2};
  s.frames_per_block = 1;
  return s;
}

constexpr double kArea = 24.0; // 6 x 4

} // namespace

TEST(Profiles, VolumeFractionSumsToParticleVolume) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  const auto f = test::random_frame(0, 200, 9);
  ProfileSettings s = settings();
  s.base_top = 3.9; // all flow particles (z >= 4.5, r = 0.5) above the bins' floor
  ProfileAccumulator a(s, PhaseClock::none(1e-4));
  a.add(f, nullptr, nullptr);
  const FieldTable t = compute_fields(a, 1.0);
  double sum = 0;
  for (std::size_t k = 0; k < t.nbins; ++k) {
    sum += t.at(0, k, t.field("phi")) * kArea * 1.0;
  }
  EXPECT_NEAR(sum, 200 * 4.0 / 3.0 * std::numbers::pi * 0.125, 1e-10);
  EXPECT_EQ(a.volume_below(), 0.0);
}

TEST(Profiles, RigidTranslationHasNoKineticStress) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  for (int s = 0; s < 4; ++s) {
    auto f = test::random_frame(s, 100, 20 + s);
    for (std::size_t i = 0; i < f.size(); ++i) {
      f.vx[i] = 1.5;
      f.vy[i] = -0.25;
      f.vz[i] = 0.125;
    }
    acc.add(f, nullptr, nullptr);
  }
  const FieldTable t = compute_fields(acc, 1.0);
  for (std::size_t k = 0; k < t.nbins; ++k) {
    if (t.samples[k] == 0) {
      continue;
    }
    EXPECT_NEAR(t.at(0, k, t.field("ux")), 1.5, 1e-12);
    for (const char *c : {"sk_xx", "sk_xz", "sk_yy", "sk_zz", "sk_zx"}) {
      EXPECT_NEAR(t.at(0, k, t.field(c)), 0.0, 1e-12) << c << " bin " << k;
    }
  }
}

TEST(Profiles, KnownVelocitySpreadGivesItsVariance) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  auto f = column(0, std::vector<double>(10, 2.5)); // ten particles in bin 2
  for (std::size_t i = 0; i < 10; ++i) {
    f.vx[i] = 0.7 + (i % 2 ? 0.3 : -0.3);
  }
  acc.add(f, nullptr, nullptr);
  const FieldTable t = compute_fields(acc, 1.0);
  EXPECT_NEAR(t.at(0, 2, t.field("ux")), 0.7, 1e-14);
  EXPECT_NEAR(t.at(0, 2, t.field("sk_xx")), 10 * 0.09 / kArea, 1e-14);
  EXPECT_NEAR(t.at(0, 2, t.field("Tg")), (10 * 0.09 / kArea) / 3 / (10 / kArea), 1e-14);
}

TEST(Profiles, KineticStressIsAboutThePhaseResolvedMean) {
  // the bed moves rigidly up and down with the base: no granular temperature
  ProfileAccumulator acc(settings(), PhaseClock(1e-4, 1.0, 2, 0, 10000));
  for (int cyc = 0; cyc < 3; ++cyc) {
    for (int half = 0; half < 2; ++half) {
      auto f = column(cyc * 10000 + half * 5000, std::vector<double>(8, 1.5));
      for (auto &v : f.vz) {
        v = half ? -0.4 : 0.4;
      }
      acc.add(f, nullptr, nullptr);
    }
  }
  const FieldTable t = compute_fields(acc, 1.0);
  for (int p = 0; p < 2; ++p) {
    EXPECT_NEAR(t.at(p, 1, t.field("uz")), p ? -0.4 : 0.4, 1e-14);
    EXPECT_NEAR(t.at(p, 1, t.field("sk_zz")), 0.0, 1e-14);
  }
  EXPECT_EQ(t.nblocks, 3u);
  EXPECT_EQ(t.frames[0], 3.0);
}

namespace {

constexpr int kPhases = 8;
constexpr std::int64_t kPeriod = 1000; // steps at dt 1e-4: T = 0.1 t0, f = 10

// A bed bouncing as a whole, u_z = U_c sin(2 pi phase) in cycle c, one frame per phase;
// `cut`: a last cycle with only phases 0-3 and U = 50; `twice`: cycle 1's phase 3 dumped
// twice (uneven frame counts).
FieldTable bouncing_bed(bool cut, bool twice) {
  ProfileAccumulator acc(settings(), PhaseClock(1e-4, 10.0, kPhases, 0, kPeriod));
  const double U[5] = {1.0, 2.0, 3.0, 6.0, 50.0};
  for (int c = 0; c < (cut ? 5 : 4); ++c) {
    for (int q = 0; q < (c == 4 ? 4 : kPhases); ++q) {
      for (int n = 0; n < (twice && c == 1 && q == 3 ? 2 : 1); ++n) {
        auto f = column(c * kPeriod + q * kPeriod / kPhases, {0.6, 1.4, 2.3, 3.2, 4.1});
        for (auto &v : f.vz) {
          v = U[c] * std::sin(2 * std::numbers::pi * q / kPhases);
        }
        acc.add(f, nullptr, nullptr);
      }
    }
  }
  return compute_fields(acc, 1.0);
}

// d/dt at phase p of the phase series x, through its discrete Fourier series written
// out (harmonics 1-3 of 8 phases over the period T = 0.1), x_q given by the table
double fourier_derivative(const FieldTable &t, std::size_t f, int p) {
  double d = 0;
  for (int q = 0; q < kPhases; ++q) {
    for (int k = 1; 2 * k < kPhases; ++k) {
      d -= 4 * std::numbers::pi * k / (kPhases * 0.1) *
           std::sin(2 * std::numbers::pi * k * (p - q) / kPhases) * t.at(q, 2, f);
    }
  }
  return d;
}

} // namespace

// The bed's acceleration (az, the phase derivative of u_z) takes its error from the
// cycles: a bed bouncing as a whole, u_z = U_c sin(2 pi phase) with U_c = 1, 2, 3, 6 in
// four cycles of T = 0.1, has a_z = 2 pi U cos(2 pi phase) / T as uncertain, relatively,
// as U (3 +/- sqrt(14 / 12)) at every phase; the phases' errors taken as independent give
// an error that does not follow cos(2 pi phase): sqrt(2) times too large at phase 0, and
// 7.7 sqrt(14 / 12) / T at phase 2/8, where a_z = 0 in every cycle.
TEST(Profiles, BedAccelerationErrorComesFromTheCycles) {
  const FieldTable t = bouncing_bed(false, false);
  const auto az = t.field("az"), uz = t.field("uz");
  const double omega = 2 * std::numbers::pi / 0.1;
  for (int q = 0; q < kPhases; ++q) {
    const double amp = omega * std::cos(2 * std::numbers::pi * q / kPhases);
    EXPECT_NEAR(t.at(q, 2, az), 3.0 * amp, 1e-9) << q;
    EXPECT_NEAR(t.err(q, 2, az), std::sqrt(14.0 / 12.0) * std::fabs(amp), 1e-9) << q;
    EXPECT_NEAR(t.err(q, 2, uz),
                std::sqrt(14.0 / 12.0) * std::fabs(std::sin(2 * std::numbers::pi * q / kPhases)),
                1e-9);
  }
  // the old estimate, for contrast: the same weights, the phases' errors independent
  const auto independent = [&](int p) {
    double var = 0;
    for (int q = 0; q < kPhases; ++q) {
      double w = 0;
      for (int k = 1; 2 * k < kPhases; ++k) {
        w -= 4 * std::numbers::pi * k / (kPhases * 0.1) *
             std::sin(2 * std::numbers::pi * k * (p - q) / kPhases);
      }
      var += w * w * t.err(q, 2, uz) * t.err(q, 2, uz);
    }
    return std::sqrt(var);
  };
  EXPECT_NEAR(independent(0) / t.err(0, 2, az), std::sqrt(2.0), 1e-9);
  EXPECT_GT(independent(2), omega);
}

// A cut last cycle (phases 0-3 only, U = 50) enters the value, not the error; a phase
// dumped twice in one cycle (uneven frame counts) leaves that cycle in the error.
TEST(Profiles, BedAccelerationErrorTakesEveryCycleWithAllPhases) {
  const FieldTable clean = bouncing_bed(false, false), t = bouncing_bed(true, true);
  const auto az = t.field("az"), uz = t.field("uz");
  for (int q = 0; q < kPhases; ++q) {
    EXPECT_NEAR(t.at(q, 2, az), fourier_derivative(t, uz, q), 1e-9) << q;
    EXPECT_NEAR(t.err(q, 2, az), clean.err(q, 2, az), 1e-9) << q;
  }
  EXPECT_GT(std::fabs(t.at(1, 2, az) - clean.at(1, 2, az)), 1.0); // the cut cycle is in
}

// The bin's acceleration straight from the particles' forces (gravity in): mean F_z / m of
// the particles centred in the bin, here 2.5 and -0.5 on unit masses in bin 2; a run
// whose dumps carry no forces has none (not a number, not 0).
TEST(Profiles, BinAccelerationComesFromTheForces) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  auto f = column(0, {0.6, 2.2, 2.8});
  f.fz = {7.0, 2.5, -0.5};
  acc.add(f, nullptr, nullptr);
  const FieldTable t = compute_fields(acc, 1.0);
  EXPECT_NEAR(t.at(0, 2, t.field("az_force")), 1.0, 1e-14);
  EXPECT_NEAR(t.at(0, 0, t.field("az_force")), 7.0, 1e-14);
  ProfileAccumulator bare(settings(), PhaseClock::none(1e-4));
  f.has_force = false;
  bare.add(f, nullptr, nullptr);
  EXPECT_TRUE(std::isnan(compute_fields(bare, 1.0).at(0, 2, t.field("az_force"))));
}

// Unvibrated runs have no phase derivative: az is not a number, not a silent 0.
TEST(Profiles, UnvibratedRunsHaveNoBedAcceleration) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  for (int s = 0; s < 4; ++s) {
    acc.add(column(s, {0.6, 1.4}), nullptr, nullptr);
  }
  const FieldTable t = compute_fields(acc, 1.0);
  EXPECT_TRUE(std::isnan(t.at(0, 1, t.field("az"))));
}

TEST(Profiles, BinnedContactStressSumsToTheTotalVirial) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  const auto atoms = column(0, {0.6, 1.4, 2.3, 3.9, 5.2});
  ContactFrame c;
  c.header.step = 0;
  auto add = [&](int i, int j, std::array<double, 3> f) {
    c.id_i.push_back(i + 1);
    c.id_j.push_back(j + 1);
    c.pos_i.push_back({atoms.x[i], atoms.y[i], atoms.z[i]});
    c.pos_j.push_back({atoms.x[j], atoms.y[j], atoms.z[j]});
    c.force.push_back(f);
  };
  add(1, 0, {0.2, 0.1, 3.0});
  add(2, 1, {-0.5, 0.0, 2.0});
  add(3, 2, {0.1, 0.3, 1.5});
  add(4, 3, {0.0, -0.2, 0.7});
  acc.add(atoms, &c, nullptr);
  const FieldTable t = compute_fields(acc, 1.0);
  const auto &virial = acc.virial_total();
  const char *names[9] = {"sc_xx", "sc_xy", "sc_xz", "sc_yx", "sc_yy",
                          "sc_yz", "sc_zx", "sc_zy", "sc_zz"};
  for (int e = 0; e < 9; ++e) {
    double sum = 0;
    for (std::size_t k = 0; k < t.nbins; ++k) {
      const double v = t.at(0, k, t.field(names[e]));
      sum += std::isfinite(v) ? v * kArea : 0.0;
    }
    EXPECT_NEAR(sum, virial[static_cast<std::size_t>(e)], 1e-12) << names[e];
  }
  EXPECT_NE(virial[8], 0.0);
  // coordination: 8 contact ends over 5 particles, per bin
  EXPECT_NEAR(t.at(0, 0, t.field("coord")), 1.0, 1e-14); // particle 1: one contact
  EXPECT_NEAR(t.at(0, 1, t.field("coord")), 2.0, 1e-14);
}

// The stress gradient's error comes from its own blocks: a bed whose load swings as a
// whole (every contact force times lambda = 1, 2, 3, 6 in four blocks) has a gradient as
// uncertain, relatively, as lambda (3 +/- sqrt(14 / 12)); errors of the bins taken as
// independent would give it sqrt(se_a^2 + se_b^2) / 2 dz, hypot(s_a, s_b) / |s_a - s_b|
// times more: 1.6 here, tens of times in a deep bed, whose stress changes by a few
// percent per bin.
TEST(Profiles, StressGradientErrorsComeFromTheBlocks) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  const double lambda[4] = {1.0, 2.0, 3.0, 6.0};
  for (int s = 0; s < 4; ++s) {
    const auto atoms = column(s, {0.6, 1.4, 2.3, 3.2, 4.1});
    ContactFrame c;
    c.header.step = s;
    for (int i = 1; i < 5; ++i) { // a chain carrying the weight above each contact
      c.id_i.push_back(i + 1);
      c.id_j.push_back(i);
      c.pos_i.push_back({atoms.x[i], atoms.y[i], atoms.z[i]});
      c.pos_j.push_back({atoms.x[i - 1], atoms.y[i - 1], atoms.z[i - 1]});
      c.force.push_back({0.0, 0.0, lambda[s] * (5 - i)});
    }
    acc.add(atoms, &c, nullptr);
  }
  const FieldTable t = compute_fields(acc, 1.0);
  const auto zz = t.field("s_zz"), grad = t.field("dszz_dz");
  const double d = (t.at(0, 3, zz) - t.at(0, 1, zz)) / 2.0;
  ASSERT_NE(d, 0.0);
  EXPECT_NEAR(t.at(0, 2, grad), d, 1e-12 * std::fabs(d));
  EXPECT_NEAR(t.err(0, 2, grad) / std::fabs(d), std::sqrt(14.0 / 12.0) / 3.0, 1e-12);
  const double independent = std::hypot(t.err(0, 3, zz), t.err(0, 1, zz)) / 2.0;
  const double s1 = t.at(0, 1, zz), s3 = t.at(0, 3, zz);
  EXPECT_NEAR(independent / t.err(0, 2, grad), std::hypot(s1, s3) / std::fabs(s3 - s1), 1e-9);
}

TEST(Profiles, PeriodicContactUsesTheMinimumImage) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  auto atoms = column(0, {2.5, 2.5});
  atoms.x = {0.2, 5.7}; // 0.5 apart across x = 0
  ContactFrame c;
  c.id_i = {1};
  c.id_j = {2};
  c.pos_i = {{0.2, 1.0, 2.5}};
  c.pos_j = {{5.7, 1.0, 2.5}};
  c.force = {{2.0, 0.0, 0.0}};
  acc.add(atoms, &c, nullptr);
  const FieldTable t = compute_fields(acc, 1.0);
  EXPECT_NEAR(t.at(0, 2, t.field("sc_xx")), 0.5 * 2.0 / kArea, 1e-14);
}

TEST(Profiles, BaseContactBranchRunsFromTheContactPoint) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  auto atoms = column(0, {0.45});
  atoms.id.push_back(99); // a base sphere below z = 0
  atoms.type.push_back(1);
  atoms.x.push_back(0.5);
  atoms.y.push_back(1.0);
  atoms.z.push_back(-0.5);
  for (auto *v : {&atoms.vx, &atoms.vy, &atoms.vz, &atoms.fx, &atoms.fy, &atoms.fz}) {
    v->push_back(0.0);
  }
  atoms.radius.push_back(0.5);
  atoms.mass.push_back(1.0);
  ContactFrame c;
  c.id_i = {99}; // the base sphere is i: force on i is minus the force on the flow sphere
  c.id_j = {1};
  c.pos_i = {{0.5, 1.0, -0.5}};
  c.pos_j = {{0.5, 1.0, 0.45}};
  c.force = {{0.0, 0.0, -4.0}};
  c.contact_point = {{0.5, 1.0, -0.025}};
  c.has_contact_point = true;
  acc.add(atoms, &c, nullptr);
  const FieldTable t = compute_fields(acc, 1.0);
  // branch 0.475 long, 0.45 of it above z = 0; b_z f_z = 0.475 * 4
  EXPECT_NEAR(t.at(0, 0, t.field("sc_zz")), 0.45 / 0.475 * 0.475 * 4.0 / kArea, 1e-14);
  EXPECT_NEAR(t.at(0, 0, t.field("coord")), 1.0, 1e-14);
}

TEST(Profiles, BaseContactWithoutContactPointEndsAtTheBaseRadius) {
  // a base sphere of radius 0.6 at z = 0.2 touching a flow sphere (radius 0.5) at z = 1.5,
  // dumped without contact points: the branch ends on the line of centres at the base
  // sphere's radius, z_c = 0.2 + 0.6 / 1.1 * 1.3 (the midpoint of the centres would be 0.85)
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  auto atoms = column(0, {1.5});
  atoms.id.push_back(99);
  atoms.type.push_back(1);
  atoms.x.push_back(0.5);
  atoms.y.push_back(1.0);
  atoms.z.push_back(0.2);
  for (auto *v : {&atoms.vx, &atoms.vy, &atoms.vz, &atoms.fx, &atoms.fy, &atoms.fz}) {
    v->push_back(0.0);
  }
  atoms.radius.push_back(0.6);
  atoms.mass.push_back(1.0);
  ContactFrame c;
  c.id_i = {1};
  c.id_j = {99};
  c.pos_i = {{0.5, 1.0, 1.5}};
  c.pos_j = {{0.5, 1.0, 0.2}};
  c.force = {{0.0, 0.0, 4.0}};
  acc.add(atoms, &c, nullptr);
  const FieldTable t = compute_fields(acc, 1.0);
  const double zc = 0.2 + 0.6 / 1.1 * 1.3;
  EXPECT_NEAR(t.at(0, 0, t.field("sc_zz")), (1.0 - zc) * 4.0 / kArea, 1e-14);
  EXPECT_NEAR(t.at(0, 1, t.field("sc_zz")), 0.5 * 4.0 / kArea, 1e-14);
}

TEST(Profiles, MethodOfPlanesWeighsWhatIsAbove) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  auto atoms = column(0, {0.25, 1.5, 1.75, 3.5});
  // each sphere pushed up by its contacts with w: F - m g = (0, 0, w)
  const double w[4] = {1.0, 2.0, 3.0, 4.0};
  for (std::size_t i = 0; i < 4; ++i) {
    atoms.fz[i] = w[i] - atoms.mass[i];
  }
  acc.add(atoms, nullptr, nullptr);
  const FieldTable t = compute_fields(acc, 1.0);
  const auto mop = t.field("mop_zz");
  // bin k averages the planes z in [k, k+1]: weight clip(z_i - k, 0, 1)
  EXPECT_NEAR(t.at(0, 0, mop), (0.25 * 1 + 2 + 3 + 4) / kArea, 1e-14);
  EXPECT_NEAR(t.at(0, 1, mop), (0.5 * 2 + 0.75 * 3 + 4) / kArea, 1e-14);
  EXPECT_NEAR(t.at(0, 2, mop), 4.0 / kArea, 1e-14);
  EXPECT_NEAR(t.at(0, 3, mop), 0.5 * 4.0 / kArea, 1e-14);
}

TEST(Profiles, BlockErrorsComeFromTheScatterOfBlocks) {
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  const double ux[4] = {1.0, 2.0, 3.0, 6.0};
  for (int s = 0; s < 4; ++s) {
    auto f = column(s, std::vector<double>(4, 1.5));
    for (auto &v : f.vx) {
      v = ux[s];
    }
    acc.add(f, nullptr, nullptr);
  }
  const FieldTable t = compute_fields(acc, 1.0);
  EXPECT_EQ(t.nblocks, 4u);
  EXPECT_NEAR(t.at(0, 1, t.field("ux")), 3.0, 1e-14);
  // mean 3, sample variance (4 + 1 + 0 + 9) / 3, standard error sqrt(var / 4)
  EXPECT_NEAR(t.err(0, 1, t.field("ux")), std::sqrt(14.0 / 3.0 / 4.0), 1e-14);
}

TEST(Profiles, ManyBlocksAreMergedInPairs) {
  ProfileSettings s = settings();
  s.max_blocks = 4;
  ProfileAccumulator acc(s, PhaseClock::none(1e-4));
  for (int k = 0; k < 9; ++k) {
    acc.add(column(k, {1.5}), nullptr, nullptr);
  }
  EXPECT_LE(acc.blocks().size(), 4u);
  EXPECT_EQ(acc.block_length(), 4); // 5 blocks of 1 -> 3 of 2; 5 of 2 -> 3 of 4
  double frames = 0;
  for (const auto &[key, b] : acc.blocks()) {
    frames += b.frames[0];
  }
  EXPECT_EQ(frames, 9.0);
}

namespace {

// Standard error of the mean of n values of a stationary AR(1) series x_k = rho x_{k-1}
// + e_k, var(e) = 1: var(mean) = s2 / n (1 + 2 sum_k (1 - k/n) rho^k), s2 = 1/(1-rho^2).
double ar1_true_se(double rho, std::size_t n) {
  double sum = 1.0, rk = 1.0;
  for (std::size_t k = 1; k < n; ++k) {
    rk *= rho;
    sum += 2.0 * (1.0 - static_cast<double>(k) / static_cast<double>(n)) * rk;
  }
  return std::sqrt(sum / (1.0 - rho * rho) / static_cast<double>(n));
}

// One realisation: one flow particle whose x velocity is an AR(1) series, one frame each;
// returns the fields' ux of its bin (value, se, plateau).
std::array<double, 3> ar1_profile(double rho, std::size_t n, std::mt19937 &gen) {
  std::normal_distribution<double> noise(0.0, 1.0);
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  double x = noise(gen) / std::sqrt(1.0 - rho * rho); // stationary start
  for (std::size_t s = 0; s < n; ++s) {
    auto f = column(static_cast<std::int64_t>(s), {1.5});
    f.vx[0] = x;
    acc.add(f, nullptr, nullptr);
    x = rho * x + noise(gen);
  }
  const FieldTable t = compute_fields(acc, 1.0);
  const std::size_t g = t.index(0, 1, t.field("ux"));
  return {t.value[g], t.se[g], t.plateau[g]};
}

} // namespace

TEST(Profiles, BlockingFindsTheErrorOfCorrelatedSeries) {
  // correlation time (1 + rho) / (1 - rho) / 2 = 9.5 frames; 512 frames
  const double rho = 0.9;
  const std::size_t n = 512;
  const double truth = ar1_true_se(rho, n);
  std::mt19937 gen(20261215);
  double se2 = 0;
  const int realisations = 200;
  int plateaus = 0;
  for (int r = 0; r < realisations; ++r) {
    const auto [value, se, plateau] = ar1_profile(rho, n, gen);
    se2 += se * se;
    plateaus += plateau > 0 ? 1 : 0;
  }
  const double rms = std::sqrt(se2 / realisations);
  EXPECT_NEAR(rms / truth, 1.0, 0.2) << "true SE " << truth << ", blocked " << rms;
  EXPECT_GT(plateaus, realisations * 3 / 4);
}

TEST(Profiles, BlockingFlagsASeriesShorterThanItsMemory) {
  // correlation time about 100 frames in a 64-frame series: no plateau can be reached
  std::mt19937 gen(15485863);
  int flagged = 0;
  for (int r = 0; r < 50; ++r) {
    flagged += ar1_profile(0.99, 64, gen)[2] == 0.0 ? 1 : 0;
  }
  EXPECT_GE(flagged, 45);
}

TEST(Profiles, BlockingLeavesOutTheOldestUnitsForEqualBlocks) {
  // 9 frames: blocks of 2 hold frames (1,2) ... (7,8); frame 0 (ux 100) is left out of
  // them, so SE(2) = 0, which the criterion takes
  ProfileAccumulator acc(settings(), PhaseClock::none(1e-4));
  const double ux[9] = {100, 1, 1, 1, 1, 1, 1, 1, 1};
  for (int s = 0; s < 9; ++s) {
    auto f = column(s, {1.5});
    f.vx[0] = ux[s];
    acc.add(f, nullptr, nullptr);
  }
  const FieldTable t = compute_fields(acc, 1.0);
  const std::size_t g = t.index(0, 1, t.field("ux"));
  EXPECT_NEAR(t.value[g], 108.0 / 9.0, 1e-12); // the mean uses every frame
  EXPECT_GT(t.block_units[g], 1.0);
  EXPECT_EQ(t.block_count[g], 8.0 / t.block_units[g]);
  EXPECT_EQ(t.se[g], 0.0);
}

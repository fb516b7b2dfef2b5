// Momentum balance on synthetic profiles with known answers (SPEC.md 5).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>

#include "cg/balance.hpp"
#include "synthetic.hpp"

using namespace chutepost;

namespace {

// A Bagnold profile in a bed of depth H and uniform phi, moving along z with u_z(phase)
// and carrying the weight of what lies above under the acceleration a_z(phase):
// s_zz = rho_p phi (cos(theta) + a_z) (H - z), s_zx = -rho_p phi sin(theta) (H - z).
// With `gradients`, also chutepost profiles' stress gradients (dszz_dz, dszx_dz), their
// errors 0.001 where the stresses' own are 0.01; with `accel`, their bed acceleration
// (az = a_z(phase), error 0.0005) and the same from the forces (az_force, error 0.002).
std::string write_profiles(const test::TempDir &dir, double theta, int nphase,
                           const std::function<double(double)> &uz,
                           const std::function<double(double)> &az, bool gradients = false,
                           bool accel = false) {
  const double rho_p = 6 / std::numbers::pi, phi = 0.58, H = 20,
               th = theta * std::numbers::pi / 180;
  const std::string path = dir.file("profiles.csv");
  std::ofstream o(path);
  o.precision(17);
  o << "phase_bin,phase,z_lo,z_mid,z_hi,phi,phi_se,ux,ux_se,uz,uz_se,s_zz,s_zz_se,s_zx,s_zx_se,"
       "mop_zz,mop_zz_se,sk_zz,sk_zz_se"
    << (gradients ? ",dszz_dz,dszz_dz_se,dszx_dz,dszx_dz_se" : "")
    << (accel ? ",az,az_se,az_force,az_force_se\n" : "\n");
  for (int p = 0; p < nphase; ++p) {
    const double phase = double(p) / nphase, weight = std::cos(th) + az(phase);
    for (int k = 0; k < 24; ++k) {
      const double z = k + 0.5, depth = std::max(H - z, 0.0);
      const double ph = k < H ? phi : 0.0;
      o << p << ',' << phase << ',' << k << ',' << z << ',' << k + 1 << ',' << ph << ",0.001,"
        << std::pow(H, 1.5) - std::pow(depth, 1.5) << ",0.01," << uz(phase) << ",0.001,"
        << rho_p * ph * weight * depth << ",0.01," << -rho_p * ph * std::sin(th) * depth << ",0.01,"
        << rho_p * ph * weight * depth << ",0.01,0,0";
      if (gradients) { // d/dz of (H - z) inside the bed
        const double slope = k < H ? -1.0 : 0.0;
        o << ',' << rho_p * ph * weight * slope << ",0.001," << -rho_p * ph * std::sin(th) * slope
          << ",0.001";
      }
      if (accel) {
        o << ',' << az(phase) << ",0.0005," << az(phase) << ",0.002";
      }
      o << '\n';
    }
  }
  return path;
}

double none(double) {
  return 0.0;
}

} // namespace

TEST(Balance, HydrostaticBagnoldProfileGivesRatiosOfOne) {
  test::TempDir dir;
  const ProfileTable t(write_profiles(dir, 24, 1, none, none));
  BalanceSettings s;
  s.theta_deg = 24;
  s.rho_p = 6 / std::numbers::pi;
  const auto rows = momentum_balance(t, s);
  int checked = 0;
  for (const auto &r : rows) {
    if (r.z_mid > 1 && r.z_mid < 19) { // clear of the base and the surface
      EXPECT_NEAR(r.A_over_B, 1.0, 1e-12) << r.z_mid;
      EXPECT_NEAR(r.C_over_D, 1.0, 1e-12) << r.z_mid;
      EXPECT_GT(r.A_over_B_se, 0.0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 18);
}

// The stress gradients and their errors are chutepost profiles' own where the table
// has them (their errors from the blocks), not differences of bins taken as independent.
TEST(Balance, StressGradientsComeFromTheProfilesWhereGiven) {
  test::TempDir dir;
  const ProfileTable t(write_profiles(dir, 24, 1, none, none, true));
  BalanceSettings s;
  s.theta_deg = 24;
  s.rho_p = 6 / std::numbers::pi;
  int checked = 0;
  for (const auto &r : momentum_balance(t, s)) {
    if (r.z_mid > 1 && r.z_mid < 19) {
      EXPECT_NEAR(r.A_over_B, 1.0, 1e-12) << r.z_mid;
      EXPECT_NEAR(r.C_over_D, 1.0, 1e-12) << r.z_mid;
      EXPECT_DOUBLE_EQ(r.A_se, 0.001) << r.z_mid; // the column's (bins: sqrt(2) 0.01 / 2)
      EXPECT_DOUBLE_EQ(r.C_se, 0.001) << r.z_mid;
      EXPECT_TRUE(std::isnan(r.A_over_B_force)) << r.z_mid; // no az_force in this table
      ++checked;
    }
  }
  EXPECT_EQ(checked, 18);
}

TEST(Balance, BedAccelerationIsTheExactPhaseDerivativeOfUz) {
  test::TempDir dir;
  const double U = 0.2, period = 10.0;
  for (int nphase : {4, 8, 16}) {
    const ProfileTable t(write_profiles(
        dir, 19, nphase, [&](double ph) { return U * std::sin(2 * std::numbers::pi * ph); }, none));
    BalanceSettings s;
    s.theta_deg = 19;
    s.period = period;
    for (const auto &r : momentum_balance(t, s)) {
      // d/dt U sin(2 pi t / T) at t = p T / n, exactly (a centred difference gives 0.90 of
      // it at n = 8)
      const double expected =
          U * 2 * std::numbers::pi / period * std::cos(2 * std::numbers::pi * r.phase / nphase);
      EXPECT_NEAR(r.a_z, expected, 1e-12) << "nphase " << nphase << " phase " << r.phase;
    }
  }
}

// The bed's acceleration and its error are chutepost profiles' own where the table has
// them (az, its error from the blocks), not the phase derivative of u_z with the phases'
// errors taken as independent: here u_z = 0 at every phase, so a derivative would give 0.
TEST(Balance, BedAccelerationComesFromTheProfilesWhereGiven) {
  test::TempDir dir;
  const auto az = [](double ph) { return -0.5 * std::sin(2 * std::numbers::pi * ph); };
  const ProfileTable t(write_profiles(dir, 19, 8, none, az, false, true));
  BalanceSettings s;
  s.theta_deg = 19;
  s.rho_p = 6 / std::numbers::pi;
  s.period = 10.0;
  int checked = 0;
  for (const auto &r : momentum_balance(t, s)) {
    EXPECT_DOUBLE_EQ(r.a_z, az(r.phase / 8.0)) << r.phase;
    EXPECT_DOUBLE_EQ(r.a_z_se, 0.0005) << r.phase;
    EXPECT_DOUBLE_EQ(r.a_z_force_se, 0.002) << r.phase;
    if (r.z_mid > 1 && r.z_mid < 19) {
      EXPECT_NEAR(r.A_over_B, 1.0, 1e-12) << "phase " << r.phase << " z " << r.z_mid;
      EXPECT_NEAR(r.A_over_B_force, 1.0, 1e-12) << "phase " << r.phase << " z " << r.z_mid;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 8 * 18);
}

TEST(Balance, RigidBedMovingWithTheBaseIsBalancedAtEveryPhase) {
  test::TempDir dir;
  for (const double f : {0.1, 1.0, 10.0}) {
    // a bed moving rigidly with a base vibrating as A sin(2 pi phase), Gamma = A omega^2 =
    // 0.5: u_z = A omega cos(2 pi phase), a_z = -Gamma sin(2 pi phase)
    const double omega = 2 * std::numbers::pi * f, A = 0.5 / (omega * omega);
    const ProfileTable t(write_profiles(
        dir, 19, 8, [&](double ph) { return A * omega * std::cos(2 * std::numbers::pi * ph); },
        [](double ph) { return -0.5 * std::sin(2 * std::numbers::pi * ph); }));
    BalanceSettings s;
    s.theta_deg = 19;
    s.rho_p = 6 / std::numbers::pi;
    s.period = 1 / f;
    int checked = 0;
    for (const auto &r : momentum_balance(t, s)) {
      if (r.z_mid > 1 && r.z_mid < 19) {
        EXPECT_NEAR(r.A_over_B, 1.0, 1e-3) << "f " << f << " phase " << r.phase << " z " << r.z_mid;
        EXPECT_NEAR(r.C_over_D, 1.0, 1e-3) << "f " << f << " phase " << r.phase << " z " << r.z_mid;
        ++checked;
      }
    }
    EXPECT_EQ(checked, 8 * 18);
  }
}

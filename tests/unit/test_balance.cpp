// Momentum balance on synthetic profiles with known answers (SPEC.md 5).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "cg/balance.hpp"
#include "synthetic.hpp"

using namespace chutepost;

namespace {

// A Bagnold profile with hydrostatic stress in a bed of depth H and uniform phi:
// s_zz = rho_p phi cos(theta) (H - z), s_zx = -rho_p phi sin(theta) (H - z); for each
// phase the bed also moves rigidly with u_z = U sin(2 pi phase) on top of it.
std::string write_profiles(const test::TempDir &dir, double theta, int nphase, double U) {
  const double rho_p = 6 / std::numbers::pi, phi = 0.58, H = 20,
               th = theta * std::numbers::pi / 180;
  const std::string path = dir.file("profiles.csv");
  std::ofstream o(path);
  o.precision(17);
  o << "phase_bin,phase,z_lo,z_mid,z_hi,phi,phi_se,ux,ux_se,uz,uz_se,s_zz,s_zz_se,s_zx,s_zx_se,"
       "mop_zz,mop_zz_se,sk_zz,sk_zz_se\n";
  for (int p = 0; p < nphase; ++p) {
    for (int k = 0; k < 24; ++k) {
      const double z = k + 0.5, depth = std::max(H - z, 0.0);
      const double ph = k < H ? phi : 0.0;
      const double uz = U * std::sin(2 * std::numbers::pi * p / nphase);
      o << p << ',' << double(p) / nphase << ',' << k << ',' << z << ',' << k + 1 << ',' << ph
        << ",0.001," << std::pow(H, 1.5) - std::pow(depth, 1.5) << ",0.01," << uz << ",0.001,"
        << rho_p * ph * std::cos(th) * depth << ",0.01," << -rho_p * ph * std::sin(th) * depth
        << ",0.01," << rho_p * ph * std::cos(th) * depth << ",0.01,0,0\n";
    }
  }
  return path;
}

} // namespace

TEST(Balance, HydrostaticBagnoldProfileGivesRatiosOfOne) {
  test::TempDir dir;
  const ProfileTable t(write_profiles(dir, 24, 1, 0.0));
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

TEST(Balance, BedAccelerationIsTheExactPhaseDerivativeOfUz) {
  test::TempDir dir;
  const double U = 0.2, period = 10.0;
  for (int nphase : {4, 8, 16}) {
    const ProfileTable t(write_profiles(dir, 19, nphase, U));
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

namespace {

// A bed moving rigidly with a base that vibrates as A sin(2 pi phase) (Gamma = A omega^2):
// u_z = A omega cos(2 pi phase), a_z = -Gamma sin(2 pi phase), so its weight per area
// above z is rho_p phi (cos theta + a_z) (H - z): what a balanced rigid bed carries.
std::string write_rigid_bed(const test::TempDir &dir, double theta, int nphase, double period,
                            double gamma) {
  const double rho_p = 6 / std::numbers::pi, phi = 0.58, H = 20,
               th = theta * std::numbers::pi / 180, omega = 2 * std::numbers::pi / period;
  const double A = gamma / (omega * omega);
  const std::string path = dir.file("rigid.csv");
  std::ofstream o(path);
  o.precision(17);
  o << "phase_bin,phase,z_lo,z_mid,z_hi,phi,phi_se,ux,ux_se,uz,uz_se,s_zz,s_zz_se,s_zx,s_zx_se,"
       "mop_zz,mop_zz_se,sk_zz,sk_zz_se\n";
  for (int p = 0; p < nphase; ++p) {
    const double ph = 2 * std::numbers::pi * p / nphase;
    const double uz = A * omega * std::cos(ph), az = -gamma * std::sin(ph);
    for (int k = 0; k < 24; ++k) {
      const double z = k + 0.5, depth = std::max(H - z, 0.0), f = k < H ? phi : 0.0;
      o << p << ',' << double(p) / nphase << ',' << k << ',' << z << ',' << k + 1 << ',' << f
        << ",0.001,0,0.01," << uz << ",0.001," << rho_p * f * (std::cos(th) + az) * depth
        << ",0.01," << -rho_p * f * std::sin(th) * depth << ",0.01,0,0,0,0\n";
    }
  }
  return path;
}

} // namespace

TEST(Balance, RigidBedMovingWithTheBaseIsBalancedAtEveryPhase) {
  test::TempDir dir;
  for (const double f : {0.1, 1.0, 10.0}) {
    const ProfileTable t(write_rigid_bed(dir, 19, 8, 1 / f, 0.5));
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

TEST(Balance, BulkSeriesFindsTheSurfaceAndTheBulkVolumeFraction) {
  test::TempDir dir;
  const ProfileTable t(write_profiles(dir, 24, 2, 0.0));
  const auto bulk = bulk_series(t);
  ASSERT_EQ(bulk.size(), 2u);
  EXPECT_NEAR(bulk[0].bvf, 0.58, 1e-12);
  EXPECT_NEAR(bulk[0].surface, 20.0, 1e-12);
  EXPECT_NEAR(bulk[0].bns,
              6 / std::numbers::pi * 0.58 * std::cos(24 * std::numbers::pi / 180) * 19.5, 1e-9);
}

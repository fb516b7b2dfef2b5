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

TEST(Balance, BedAccelerationComesFromThePhaseDerivativeOfUz) {
  test::TempDir dir;
  const int nphase = 8;
  const double U = 0.2, period = 10.0;
  const ProfileTable t(write_profiles(dir, 19, nphase, U));
  BalanceSettings s;
  s.theta_deg = 19;
  s.period = period;
  const auto rows = momentum_balance(t, s);
  for (const auto &r : rows) {
    // centred difference of U sin(2 pi p / n) over two phase steps of T / n
    const double h = 2 * std::numbers::pi / nphase;
    const double expected =
        U * (std::sin(h * (r.phase + 1)) - std::sin(h * (r.phase - 1))) / (2 * period / nphase);
    EXPECT_NEAR(r.a_z, expected, 1e-12);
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

// Momentum balance of the phase-resolved profiles (SPEC.md 5, study section 4.2):
// normal  A = -d sigma_zz / dz  against  B = rho_p phi (g cos theta + a_z),
// tangential  C = d sigma_zx / dz  against  D = rho_p phi g sin theta,
// with a_z the exact (Fourier) phase derivative of the bin's mean u_z (and, beside it, B
// with the bin's acceleration from the particles' forces). The bulk series over the
// cycle (BNS, BVF) are chutepost profiles' (cg/bulk), whose blocks they need.
#pragma once

#include <vector>

#include "io/profile_table.hpp"

namespace chutepost {

struct BalanceSettings {
  double theta_deg = 24.0;
  double rho_p = 1.909859317102744; // particle density, m / d^3
  double period = 0.0;              // vibration period, t0 (0: no vibration)
  double gravity = 1.0;             // magnitude of g in the profiles' units
};

struct BalanceRow {
  int phase = 0;
  double z_mid = 0, a_z = 0, a_z_se = 0;
  double A = 0, A_se = 0, B = 0, B_se = 0, A_over_B = 0, A_over_B_se = 0;
  double C = 0, C_se = 0, D = 0, D_se = 0, C_over_D = 0, C_over_D_se = 0;
  // B and A/B with the acceleration straight from the particles' forces (profiles' az_force;
  // not a number without it): what the phase derivative of u_z misses shows beside A/B
  double a_z_force = 0, a_z_force_se = 0, B_force = 0, B_force_se = 0;
  double A_over_B_force = 0, A_over_B_force_se = 0;
};

std::vector<BalanceRow> momentum_balance(const ProfileTable &t, const BalanceSettings &s);

} // namespace chutepost

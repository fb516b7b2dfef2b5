#include "cg/balance.hpp"

#include "cg/phase_derivative.hpp"

#include <cmath>
#include <numbers>

namespace chutepost {
namespace {

double sq(double x) {
  return x * x;
}

// Depth derivative of a stress column: chutepost profiles' own (column `gradient`, its
// error from the blocks) where the table has it; else, for a table written before it
// did, a centred difference (one-sided at the ends) with the errors of the bins taken as
// independent, which overstates the error where neighbouring bins move together.
void depth_derivative(const ProfileTable &t, const char *name, const char *gradient, int p,
                      std::size_t k, double &d, double &se) {
  if (t.has(gradient)) {
    d = t.at(gradient, p, k);
    se = t.at(std::string(gradient) + "_se", p, k);
    return;
  }
  const std::size_t n = t.nbins();
  const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < n ? k + 1 : k;
  const double span = static_cast<double>(b - a) * t.dz();
  const std::string err = std::string(name) + "_se";
  d = (t.at(name, p, b) - t.at(name, p, a)) / span;
  se = std::sqrt(sq(t.at(err, p, b)) + sq(t.at(err, p, a))) / span;
}

// The bed's acceleration at (p, k): chutepost profiles' own `az` (its error from the
// blocks) where the table has it with an error; else (a table written before it had
// `az`, or a bin without a unit to take the error from) the phase derivative of the
// means of u_z with the phases' errors taken as independent, which overstates the error
// where the bed's u_z moves together over a cycle (paper scene).
void bed_acceleration(const ProfileTable &t, const std::vector<double> &w, int p, std::size_t k,
                      double &a, double &se) {
  a = se = 0;
  if (w.empty()) {
    return;
  }
  if (t.has("az") && std::isfinite(t.at("az_se", p, k))) {
    a = t.at("az", p, k);
    se = t.at("az_se", p, k);
    return;
  }
  const int np = t.nphase();
  std::vector<double> uz(static_cast<std::size_t>(np));
  double var = 0;
  for (int q = 0; q < np; ++q) {
    uz[static_cast<std::size_t>(q)] = t.at("uz", q, k);
    var += sq(w[static_cast<std::size_t>((p - q + np) % np)] * t.at("uz_se", q, k));
  }
  a = phase_derivative(w, uz, p);
  se = std::sqrt(var);
}

double ratio_se(double x, double xse, double y, double yse) {
  return std::fabs(x / y) * std::sqrt(sq(xse / x) + sq(yse / y));
}

} // namespace

std::vector<BalanceRow> momentum_balance(const ProfileTable &t, const BalanceSettings &s) {
  const double th = s.theta_deg * std::numbers::pi / 180.0;
  const double cos_t = std::cos(th), sin_t = std::sin(th);
  const int np = t.nphase();
  const std::vector<double> w =
      s.period > 0 ? phase_derivative_weights(np, s.period) : std::vector<double>{};
  std::vector<BalanceRow> out;
  for (int p = 0; p < np; ++p) {
    for (std::size_t k = 0; k < t.nbins(); ++k) {
      BalanceRow r;
      r.phase = p;
      r.z_mid = 0.5 * (t.at("z_lo", p, k) + t.at("z_hi", p, k));
      bed_acceleration(t, w, p, k, r.a_z, r.a_z_se);
      const double phi = t.at("phi", p, k), phi_se = t.at("phi_se", p, k);
      double dzz = 0, dzz_se = 0, dzx = 0, dzx_se = 0;
      depth_derivative(t, "s_zz", "dszz_dz", p, k, dzz, dzz_se);
      depth_derivative(t, "s_zx", "dszx_dz", p, k, dzx, dzx_se);
      r.A = -dzz;
      r.A_se = dzz_se;
      const double g_n = s.gravity * cos_t + r.a_z;
      r.B = s.rho_p * phi * g_n;
      r.B_se = s.rho_p * std::sqrt(sq(phi_se * g_n) + sq(phi * r.a_z_se));
      r.A_over_B = r.A / r.B;
      r.A_over_B_se = ratio_se(r.A, r.A_se, r.B, r.B_se);
      const bool forces = t.has("az_force");
      r.a_z_force = forces ? t.at("az_force", p, k) : std::nan("");
      r.a_z_force_se = forces ? t.at("az_force_se", p, k) : std::nan("");
      const double g_f = s.gravity * cos_t + r.a_z_force;
      r.B_force = s.rho_p * phi * g_f;
      r.B_force_se = s.rho_p * std::sqrt(sq(phi_se * g_f) + sq(phi * r.a_z_force_se));
      r.A_over_B_force = r.A / r.B_force;
      r.A_over_B_force_se = ratio_se(r.A, r.A_se, r.B_force, r.B_force_se);
      r.C = dzx;
      r.C_se = dzx_se;
      r.D = s.rho_p * phi * s.gravity * sin_t;
      r.D_se = s.rho_p * phi_se * s.gravity * sin_t;
      r.C_over_D = r.C / r.D;
      r.C_over_D_se = ratio_se(r.C, r.C_se, r.D, r.D_se);
      out.push_back(r);
    }
  }
  return out;
}

} // namespace chutepost

#include "cg/flowcurve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace chutepost {

double MasterCurve::below(double g) const {
  return 1.0 / (1.0 / (b * b * g * g) + 1.0 / (a_int * std::sqrt(g)));
}

double MasterCurve::above(double g) const {
  return a_qs + a_int * std::sqrt(g);
}

std::vector<FlowPoint> flow_points(const ProfileTable &t, const FlowSettings &s) {
  std::vector<FlowPoint> out;
  const bool has_se = t.has("gammadot_se");
  for (int p = 0; p < t.nphase(); ++p) {
    // the free surface: the highest bin at more than half the bed's typical phi
    double bulk = 0;
    for (std::size_t k = 1; k < t.nbins(); ++k) {
      bulk = std::max(bulk, t.at("phi", p, k));
    }
    for (std::size_t k = 0; k < t.nbins(); ++k) {
      FlowPoint f;
      f.phase = p;
      f.z_mid = t.at("z_mid", p, k);
      f.phi = t.at("phi", p, k);
      f.P = t.at("P", p, k);
      f.gammadot = t.at("gammadot", p, k);
      f.I = t.at("I", p, k);
      f.P_hat = f.P * s.d / s.kn;
      f.g_hat = std::fabs(f.gammadot) * std::sqrt(s.rho_p * s.d * s.d * s.d / s.kn);
      const double g_se = has_se ? t.at("gammadot_se", p, k) : 0.0;
      if (k == 0) {
        f.flag = "base";
      } else if (!(f.phi > 0.5 * bulk) ||
                 (k + 1 < t.nbins() && !(t.at("phi", p, k + 1) > 0.5 * bulk))) {
        f.flag = "surface";
      } else if (!std::isfinite(f.gammadot) || std::fabs(f.gammadot) <= 2 * g_se ||
                 std::fabs(f.gammadot) < 1e-6) {
        f.flag = "no_shear";
      } else if (!(f.P > 0)) {
        f.flag = "no_pressure";
      }
      out.push_back(f);
    }
  }
  return out;
}

void scale(const FlowPoint &p, double phi_c, double &P_star, double &g_star) {
  const double dphi = std::fabs(p.phi - phi_c);
  P_star = p.P_hat / std::pow(dphi, 2.0 / 3.0);
  g_star = p.g_hat / std::pow(dphi, 4.0 / 3.0);
}

double collapse_misfit(const std::vector<FlowPoint> &pts, const MasterCurve &m) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto &p : pts) {
    if (!p.flag.empty() || p.phi == m.phi_c) {
      continue;
    }
    double Ps = 0, gs = 0;
    scale(p, m.phi_c, Ps, gs);
    const double model = p.phi < m.phi_c ? m.below(gs) : m.above(gs);
    const double r = std::log(Ps / model);
    if (std::isfinite(r)) {
      sum += r * r;
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : std::numeric_limits<double>::infinity();
}

InertialMisfit inertial_branch_misfit(const std::vector<FlowPoint> &pts, const MasterCurve &m) {
  InertialMisfit out;
  double sum = 0;
  for (const auto &p : pts) {
    if (!p.flag.empty()) {
      continue;
    }
    ++out.usable;
    if (!(p.phi < m.phi_c)) {
      continue; // above phi_c: on the quasi-static side, not the inertial branch
    }
    double Ps = 0, gs = 0;
    scale(p, m.phi_c, Ps, gs);
    const double r = std::log(Ps / (m.b * m.b * gs * gs));
    if (std::isfinite(r)) {
      sum += r * r;
      ++out.below;
    }
  }
  out.rms = out.below > 0 ? std::sqrt(sum / static_cast<double>(out.below))
                          : std::numeric_limits<double>::infinity();
  return out;
}

double fit_phi_c(const std::vector<FlowPoint> &pts, MasterCurve m, double lo, double hi) {
  auto f = [&](double x) {
    m.phi_c = x;
    return collapse_misfit(pts, m);
  };
  // coarse scan, then golden-section search around the best
  const int n = 400;
  double best = lo, fbest = f(lo);
  for (int k = 1; k <= n; ++k) {
    const double x = lo + (hi - lo) * k / n;
    const double fx = f(x);
    if (fx < fbest) {
      best = x;
      fbest = fx;
    }
  }
  double a = std::max(lo, best - (hi - lo) / n), b = std::min(hi, best + (hi - lo) / n);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a);
  for (int it = 0; it < 60; ++it) {
    if (f(c) < f(d)) {
      b = d;
    } else {
      a = c;
    }
    c = b - g * (b - a);
    d = a + g * (b - a);
  }
  return 0.5 * (a + b);
}

double inertial_number(const FlowPoint &p) {
  return p.g_hat / std::sqrt(p.P_hat);
}

InertialFit fit_inertial(const std::vector<FlowPoint> &pts) {
  // ordinary least squares phi = c0 + c1 I, then phi_c = c0, b = -c1
  double n = 0, sx = 0, sy = 0;
  std::vector<std::pair<double, double>> xy;
  for (const auto &p : pts) {
    const double I = inertial_number(p);
    if (p.flag.empty() && std::isfinite(I) && std::isfinite(p.phi)) {
      xy.emplace_back(I, p.phi);
      sx += I;
      sy += p.phi;
      n += 1;
    }
  }
  if (xy.size() < 3) {
    throw std::runtime_error("inertial fit: " + std::to_string(xy.size()) +
                             " usable bins, at least 3 needed");
  }
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (const auto &[x, y] : xy) {
    sxx += (x - mx) * (x - mx);
    sxy += (x - mx) * (y - my);
    syy += (y - my) * (y - my);
  }
  if (!(sxx > 1e-12 * n * std::max(mx * mx, 1e-12))) {
    throw std::runtime_error("inertial fit: the usable bins all have the same inertial number");
  }
  InertialFit f;
  f.n = xy.size();
  const double slope = sxy / sxx;
  f.b = -slope;
  f.phi_c = my - slope * mx;
  const double rss = std::max(0.0, syy - slope * sxy);
  const double s2 = rss / (n - 2);
  f.b_se = std::sqrt(s2 / sxx);
  f.phi_c_se = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  f.r2 = syy > 0 ? 1.0 - rss / syy : 1.0;
  return f;
}

} // namespace chutepost

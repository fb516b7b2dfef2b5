#include "cg/steady.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace chutepost {

namespace {
// How much the slope's SE understates its error when neighbouring blocks remember each
// other: sqrt((1 + rho) / (1 - rho)) for the lag-1 autocorrelation rho of the residuals
// (the AR(1) variance inflation of a mean; rho clipped at 0.9, none when rho <= 0). A
// flow that wanders over about its relaxation time (200 t0 at 24 degrees) outlasts a
// 20 t0 block. From ten or so residuals rho is biased low, so this is a lower bound.
double residual_inflation(const std::vector<double> &v, std::size_t s, double my, double slope,
                          double mx) {
  const std::size_t n = v.size() - s;
  double c0 = 0, c1 = 0, previous = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = v[s + k] - (my + slope * (static_cast<double>(k) - mx));
    c0 += r * r;
    c1 += k > 0 ? r * previous : 0.0;
    previous = r;
  }
  const double rho = c0 > 0 ? std::min(c1 / c0, 0.9) : 0.0;
  return rho > 0 ? std::sqrt((1 + rho) / (1 - rho)) : 1.0;
}
} // namespace

TrendTest trend_test(const Series &series, std::size_t s, const SteadyCriteria &c) {
  const std::vector<double> &v = series.values;
  TrendTest t;
  const std::size_t n = v.size() > s ? v.size() - s : 0;
  if (n < 3) {
    return t;
  }
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k) {
    mx += static_cast<double>(k);
    my += v[s + k];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (static_cast<double>(k) - mx) * (static_cast<double>(k) - mx);
    sxy += (static_cast<double>(k) - mx) * (v[s + k] - my);
  }
  t.slope = sxy / sxx;
  double rss = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double fit = my + t.slope * (static_cast<double>(k) - mx);
    rss += (v[s + k] - fit) * (v[s + k] - fit);
  }
  const double resid_var = rss / static_cast<double>(n - 2);
  t.slope_se = std::sqrt(resid_var / sxx);
  t.scatter = std::sqrt(resid_var);
  t.t = t.slope_se > 0 ? std::fabs(t.slope) / t.slope_se : (t.slope == 0 ? 0.0 : INFINITY);
  t.drift = t.scatter > 0 ? std::fabs(t.slope) * static_cast<double>(n) / t.scatter
                          : (t.slope == 0 ? 0.0 : INFINITY);
  const double change = std::fabs(t.slope) * static_cast<double>(n);
  // the significance test (rel_tol 0) is the plain one: no widening there
  t.se_inflation = c.rel_tol > 0 ? residual_inflation(v, s, my, t.slope, mx) : 1.0;
  const double change_se = t.slope_se * t.se_inflation * static_cast<double>(n);
  const double mean = std::fabs(my);
  t.relative_drift = mean > 0 ? change / mean : (change == 0 ? 0.0 : INFINITY);
  t.relative_drift_se = mean > 0 ? change_se / mean : (change_se == 0 ? 0.0 : INFINITY);
  if (c.rel_tol > 0) {
    double largest = 0;
    for (std::size_t k = 0; k < n; ++k) {
      largest = std::max(largest, std::fabs(v[s + k]));
    }
    t.at_rest = series.at_rest > 0 && largest < series.at_rest;
    t.tolerance = c.rel_tol * series.tol_factor;
    if (series.max_rel_tol > 0) {
      t.tolerance = std::min(t.tolerance, series.max_rel_tol);
    }
    t.resolved = t.relative_drift_se <= t.tolerance;
    t.steady = n >= c.min_window && (t.at_rest || (t.relative_drift <= t.tolerance && t.resolved));
  } else {
    t.steady = n >= c.min_window && t.t < c.t_max;
  }
  return t;
}

SteadyResult detect_steady(const std::vector<Series> &series, const SteadyCriteria &c) {
  SteadyResult r;
  std::size_t n = series.empty() ? 0 : series.front().values.size();
  for (const auto &s : series) {
    n = std::min(n, s.values.size());
  }
  const auto need = std::max<std::size_t>(
      c.min_window, static_cast<std::size_t>(std::ceil(c.min_fraction * static_cast<double>(n))));
  for (std::size_t start = 0; start + need <= n; ++start) {
    std::vector<TrendTest> tests;
    bool all = true;
    for (const auto &s : series) {
      tests.push_back(trend_test(s, start, c));
      all = all && tests.back().steady;
    }
    if (all) {
      r.steady = true;
      r.from = start;
      r.tests = tests;
      return r;
    }
  }
  // not steady: the evidence over the most recent window
  r.from = n >= need ? n - need : 0;
  for (const auto &s : series) {
    r.tests.push_back(trend_test(s, r.from, c));
  }
  return r;
}

FrameBulk frame_bulk(const AtomFrame &atoms, const ProfileSettings &s, double z0, double skin) {
  FrameBulk b;
  std::vector<double> z;
  double volume = 0, mass = 0, mu = 0, ke = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    if (!is_flow_type(s, atoms.type[i])) {
      continue;
    }
    const double r = atoms.radius[i], m = atoms.mass[i];
    z.push_back(atoms.z[i] - z0);
    volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    mass += m;
    mu += m * atoms.vx[i];
    ke += 0.5 * m *
          (atoms.vx[i] * atoms.vx[i] + atoms.vy[i] * atoms.vy[i] + atoms.vz[i] * atoms.vz[i]);
    ++n;
  }
  if (n == 0) {
    return b;
  }
  std::vector<double> sorted(z);
  std::sort(sorted.begin(), sorted.end());
  const std::size_t top = std::max<std::size_t>(1, n / 20);
  double h = 0;
  for (std::size_t k = n - top; k < n; ++k) {
    h += sorted[k];
  }
  const double radius = atoms.radius.empty() ? 0.5 : atoms.radius[0];
  h = h / static_cast<double>(top) + radius;
  const Box &box = atoms.header.box;
  b.bvf = volume / (box.length(0) * box.length(1) * h);
  b.u_mean = mu / mass;
  b.ke = ke / static_cast<double>(n);
  double us = 0, ms = 0;
  for (std::size_t i = 0, f = 0; i < atoms.size(); ++i) {
    if (!is_flow_type(s, atoms.type[i])) {
      continue;
    }
    if (z[f++] > h - radius - skin) {
      us += atoms.mass[i] * atoms.vx[i];
      ms += atoms.mass[i];
    }
  }
  b.u_surface = ms > 0 ? us / ms : 0.0;
  return b;
}

} // namespace chutepost

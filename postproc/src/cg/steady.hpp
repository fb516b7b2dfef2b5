// Steady-state detection (the study's criterion: the profile at the same phase no
// longer changes from cycle to cycle). Per-cycle series (per time block without
// vibration) of bulk quantities get a least-squares trend over a window [s, n), which
// holds at least `min_window` cycles and at least `min_fraction` of the series, so that
// a slow drift cannot hide in a short final window. The start is the earliest window in
// which every series passes.
// With `rel_tol` > 0 (the paper scene) a series passes when it is at rest (every value
// in the window below its `at_rest` bound, as the NV flow check's static bed) or when
// its fitted change over the window is within its tolerance AND the change's standard
// error is at most that tolerance, as the NV flow check's thermo criterion
// (workflow/vibrochute/flow_criterion.py): a window too noisy to resolve the tolerance
// shows nothing steady, however insignificant its trend (a 14 +/- 8 % change is not
// steady), and a drift beyond it is not steady however insignificant. The change's SE is
// widened for the residuals' lag-1 autocorrelation (blocks shorter than the flow's
// memory are not independent). The tolerance, relative to |mean|, is rel_tol x the
// series' tol_factor (2 for an energy, quadratic in the velocities), at most its
// max_rel_tol. It is a 1 SE resolution: a change of 10 +/- 10 % passes a 10 % tolerance,
// and the earliest of many windows is kept, so a slow drift of about the tolerance can
// pass; the report gives every case's drift and its SE. With rel_tol = 0 the test is the
// significance test alone (|slope| within t_max standard errors, no widening), which
// passes any trend the scatter hides: for the small demo and test scenes only.
#pragma once

#include <string>
#include <vector>

#include "cg/profile_sums.hpp"

namespace chutepost {

struct Series {
  std::string name;
  std::vector<double> values; // one per cycle (or block)
  double tol_factor = 1.0;    // of rel_tol
  double max_rel_tol = 0.0;   // the tolerance at most this (0: no cap)
  double at_rest = 0.0;       // at rest below this, in the series' units (0: never)
};

struct TrendTest {
  // drift: |slope| x window length / scatter, the change over the window in units of
  // the cycle-to-cycle scatter (evidence, not a criterion)
  double slope = 0, slope_se = 0, t = 0, scatter = 0, drift = 0;
  double relative_drift = 0;    // |slope| x window length / |mean|
  double relative_drift_se = 0; // its standard error
  double se_inflation = 1;      // of the change's SE, for the blocks' autocorrelation
  double tolerance = 0;         // relative to |mean| (0: significance test)
  bool resolved = false;        // relative_drift_se <= tolerance
  bool at_rest = false;         // every value below the series' at_rest bound
  bool steady = false;
};

struct SteadyCriteria {
  double t_max = 2.5; // |slope| / SE below this
  std::size_t min_window = 10;
  double min_fraction = 0.5;
  double rel_tol = 0; // equivalence test's tolerance, of |mean| (0: significance test)
};

// A bed at rest, as the NV flow check has it (workflow/vibrochute/flow_criterion.py
// STATIC_U, STATIC_KE): u_x in sqrt(g d), KE per particle in m g d.
inline constexpr double kStaticVelocity = 1e-3, kStaticEnergy = 1e-5;

// Least-squares trend of series.values[s..n) against their index.
TrendTest trend_test(const Series &series, std::size_t s, const SteadyCriteria &c);

struct SteadyResult {
  bool steady = false;
  std::size_t from = 0; // first steady cycle (index into the series)
  std::vector<TrendTest>
      tests; // per series, over [from, n) (or the last min_window when not steady)
};

SteadyResult detect_steady(const std::vector<Series> &series, const SteadyCriteria &c);

// Per-frame bulk quantities of the flow particles: mean x velocity, mean x velocity of
// the particles within `skin` of the free surface, kinetic energy per particle, bulk
// volume fraction (flow volume over the area times the bed height, the height being the
// mean height of the top 5 % of particles plus a radius).
struct FrameBulk {
  double u_mean = 0, u_surface = 0, ke = 0, bvf = 0;
};
FrameBulk frame_bulk(const AtomFrame &atoms, const ProfileSettings &s, double z0,
                     double skin = 2.0);

} // namespace chutepost

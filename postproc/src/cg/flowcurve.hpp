// Flow curves (SPEC.md 7; Chialvo, Sun and Sundaresan 2012): scaled pressure and shear
// rate of every (phase, depth) bin, their distance-to-phi_c scaling, the master
// curves, and a fit of phi_c by best collapse onto them.
#pragma once

#include <string>
#include <vector>

#include "cg/master_curve_constants.hpp"
#include "io/profile_table.hpp"

namespace chutepost {

// Master-curve constants. The defaults are those `make master-curve` measured for the
// study's contacts in constant-volume simple shear (docs/master-curve.md), generated at
// build time from docs/measured/master-curve.json (cg/master_curve_constants.hpp).
struct MasterCurve {
  double phi_c = measured::kPhiC, a_qs = measured::kAQs, a_int = measured::kAInt, b = measured::kB;
  // P* below phi_c: [1/(b^2 g*^2) + 1/(a_int g*^(1/2))]^-1 (inertial b^2 g*^2 at small g*)
  double below(double g_star) const;
  // P* above phi_c: a_QS + a_int g*^(1/2)
  double above(double g_star) const;
};

struct FlowPoint {
  int phase = 0;
  double z_mid = 0, phi = 0, P = 0, gammadot = 0, I = 0;
  double P_hat = 0, g_hat = 0; // P d / kn, gammadot sqrt(rho_p d^3 / kn)
  std::string flag;            // empty when usable; else why not
};

struct FlowSettings {
  double kn = 2e5, rho_p = 1.909859317102744, d = 1.0;
};

// Points of a profiles table; bins at the base, at the free surface, without shear or
// pressure are flagged (kept, with the reason).
std::vector<FlowPoint> flow_points(const ProfileTable &t, const FlowSettings &s);

// Scaled coordinates for a phi_c: P* = P^ / |phi - phi_c|^(2/3), g* = g^ / |phi - phi_c|^(4/3).
void scale(const FlowPoint &p, double phi_c, double &P_star, double &g_star);

// Mean squared log misfit of the usable points to the master curve (branch by phi).
double collapse_misfit(const std::vector<FlowPoint> &pts, const MasterCurve &m);

// phi_c in [lo, hi] that minimises the misfit (scan, then golden-section refinement).
double fit_phi_c(const std::vector<FlowPoint> &pts, MasterCurve m, double lo = 0.50,
                 double hi = 0.70);

// Inertial number from the scaled coordinates, I = g^ / sqrt(P^) (the same convention).
double inertial_number(const FlowPoint &p);

// The usable points against the inertial branch alone, P* = b^2 g*^2: rms of
// log(P* / b^2 g*^2) over the points below phi_c, and how many usable points are below
// phi_c (a point above it is not on the inertial branch at all).
struct InertialMisfit {
  double rms = 0;
  std::size_t below = 0, usable = 0;
};
InertialMisfit inertial_branch_misfit(const std::vector<FlowPoint> &pts, const MasterCurve &m);

// The inertial branch P* = b^2 g*^2 is, unscaled, phi = phi_c - b I. A straight-line fit
// of phi against I over the usable bins calibrates phi_c and b on a steady inertial flow
// (the 24 degree NV control), the steady rheology the vibrated bins are compared with.
struct InertialFit {
  double phi_c = 0, b = 0, phi_c_se = 0, b_se = 0, r2 = 0;
  std::size_t n = 0;
};
// Throws when fewer than 3 usable bins or no spread in I.
InertialFit fit_inertial(const std::vector<FlowPoint> &pts);

} // namespace chutepost

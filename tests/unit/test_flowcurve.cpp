// Flow-curve scaling (SPEC.md 7): master curves reproduce their asymptotes, and the
// fitted phi_c recovers the value data were synthesised with.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cg/flowcurve.hpp"

using namespace chutepost;

TEST(FlowCurve, MasterCurvesReproduceTheirAsymptotes) {
  const MasterCurve m;
  // below phi_c: inertial b^2 g*^2 at small g*, intermediate a_int g*^(1/2) at large g*
  for (double g : {1e-8, 1e-7}) {
    EXPECT_NEAR(m.below(g) / (m.b * m.b * g * g), 1.0, 1e-3);
  }
  for (double g : {1e6, 1e8}) {
    EXPECT_NEAR(m.below(g) / (m.a_int * std::sqrt(g)), 1.0, 1e-3);
  }
  // above phi_c: quasi-static plateau at small g*, a_int g*^(1/2) at large g*
  EXPECT_NEAR(m.above(1e-12), m.a_qs, 1e-6);
  EXPECT_NEAR(m.above(1e10) / (m.a_int * 1e5), 1.0, 1e-5);
}

TEST(FlowCurve, FittedPhiCRecoversTheSynthesisValue) {
  MasterCurve truth;
  truth.phi_c = 0.592;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FlowPoint> pts;
  for (int k = 0; k < 200; ++k) {
    FlowPoint p;
    const bool below = k % 2 == 0;
    p.phi = below ? 0.50 + 0.08 * u(rng) : 0.60 + 0.03 * u(rng);
    const double gs = std::pow(10.0, -6 + 6 * u(rng));
    const double Ps = below ? truth.below(gs) : truth.above(gs);
    const double dphi = std::fabs(p.phi - truth.phi_c);
    p.P_hat = Ps * std::pow(dphi, 2.0 / 3.0);
    p.g_hat = gs * std::pow(dphi, 4.0 / 3.0);
    pts.push_back(p);
  }
  MasterCurve start = truth;
  start.phi_c = 0.6; // the fit must not depend on where phi_c started
  EXPECT_NEAR(fit_phi_c(pts, start), 0.592, 1e-4);
  truth.phi_c = 0.592;
  EXPECT_LT(collapse_misfit(pts, truth), 1e-20);
  // a flagged point is left out
  pts[0].flag = "base";
  pts[0].P_hat *= 100;
  EXPECT_LT(collapse_misfit(pts, truth), 1e-20);
}

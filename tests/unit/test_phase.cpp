// Phase assignment (SPEC.md 3): bins centred on k / nphase, period boundaries, and a
// time step that does not divide the period.
#include <gtest/gtest.h>

#include "cg/phase.hpp"

using chutepost::PhaseClock;

TEST(Phase, PhaseLockedSamplesFallOnTheirBins) {
  const PhaseClock c(1e-4, 1.0, 8, 0, 10000); // T = 1, 1250 steps per bin
  for (int k = 0; k < 24; ++k) {
    EXPECT_EQ(c.bin(k * 1250), k % 8);
    EXPECT_DOUBLE_EQ(c.phase(k * 1250), (k % 8) / 8.0);
    EXPECT_EQ(c.cycle(k * 1250), k / 8);
  }
}

TEST(Phase, PeriodBoundaries) {
  const PhaseClock c(1e-4, 1.0, 8, 0, 10000);
  EXPECT_EQ(c.bin(9999), 0);   // just before the period ends: nearest bin centre is 1 = 0
  EXPECT_EQ(c.cycle(9999), 1); // and it belongs to the next cycle's bin 0
  EXPECT_EQ(c.bin(10000), 0);
  EXPECT_EQ(c.bin(624), 0); // bin 0 spans phases [-1/16, 1/16)
  EXPECT_EQ(c.bin(625), 1);
  EXPECT_EQ(c.bin(-1250), 7); // before the start: phases still wrap
  EXPECT_EQ(c.cycle(-1250), -1);
}

TEST(Phase, StartStepShiftsTheClock) {
  const PhaseClock c(1e-4, 1.0, 4, 5000, 10000);
  EXPECT_EQ(c.bin(5000), 0);
  EXPECT_EQ(c.bin(7500), 1);
  EXPECT_DOUBLE_EQ(c.time(15000), 1.0);
}

TEST(Phase, TimeStepThatDoesNotDivideThePeriod) {
  // T = 1/0.3 = 33333.33 steps of 1e-4: the floating-point path
  const PhaseClock c(1e-4, 0.3, 8, 0, 0);
  const double T = 1.0 / 0.3;
  for (int k = 0; k < 16; ++k) {
    const double t = (k + 0.3) * T / 8; // 0.3 of a bin after centre k
    const auto step = static_cast<std::int64_t>(t / 1e-4);
    EXPECT_EQ(c.bin(step), k % 8) << "k " << k;
  }
  EXPECT_NEAR(c.phase(33333), 33333e-4 * 0.3, 1e-12);
  EXPECT_EQ(c.bin(33333), 0);
}

TEST(Phase, UnvibratedRunHasOneBin) {
  const PhaseClock c = PhaseClock::none(1e-4, 100);
  EXPECT_FALSE(c.vibrated());
  EXPECT_EQ(c.nphase(), 1);
  EXPECT_EQ(c.bin(123456), 0);
  EXPECT_DOUBLE_EQ(c.time(10100), 1.0);
}

#include "cg/phase.hpp"

#include <cmath>

namespace chutepost {
namespace {
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
} // namespace

PhaseClock::PhaseClock(double dt, double freq, int nphase, std::int64_t start_step,
                       std::int64_t period_steps)
    : dt_(dt), freq_(freq), nphase_(nphase), start_(start_step), period_steps_(period_steps) {}

PhaseClock PhaseClock::none(double dt, std::int64_t start_step) {
  PhaseClock c;
  c.dt_ = dt;
  c.start_ = start_step;
  return c;
}

double PhaseClock::time(std::int64_t step) const {
  return static_cast<double>(step - start_) * dt_;
}

std::int64_t PhaseClock::into_period(std::int64_t step) const {
  return (step - start_) - floor_div(step - start_, period_steps_) * period_steps_;
}

double PhaseClock::phase(std::int64_t step) const {
  if (!vibrated()) {
    return 0.0;
  }
  if (period_steps_ > 0) {
    const std::int64_t r = into_period(step);
    return static_cast<double>(r) / static_cast<double>(period_steps_);
  }
  const double x = freq_ * time(step);
  const double p = x - std::floor(x);
  return p >= 1.0 ? 0.0 : p;
}

int PhaseClock::bin(std::int64_t step) const {
  if (!vibrated()) {
    return 0;
  }
  if (period_steps_ > 0) {
    // nearest k / nphase in integers: floor((r * nphase + P/2) / P) mod nphase
    const std::int64_t r = into_period(step);
    const std::int64_t k = floor_div(2 * r * nphase_ + period_steps_, 2 * period_steps_);
    return static_cast<int>(k % nphase_);
  }
  const int k = static_cast<int>(std::floor(phase(step) * nphase_ + 0.5));
  return k % nphase_;
}

std::int64_t PhaseClock::cycle(std::int64_t step) const {
  if (!vibrated()) {
    return 0;
  }
  if (period_steps_ > 0) {
    return floor_div(2 * (step - start_) * nphase_ + period_steps_, 2 * period_steps_ * nphase_);
  }
  return static_cast<std::int64_t>(std::floor(freq_ * time(step) + 0.5 / nphase_));
}

} // namespace chutepost

// Phase of a frame in the vibration cycle (SPEC.md 3): phi_v = frac(f (t - t_v)), bins
// centred on k / nphase. Exact integer arithmetic when the period is a whole number of
// steps (the decks' phase locking), floating point otherwise.
#pragma once

#include <cstdint>

namespace chutepost {

class PhaseClock {
public:
  // Vibrated run. period_steps = 0 when the period is not a whole number of steps.
  PhaseClock(double dt, double freq, int nphase, std::int64_t start_step,
             std::int64_t period_steps);
  // Unvibrated run: one phase bin, time = (step - start_step) dt.
  static PhaseClock none(double dt, std::int64_t start_step = 0);

  bool vibrated() const { return freq_ > 0.0; }
  int nphase() const { return nphase_; }
  // Vibration period, t0 (0: unvibrated).
  double period() const { return freq_ > 0.0 ? 1.0 / freq_ : 0.0; }
  // Time since the vibration start (or since start_step), t0.
  double time(std::int64_t step) const;
  // phi_v in [0, 1).
  double phase(std::int64_t step) const;
  // Phase bin: the k with k / nphase nearest phi_v (mod 1).
  int bin(std::int64_t step) const;
  // Cycle of the sample, counted so that a phase bin never straddles two cycles.
  std::int64_t cycle(std::int64_t step) const;

private:
  PhaseClock() = default;
  std::int64_t into_period(std::int64_t step) const; // steps since the period began
  double dt_ = 0.0, freq_ = 0.0;
  int nphase_ = 1;
  std::int64_t start_ = 0, period_steps_ = 0;
};

} // namespace chutepost

// Exact time derivative of a periodic series sampled at n equally spaced phases over a
// period T, through its discrete Fourier series (SPEC.md 5: the bed's acceleration a_z
// is the phase derivative of its mean u_z). Shared by chutepost profiles (column `az`,
// per block) and chutepost balance (for tables written before profiles had it).
#pragma once

#include <vector>

namespace chutepost {

// Weights w with dx/dt at phase p = sum_q w[(p - q) mod n] x_q: harmonics 1 .. (n-1)/2,
// w[m] = -(4 pi / (n T)) sum_k k sin(2 pi k m / n); the Nyquist term has no derivative
// and is left out. A centred difference over +-T/n would scale the fundamental by
// sin(2 pi/n) / (2 pi/n), 0.90 at n = 8. Empty for n < 3 or T <= 0 (no derivative).
std::vector<double> phase_derivative_weights(int n, double period);

// dx/dt at phase p of the series x (size n) with the weights above.
double phase_derivative(const std::vector<double> &w, const std::vector<double> &x, int p);

} // namespace chutepost

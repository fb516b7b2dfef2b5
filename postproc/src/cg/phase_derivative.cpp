#include "cg/phase_derivative.hpp"

#include <cmath>
#include <numbers>

namespace chutepost {

std::vector<double> phase_derivative_weights(int n, double period) {
  if (n < 3 || !(period > 0)) {
    return {};
  }
  std::vector<double> w(static_cast<std::size_t>(n), 0.0);
  for (int m = 0; m < n; ++m) {
    for (int k = 1; 2 * k < n; ++k) {
      w[static_cast<std::size_t>(m)] -=
          4.0 * std::numbers::pi * k / (n * period) * std::sin(2.0 * std::numbers::pi * k * m / n);
    }
  }
  return w;
}

double phase_derivative(const std::vector<double> &w, const std::vector<double> &x, int p) {
  const int n = static_cast<int>(w.size());
  double d = 0;
  for (int q = 0; q < n; ++q) {
    d += w[static_cast<std::size_t>((p - q + n) % n)] * x[static_cast<std::size_t>(q)];
  }
  return d;
}

} // namespace chutepost

#include "cg/block_stats.hpp"

#include <cmath>

namespace chutepost {

void RunningStats::add(double x) {
  n += 1.0;
  const double delta = x - mean;
  mean += delta / n;
  m2 += delta * (x - mean);
}

void RunningStats::merge(const RunningStats &o) {
  if (o.n == 0) {
    return;
  }
  const double total = n + o.n, delta = o.mean - mean;
  mean += delta * o.n / total;
  m2 += o.m2 + delta * delta * n * o.n / total;
  n = total;
}

double RunningStats::variance() const {
  return n >= 2 ? m2 / (n - 1.0) : std::numeric_limits<double>::quiet_NaN();
}

double RunningStats::se() const {
  return n >= 2 ? std::sqrt(variance() / n) : variance();
}

bool blocking_plateau(double len, double n, double se_len, double se_one) {
  const double ratio = se_one > 0 ? se_len / se_one : 0.0;
  return len * len * len > 2.0 * n * ratio * ratio * ratio * ratio;
}

BlockingResult blocking_se(const std::vector<double> &series) {
  std::vector<double> xs;
  for (double x : series) {
    if (std::isfinite(x)) {
      xs.push_back(x);
    }
  }
  BlockingResult r;
  const std::size_t n = xs.size();
  double se_one = 0;
  for (std::size_t len = 1; n / len >= kMinBlocks; len *= 2) {
    const std::size_t blocks = n / len, skip = n - blocks * len;
    RunningStats s;
    for (std::size_t j = 0; j < blocks; ++j) {
      double sum = 0;
      for (std::size_t k = 0; k < len; ++k) {
        sum += xs[skip + j * len + k];
      }
      s.add(sum / static_cast<double>(len));
    }
    if (len == 1) {
      se_one = s.se();
    }
    r = {s.se(), static_cast<double>(len), s.n, false};
    if (blocking_plateau(static_cast<double>(len), static_cast<double>(n), r.se, se_one)) {
      r.plateau = true;
      return r;
    }
  }
  return r;
}

} // namespace chutepost

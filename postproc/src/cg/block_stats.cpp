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

std::vector<BlockingResult> blocking_analysis(std::size_t units, std::size_t count,
                                              const BlockValues &values) {
  std::vector<BlockingResult> out(count);
  std::vector<double> se_one(count, std::numeric_limits<double>::quiet_NaN()), n_one(count, 0.0);
  std::vector<bool> chosen(count, false);
  std::vector<double> one(count);
  for (std::size_t len = 1; units / len >= kMinBlocks; len *= 2) {
    const std::size_t blocks = units / len, skip = units - blocks * len;
    std::vector<RunningStats> stats(count);
    for (std::size_t j = 0; j < blocks; ++j) {
      values(skip + j * len, len, one.data());
      for (std::size_t i = 0; i < count; ++i) {
        if (std::isfinite(one[i])) {
          stats[i].add(one[i]);
        }
      }
    }
    for (std::size_t i = 0; i < count; ++i) {
      const double se = stats[i].se();
      if (!std::isfinite(se) || chosen[i]) {
        continue;
      }
      if (len == 1) {
        se_one[i] = se;
        n_one[i] = stats[i].n;
      }
      out[i] = {se, static_cast<double>(len), stats[i].n, false};
      if (blocking_plateau(static_cast<double>(len), n_one[i], se, se_one[i])) {
        chosen[i] = true;
        out[i].plateau = true;
      }
    }
  }
  return out;
}

BlockingResult blocking_se(const std::vector<double> &series) {
  std::vector<double> xs;
  for (double x : series) {
    if (std::isfinite(x)) {
      xs.push_back(x);
    }
  }
  return blocking_analysis(xs.size(), 1, [&](std::size_t first, std::size_t len, double *out) {
    double sum = 0;
    for (std::size_t k = 0; k < len; ++k) {
      sum += xs[first + k];
    }
    out[0] = sum / static_cast<double>(len);
  })[0];
}

} // namespace chutepost

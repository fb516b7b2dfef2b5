// Statistics of block values, written once for every subcommand: a running mean and
// variance (Welford, mergeable), and the blocking analysis that turns a time series of
// block values into a standard error of its mean taken where SE(L) has levelled off
// (Flyvbjerg and Petersen 1989; plateau criterion of Lee et al., Phys. Rev. E 83, 066706
// (2011)). workflow/vibrochute/stats.py follows the same rules.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

namespace chutepost {

// Running mean and variance of added values (Welford); two may be merged (Chan et al.).
struct RunningStats {
  double n = 0, mean = 0, m2 = 0;
  void add(double x);
  void merge(const RunningStats &o);
  double variance() const; // sample variance (n - 1); NaN below 2 values
  double se() const;       // standard error of the mean; NaN below 2 values
};

// Fewest blocks an SE is taken from.
inline constexpr std::size_t kMinBlocks = 4;

// The plateau criterion: SE(L) from blocks of L units, with SE(1) from n units, has
// levelled off once L^3 > 2 n (SE(L) / SE(1))^4 ((SE(L)/SE(1))^2 estimates 2 tau / unit,
// so this asks for blocks well beyond the correlation time). SE(1) = 0: exact, reached.
bool blocking_plateau(double len, double n, double se_len, double se_one);

struct BlockingResult {
  double se = std::numeric_limits<double>::quiet_NaN();
  double block_len = 0; // units per block at which the SE was taken
  double blocks = 0;    // blocks it was taken from
  bool plateau = false; // false: no block length qualified; the series is too short
};

// The values of one block: the L consecutive units from `first` (oldest first) pooled,
// written to out[0 .. count); a value that the block cannot give is not finite.
using BlockValues = std::function<void(std::size_t first, std::size_t len, double *out)>;

// Blocking analysis of `count` values, each a function of pooled units (a field computed
// from summed sums, a bulk mean over bins or phases): blocks of L = 1, 2, 4, ...
// consecutive units (the oldest units mod L left out) while at least kMinBlocks remain;
// per value the SE at the smallest L that reaches the plateau, else the largest L with
// an SE, flagged. Blocks whose value is not finite are left out of that value's SE.
std::vector<BlockingResult> blocking_analysis(std::size_t units, std::size_t count,
                                              const BlockValues &values);

// SE of the mean of a time series: blocks of L = 1, 2, 4, ... consecutive values (the
// oldest n mod L left out) while at least kMinBlocks remain; the SE at the smallest L
// that reaches the plateau, else the largest L, flagged. Non-finite values are skipped.
BlockingResult blocking_se(const std::vector<double> &series);

} // namespace chutepost

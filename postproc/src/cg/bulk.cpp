#include "cg/bulk.hpp"

#include "cg/block_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace chutepost {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
enum Value : std::size_t { kBns, kBvf, kUSurface, kMuZZ, kValues };

// The bulk values of one phase from its fields (at(k, column)), with the bins where
// `b` found its bulk: a block lacking the stress ratio of one of them gives none.
void bulk_values(const BulkColumns &at, const BulkBins &b, double *out) {
  out[kBns] = at(0, BulkColumn::MopZZ) + at(0, BulkColumn::SkZZ);
  // BVF: bins 1 to the one under the highest bulk bin (which the surface's tail reaches)
  double phi = 0;
  for (std::size_t k = 1; k < b.top.last; ++k) {
    phi += at(k, BulkColumn::Phi);
  }
  out[kBvf] = b.top.last > 1 ? phi / static_cast<double>(b.top.last - 1) : kNaN;
  out[kUSurface] = b.top.last > 0 ? at(b.top.last - 1, BulkColumn::Ux) : kNaN;
  double mu = 0;
  for (std::size_t k : b.with_mu) {
    mu += at(k, BulkColumn::MuZZ);
  }
  out[kMuZZ] = b.with_mu.empty() ? kNaN : mu / static_cast<double>(b.with_mu.size());
}

BulkBins bulk_bins(const BulkColumns &at, const std::function<double(std::size_t)> &z_hi,
                   std::size_t shown) {
  BulkBins b;
  b.top = free_surface(at, z_hi, shown);
  for (std::size_t k = 1; k <= b.top.last; ++k) {
    if (std::isfinite(at(k, BulkColumn::MuZZ))) {
      b.with_mu.push_back(k);
    }
  }
  return b;
}

BulkRow row_of(int phase, double surface, const double *value, const double *se) {
  BulkRow r;
  r.phase = phase;
  r.surface = surface;
  r.bns = value[kBns];
  r.bvf = value[kBvf];
  r.u_surface = value[kUSurface];
  r.mu_zz = value[kMuZZ];
  r.bns_se = se[kBns];
  r.bvf_se = se[kBvf];
  r.u_surface_se = se[kUSurface];
  r.mu_zz_se = se[kMuZZ];
  return r;
}

// The columns of a FieldTable's phase, or of fields laid out as pooled_fields'.
BulkColumns field_columns(const FieldTable &t, const double *F) {
  const std::size_t idx[] = {t.field("phi"), t.field("ux"), t.field("mop_zz"), t.field("sk_zz"),
                             t.field("mu_zz")};
  return [=, n = t.nfields](std::size_t k, BulkColumn c) {
    return F[k * n + idx[static_cast<std::size_t>(c)]];
  };
}

} // namespace

FreeSurface free_surface(const BulkColumns &at, const std::function<double(std::size_t)> &z_hi,
                         std::size_t shown) {
  std::vector<double> sorted;
  for (std::size_t k = 1; k < shown; ++k) {
    sorted.push_back(at(k, BulkColumn::Phi));
  }
  std::sort(sorted.begin(), sorted.end());
  const double bulk_phi = sorted.empty() ? 0.0 : sorted[sorted.size() * 3 / 4];
  FreeSurface s{0, z_hi(0)};
  for (std::size_t k = 1; k < shown; ++k) {
    if (at(k, BulkColumn::Phi) >= 0.5 * bulk_phi) {
      s.last = k;
      s.surface = z_hi(k);
    }
  }
  return s;
}

BulkByPhase bulk_by_phase(const ProfileAccumulator &acc, const FieldTable &t, std::size_t shown,
                          double rho_p) {
  const auto np = static_cast<std::size_t>(t.nphase);
  const DepthBins &bins = acc.settings().bins;
  const auto z_hi = [&](std::size_t k) { return bins.hi(static_cast<long>(k)); };
  std::vector<BulkBins> where(np);
  std::vector<double> value(np * kValues), fields;
  for (std::size_t p = 0; p < np; ++p) {
    const BulkColumns at = field_columns(t, t.value.data() + p * t.nbins * t.nfields);
    where[p] = bulk_bins(at, z_hi, shown);
    bulk_values(at, where[p], value.data() + p * kValues);
  }
  // the bulk values of phase p from a block's pooled sums
  const auto block_values = [&](std::span<const BlockSums *const> units, std::size_t p, double *v) {
    pooled_fields(acc, t, units, p, rho_p, fields);
    bulk_values(field_columns(t, fields.data()), where[p], v);
  };
  BulkByPhase out;
  std::vector<double> se(kValues);
  for (std::size_t p = 0; p < np; ++p) {
    const auto units = whole_units(acc, p);
    const auto err = blocking_analysis(units.size(), kValues,
                                       [&](std::size_t first, std::size_t len, double *v) {
                                         block_values({units.data() + first, len}, p, v);
                                       });
    std::transform(err.begin(), err.end(), se.begin(),
                   [](const BlockingResult &r) { return r.se; });
    out.phases.push_back(
        row_of(static_cast<int>(p), where[p].top.surface, value.data() + p * kValues, se.data()));
  }
  // the cycle means: the mean over the phases of each block of cycles
  const auto cycles = whole_cycles(acc);
  std::vector<double> one(kValues);
  const auto err =
      blocking_analysis(cycles.size(), kValues, [&](std::size_t first, std::size_t len, double *v) {
        std::fill(v, v + kValues, 0.0);
        for (std::size_t p = 0; p < np; ++p) {
          block_values({cycles.data() + first, len}, p, one.data());
          for (std::size_t i = 0; i < kValues; ++i) {
            v[i] += one[i] / static_cast<double>(np);
          }
        }
      });
  std::transform(err.begin(), err.end(), se.begin(), [](const BlockingResult &r) { return r.se; });
  std::vector<double> mean(kValues, 0.0);
  double surface = 0;
  for (std::size_t p = 0; p < np; ++p) {
    for (std::size_t i = 0; i < kValues; ++i) {
      mean[i] += value[p * kValues + i] / static_cast<double>(np);
    }
    surface += where[p].top.surface / static_cast<double>(np);
  }
  out.cycle = row_of(-1, surface, mean.data(), se.data());
  out.cycles = cycles.size();
  return out;
}

BulkByPhase bulk_from_table(const ProfileTable &t) {
  static const char *const kNames[] = {"phi", "ux", "mop_zz", "sk_zz", "mu_zz"};
  const int np = t.nphase();
  BulkByPhase out;
  std::vector<double> value(kValues), se(kValues), mean(kValues, 0.0), mean_se(kValues, 0.0);
  double surface = 0;
  for (int p = 0; p < np; ++p) {
    const BulkColumns at = [&](std::size_t k, BulkColumn c) {
      const std::string name = kNames[static_cast<std::size_t>(c)];
      return name == "mu_zz" && !t.has(name) ? kNaN : t.at(name, p, k);
    };
    const BulkColumns err = [&](std::size_t k, BulkColumn c) {
      const std::string name = std::string(kNames[static_cast<std::size_t>(c)]) + "_se";
      return !t.has(name) ? kNaN : t.at(name, p, k);
    };
    const BulkBins b = bulk_bins(
        at, [&](std::size_t k) { return t.at("z_hi", p, k); }, t.nbins());
    bulk_values(at, b, value.data());
    // the errors of the bins, and of the phases below, taken as moving together (the
    // mean of their SEs: an upper bound), for want of the blocks
    bulk_values(err, b, se.data());
    se[kBns] = std::hypot(err(0, BulkColumn::MopZZ), err(0, BulkColumn::SkZZ));
    out.phases.push_back(row_of(p, b.top.surface, value.data(), se.data()));
    for (std::size_t i = 0; i < kValues; ++i) {
      mean[i] += value[i] / np;
      mean_se[i] += se[i] / np;
    }
    surface += b.top.surface / np;
  }
  out.cycle = row_of(-1, surface, mean.data(), mean_se.data());
  return out;
}

} // namespace chutepost

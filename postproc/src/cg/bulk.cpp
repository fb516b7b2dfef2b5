#include "cg/bulk.hpp"

#include "cg/block_stats.hpp"
#include "cg/phase_derivative.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>

namespace chutepost {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
enum Value : std::size_t { kBns, kBvf, kUSurface, kMuZZ, kUMean, kValues };

// The bulk values but BNS are means over bulk bins of a column of `of`: BVF phi's over
// bins 1 to the one under the highest bulk bin (which the surface's tail reaches),
// u_surface u_x's of that bin, mu_zz the stress ratio's over the bins that have one, u_mean
// u_x's weighted by the mass (at's rho) of every bin above the base's (a bin empty in
// this block carries no mass). `of` is at for the values, the bins' SEs for an upper
// bound of their errors (the bins taken as moving together).
void bulk_means(const BulkColumns &at, const BulkColumns &of, const BulkBins &b, double *out) {
  double phi = 0;
  for (std::size_t k = 1; k < b.top.last; ++k) {
    phi += of(k, BulkColumn::Phi);
  }
  out[kBvf] = b.top.last > 1 ? phi / static_cast<double>(b.top.last - 1) : kNaN;
  out[kUSurface] = b.top.last > 0 ? of(b.top.last - 1, BulkColumn::Ux) : kNaN;
  double mu = 0;
  for (std::size_t k : b.with_mu) {
    mu += of(k, BulkColumn::MuZZ);
  }
  out[kMuZZ] = b.with_mu.empty() ? kNaN : mu / static_cast<double>(b.with_mu.size());
  double mass = 0, momentum = 0;
  for (std::size_t k = 1; k < b.shown; ++k) {
    const double rho = at(k, BulkColumn::Rho);
    if (rho > 0) {
      mass += rho;
      momentum += rho * of(k, BulkColumn::Ux);
    }
  }
  out[kUMean] = mass > 0 ? momentum / mass : kNaN;
}

// The bulk values of one phase from its fields (at(k, column)), with the bins where
// `b` found its bulk: a block lacking the stress ratio of one of them gives none.
void bulk_values(const BulkColumns &at, const BulkBins &b, double *out) {
  out[kBns] = at(0, BulkColumn::MopZZ) + at(0, BulkColumn::SkZZ);
  bulk_means(at, at, b, out);
}

BulkBins bulk_bins(const BulkColumns &at, const std::function<double(std::size_t)> &z_hi,
                   std::size_t shown, bool vibrated) {
  BulkBins b;
  b.top = free_surface(at, z_hi, shown);
  b.shown = shown;
  const auto finite = [&](std::size_t k, std::initializer_list<BulkColumn> cs) {
    return std::all_of(cs.begin(), cs.end(), [&](BulkColumn c) { return std::isfinite(at(k, c)); });
  };
  for (std::size_t k = 1; k <= b.top.last; ++k) {
    if (finite(k, {BulkColumn::MuZZ})) {
      b.with_mu.push_back(k);
    }
    if (k >= 2 && k < b.top.last && finite(k, {BulkColumn::DszzDz, BulkColumn::Phi})) {
      if (!vibrated || finite(k, {BulkColumn::Az})) {
        b.with_balance.push_back(k);
      }
      if (finite(k, {BulkColumn::AzForce})) {
        b.with_force.push_back(k);
      }
    }
    if (k >= 2 && k < b.top.last && finite(k, {BulkColumn::DszxDz, BulkColumn::Phi})) {
      b.with_tangential.push_back(k);
    }
  }
  return b;
}

// The normal momentum balance over a phase's bulk (SPEC.md 5; the findings' "A/B close
// to 1"): sum A and sum B over `bins`, A = -d sigma_zz / dz, B = rho_p phi (g_n + a_z),
// a_z the phase derivative of u_z (0 without vibration) or, with `force`, the bins'
// acceleration from the particles' forces. Summed over the bulk, not a mean of the bins'
// ratios: B nears 0 in a bed in free flight, where the balance itself holds.
struct BalanceSums {
  double a = kNaN, b = kNaN;
};
BalanceSums balance_sums(const BulkColumns &at, const std::vector<std::size_t> &bins, double rho_p,
                         double g_n, bool vibrated, bool force) {
  if (bins.empty()) {
    return {};
  }
  BalanceSums s{0, 0};
  for (std::size_t k : bins) {
    const double az = force ? at(k, BulkColumn::AzForce) : vibrated ? at(k, BulkColumn::Az) : 0.0;
    s.a -= at(k, BulkColumn::DszzDz);
    s.b += rho_p * at(k, BulkColumn::Phi) * (g_n + az);
  }
  return s;
}

// The tangential momentum balance over a phase's bulk (SPEC.md 5; the study's C/D about
// 0.5 and 1.5 at T/4 and 3T/4): sum C and sum D over `bins`, C = d sigma_zx / dz,
// D = rho_p phi g_x, g_x = g sin theta (the bed's acceleration along the slope is C/D - 1).
BalanceSums tangential_sums(const BulkColumns &at, const std::vector<std::size_t> &bins,
                            double rho_p, double g_x) {
  if (bins.empty()) {
    return {};
  }
  BalanceSums s{0, 0};
  for (std::size_t k : bins) {
    s.a += at(k, BulkColumn::DszxDz);
    s.b += rho_p * at(k, BulkColumn::Phi) * g_x;
  }
  return s;
}

BulkRow row_of(int phase, double surface, const double *value, const double *se) {
  BulkRow r;
  r.phase = phase;
  r.surface = surface;
  r.bns = value[kBns];
  r.bvf = value[kBvf];
  r.u_surface = value[kUSurface];
  r.mu_zz = value[kMuZZ];
  r.u_mean = value[kUMean];
  r.bns_se = se[kBns];
  r.bvf_se = se[kBvf];
  r.u_surface_se = se[kUSurface];
  r.mu_zz_se = se[kMuZZ];
  r.u_mean_se = se[kUMean];
  return r;
}

// 1 where the blocking analysis levelled off, 0 where not (the SE a lower bound), not a
// number where it gave no SE at all.
double plateau_flag(const BlockingResult &e) {
  return !std::isfinite(e.se) ? kNaN : e.plateau ? 1.0 : 0.0;
}

void mark_plateaus(const std::vector<BlockingResult> &err, BulkRow &r) {
  for (std::size_t i = 0; i < kValues; ++i) {
    r.plateau[i] = plateau_flag(err[i]);
  }
}

// The field of each BulkColumn, in its order: one list for the blocks' fields and the CSV's.
constexpr const char *kColumnNames[] = {"phi",     "ux",      "mop_zz", "sk_zz",    "mu_zz",
                                        "dszz_dz", "dszx_dz", "az",     "az_force", "rho"};
static_assert(std::size(kColumnNames) == static_cast<std::size_t>(BulkColumn::Rho) + 1);

const char *column_name(BulkColumn c) {
  return kColumnNames[static_cast<std::size_t>(c)];
}

// The columns of a FieldTable's phase, or of fields laid out as pooled_fields'.
BulkColumns field_columns(const FieldTable &t, const double *F) {
  std::array<std::size_t, std::size(kColumnNames)> idx{};
  for (std::size_t i = 0; i < idx.size(); ++i) {
    idx[i] = t.field(kColumnNames[i]);
  }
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

namespace {

// Each phase's fields from the pooled sums of a block of whole cycles, its a_z the phase
// derivative of the block's own u_z (the derivative needs every phase).
void pooled_cycle_fields(const ProfileAccumulator &acc, const FieldTable &t,
                         std::span<const BlockSums *const> cycles, double rho_p,
                         std::vector<std::vector<double>> &F) {
  const auto np = static_cast<std::size_t>(t.nphase);
  for (std::size_t p = 0; p < np; ++p) {
    pooled_fields(acc, t, cycles, p, rho_p, F[p]);
  }
  const std::vector<double> w = phase_derivative_weights(t.nphase, acc.clock().period());
  const std::size_t uz = t.field("uz"), az = t.field("az"), nf = t.nfields;
  std::vector<double> series(np);
  for (std::size_t k = 0; !w.empty() && k < t.nbins; ++k) {
    for (std::size_t q = 0; q < np; ++q) {
      series[q] = F[q][k * nf + uz];
    }
    for (std::size_t p = 0; p < np; ++p) {
      F[p][k * nf + az] = phase_derivative(w, series, static_cast<int>(p));
    }
  }
}

// What is blocked over whole cycles, from each phase's fields F: the cycle means of the
// bulk values (out[0 .. kValues)) and per phase the sums of its normal balance, with a_z
// from u_z (sums[kSums p]) and from the forces (sums[kSums p + 1]), and of its tangential
// balance (sums[kSums p + 2]).
constexpr std::size_t kSums = 3;
struct CycleValues {
  std::vector<double> mean;
  std::vector<BalanceSums> sums;
};
CycleValues cycle_values(const ProfileAccumulator &acc, const FieldTable &t,
                         const std::vector<BulkBins> &where, double rho_p,
                         const std::vector<std::vector<double>> &F) {
  const auto np = static_cast<std::size_t>(t.nphase);
  const bool vibrated = acc.clock().vibrated();
  const double g_n = -acc.settings().gravity[2], g_x = acc.settings().gravity[0];
  CycleValues c{std::vector<double>(kValues, 0.0), std::vector<BalanceSums>(kSums * np)};
  std::vector<double> one(kValues);
  for (std::size_t p = 0; p < np; ++p) {
    const BulkColumns at = field_columns(t, F[p].data());
    bulk_values(at, where[p], one.data());
    for (std::size_t i = 0; i < kValues; ++i) {
      c.mean[i] += one[i] / static_cast<double>(np);
    }
    c.sums[kSums * p] = balance_sums(at, where[p].with_balance, rho_p, g_n, vibrated, false);
    c.sums[kSums * p + 1] = balance_sums(at, where[p].with_force, rho_p, g_n, vibrated, true);
    c.sums[kSums * p + 2] = tangential_sums(at, where[p].with_tangential, rho_p, g_x);
  }
  return c;
}

// The cycle means and A/B over each phase's bulk (balance_sums, a_z from u_z and from the
// forces), in one blocking analysis over blocks of whole cycles, each block's phases
// pooled once. The error of the ratio r = A / B is that of the linearised block values
// (A_b - r B_b) / B (the delta method): a ratio per block would be ruled by the blocks
// whose B nears 0 (at f = 10 a block's a_z carries the bed's slow drift over one cycle's
// consecutive frames).
void over_cycles(const ProfileAccumulator &acc, const FieldTable &t,
                 const std::vector<BulkBins> &where, double rho_p, BulkByPhase &out) {
  const auto np = static_cast<std::size_t>(t.nphase);
  std::vector<std::vector<double>> F(np);
  for (std::size_t p = 0; p < np; ++p) {
    const auto first = t.value.begin() + static_cast<std::ptrdiff_t>(p * t.nbins * t.nfields);
    F[p].assign(first, first + static_cast<std::ptrdiff_t>(t.nbins * t.nfields));
  }
  const CycleValues whole = cycle_values(acc, t, where, rho_p, F);
  const auto cycles = whole_cycles(acc);
  const auto err = blocking_analysis(
      cycles.size(), kValues + kSums * np, [&](std::size_t first, std::size_t len, double *v) {
        pooled_cycle_fields(acc, t, {cycles.data() + first, len}, rho_p, F);
        const CycleValues block = cycle_values(acc, t, where, rho_p, F);
        std::copy(block.mean.begin(), block.mean.end(), v);
        for (std::size_t i = 0; i < kSums * np; ++i) {
          const double r = whole.sums[i].a / whole.sums[i].b;
          v[kValues + i] = (block.sums[i].a - r * block.sums[i].b) / whole.sums[i].b;
        }
      });
  // the cycle means of the all-block fields (whole.mean), as each phase's row is
  std::vector<double> se(kValues);
  double surface = 0;
  for (std::size_t p = 0; p < np; ++p) {
    surface += where[p].top.surface / static_cast<double>(np);
  }
  std::transform(err.begin(), err.begin() + kValues, se.begin(),
                 [](const BlockingResult &r) { return r.se; });
  out.cycle = row_of(-1, surface, whole.mean.data(), se.data());
  mark_plateaus(err, out.cycle);
  out.cycles = cycles.size();
  for (std::size_t p = 0; p < np; ++p) {
    const BlockingResult &a = err[kValues + kSums * p], &f = err[kValues + kSums * p + 1],
                         &c = err[kValues + kSums * p + 2];
    BulkRow &r = out.phases[p];
    r.a_over_b = whole.sums[kSums * p].a / whole.sums[kSums * p].b;
    r.a_over_b_se = a.se;
    r.a_over_b_force = whole.sums[kSums * p + 1].a / whole.sums[kSums * p + 1].b;
    r.a_over_b_force_se = f.se;
    r.plateau[kValues] = plateau_flag(a);
    r.plateau[kValues + 1] = plateau_flag(f);
    r.c_over_d = whole.sums[kSums * p + 2].a / whole.sums[kSums * p + 2].b;
    r.c_over_d_se = c.se;
    r.plateau[kValues + 2] = plateau_flag(c);
  }
}

} // namespace

BulkByPhase bulk_by_phase(const ProfileAccumulator &acc, const FieldTable &t, std::size_t shown,
                          double rho_p) {
  const auto np = static_cast<std::size_t>(t.nphase);
  const DepthBins &bins = acc.settings().bins;
  const auto z_hi = [&](std::size_t k) { return bins.hi(static_cast<long>(k)); };
  std::vector<BulkBins> where(np);
  std::vector<double> value(np * kValues), fields, se(kValues);
  for (std::size_t p = 0; p < np; ++p) {
    const BulkColumns at = field_columns(t, t.value.data() + p * t.nbins * t.nfields);
    where[p] = bulk_bins(at, z_hi, shown, acc.clock().vibrated());
    bulk_values(at, where[p], value.data() + p * kValues);
  }
  // each phase's values with their errors from its own blocks (whole_units)
  BulkByPhase out;
  for (std::size_t p = 0; p < np; ++p) {
    const auto units = whole_units(acc, p);
    const auto err = blocking_analysis(
        units.size(), kValues, [&](std::size_t first, std::size_t len, double *v) {
          pooled_fields(acc, t, {units.data() + first, len}, p, rho_p, fields);
          bulk_values(field_columns(t, fields.data()), where[p], v);
        });
    std::transform(err.begin(), err.end(), se.begin(),
                   [](const BlockingResult &r) { return r.se; });
    out.phases.push_back(
        row_of(static_cast<int>(p), where[p].top.surface, value.data() + p * kValues, se.data()));
    mark_plateaus(err, out.phases.back());
  }
  over_cycles(acc, t, where, rho_p, out);
  return out;
}

namespace {

// The errors of bulk_values from the bins' SEs (err(k, column)) alone: the bins, and the
// phases of a cycle mean, taken as moving together (the mean of their SEs, an upper
// bound), for want of the blocks; BNS's two terms as independent.
void upper_bound_errors(const BulkColumns &at, const BulkColumns &err, const BulkBins &b,
                        double *se) {
  se[kBns] = std::hypot(err(0, BulkColumn::MopZZ), err(0, BulkColumn::SkZZ));
  bulk_means(at, err, b, se);
}

} // namespace

BulkByPhase bulk_from_table(const ProfileTable &t) {
  const int np = t.nphase();
  BulkByPhase out;
  std::vector<double> value(kValues), se(kValues), mean(kValues, 0.0), mean_se(kValues, 0.0);
  double surface = 0;
  for (int p = 0; p < np; ++p) {
    const BulkColumns at = [&](std::size_t k, BulkColumn c) {
      const std::string name = column_name(c);
      return t.has(name) ? t.at(name, p, k) : kNaN; // a column of older profiles: none
    };
    const BulkColumns err = [&](std::size_t k, BulkColumn c) {
      const std::string name = std::string(column_name(c)) + "_se";
      return !t.has(name) ? kNaN : t.at(name, p, k);
    };
    const BulkBins b = bulk_bins(
        at, [&](std::size_t k) { return t.at("z_hi", p, k); }, t.nbins(), false);
    bulk_values(at, b, value.data());
    upper_bound_errors(at, err, b, se.data());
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

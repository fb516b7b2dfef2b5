#include "cg/profile_fields.hpp"

#include "cg/block_stats.hpp"
#include "cg/phase_derivative.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace chutepost {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char *const kAxes[3] = {"x", "y", "z"};

std::vector<std::string> field_names() {
  std::vector<std::string> n{"phi", "rho", "ux", "uy", "uz"};
  for (const char *t : {"sk", "sc", "s"}) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        n.push_back(std::string(t) + "_" + kAxes[a] + kAxes[b]);
      }
    }
  }
  for (const char *x :
       {"P", "tau", "mu", "mu_zz", "Tg", "coord", "gammadot", "I", "mop_zx", "mop_zy", "mop_zz",
        "dmop_zx", "dmop_zy", "dmop_zz", "dszz_dz", "dszx_dz", "az", "az_force"}) {
    n.emplace_back(x);
  }
  return n;
}

enum : std::size_t {
  kPhi,
  kRho,
  kUx,
  kUy,
  kUz,
  kSk = 5,
  kSc = 14,
  kS = 23,
  kP = 32,
  kTau,
  kMu,
  kMuZZ,
  kTg,
  kCoord,
  kGdot,
  kI,
  kMop,
  kDmop = kMop + 3,
  kDszz = kDmop + 3,
  kDszx,
  kAz,
  kAzForce,
  kCount
};

// Fields of one phase from its bin sums over `frames` frames (contact data over
// contact_frames); u_ref: mean velocity per bin for the kinetic stress (null: own).
void fields_of_phase(const BinSums *S, std::size_t nbins, double frames, double contact_frames,
                     const std::vector<std::array<double, 3>> *u_ref, double rho_p, double dz,
                     double *out /* nbins * kCount */, std::vector<std::array<double, 3>> *u_out) {
  for (std::size_t k = 0; k < nbins; ++k) {
    double *F = out + k * kCount;
    std::fill(F, F + kCount, kNaN);
    if (frames <= 0) {
      continue;
    }
    const BinSums &s = S[k];
    F[kPhi] = s.volume / frames;
    F[kRho] = s.mass / frames;
    std::array<double, 3> u{kNaN, kNaN, kNaN};
    if (s.mass > 0) {
      for (int a = 0; a < 3; ++a) {
        u[a] = s.mv[a] / s.mass;
      }
    }
    if (u_out != nullptr) {
      (*u_out)[k] = u;
    }
    for (int a = 0; a < 3; ++a) {
      F[kUx + a] = u[a];
    }
    if (s.force_mass > 0) {
      F[kAzForce] = s.fz / s.force_mass;
    }
    const std::array<double, 3> &uk = u_ref != nullptr ? (*u_ref)[k] : u;
    if (s.mass > 0) {
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          // sum m (v - u)_a (v - u)_b = mvv - u_a mv_b - mv_a u_b + u_a u_b m
          F[kSk + 3 * a + b] =
              (s.mvv[3 * a + b] - uk[a] * s.mv[b] - s.mv[a] * uk[b] + uk[a] * uk[b] * s.mass) /
              frames;
        }
      }
      F[kTg] = (F[kSk] + F[kSk + 4] + F[kSk + 8]) / (3.0 * F[kRho]);
    }
    if (contact_frames > 0) {
      for (int c = 0; c < 9; ++c) {
        F[kSc + c] = s.contact[c] / contact_frames;
        F[kS + c] = (s.mass > 0 ? F[kSk + c] : 0.0) + F[kSc + c];
      }
      F[kP] = (F[kS] + F[kS + 4] + F[kS + 8]) / 3.0;
      F[kTau] = -F[kS + 6]; // tau = -sigma_zx (SPEC.md 4)
      F[kMu] = F[kTau] / F[kP];
      F[kMuZZ] = F[kTau] / F[kS + 8];
      if (s.count > 0) {
        F[kCoord] = s.contacts / s.count;
      }
    }
    for (int b = 0; b < 3; ++b) {
      F[kMop + b] = s.mop[b] / frames;
      F[kDmop + b] = F[kSc + 6 + b] - F[kMop + b];
    }
  }
  // depth derivatives (centred inside, one-sided at the ends): the shear rate du_x/dz and
  // the stress gradients of the momentum balance (chutepost balance). Taken per block
  // like every field, their errors come from the blocks: the stress of neighbouring bins
  // rises and falls together (the bed's load swings from frame to frame), so errors of
  // the bins taken as independent would overstate a gradient's error many times.
  for (std::size_t k = 0; k < nbins; ++k) {
    double *F = out + k * kCount;
    const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < nbins ? k + 1 : k;
    if (b > a) {
      const double span = static_cast<double>(b - a) * dz;
      constexpr std::size_t kGradients[3][2] = {{kGdot, kUx}, {kDszz, kS + 8}, {kDszx, kS + 6}};
      for (const auto &[to, from] : kGradients) {
        F[to] = (out[b * kCount + from] - out[a * kCount + from]) / span;
      }
    }
    const double d = S[k].count > 0 ? 2.0 * S[k].radius / S[k].count : kNaN;
    F[kI] = std::fabs(F[kGdot]) * d / std::sqrt(F[kP] / rho_p);
  }
}

// Blocking analysis (Flyvbjerg and Petersen 1989), per value: the units of a phase (one
// cycle, or frames_per_block frames, each) are grouped into equal blocks of L = 1, 2, 4,
// ... consecutive units (blocking_analysis); each block's field is computed from its
// summed sums, and SE(L) is the scatter of the block values over sqrt(blocks). The SE
// reported is SE(L) at the smallest L with L^3 > 2 N (SE(L) / SE(1))^4 (Lee, Needs and
// others, Phys. Rev. E 83, 066706 (2011); (SE(L)/SE(1))^2 estimates 2 tau / unit, so this
// asks for blocks well beyond the correlation time); when no L qualifies the largest L
// is reported and flagged (plateau = 0): the series is too short for its memory.
void blocking_errors(const ProfileAccumulator &acc, double rho_p, FieldTable &t) {
  const auto np = static_cast<std::size_t>(t.nphase);
  const std::size_t per_phase = t.nbins * kCount;
  t.block_units.assign(t.value.size(), kNaN);
  t.block_count.assign(t.value.size(), 0.0);
  t.plateau.assign(t.value.size(), 0.0);
  std::vector<double> fields;
  for (std::size_t p = 0; p < np; ++p) {
    const auto units = whole_units(acc, p);
    const auto results = blocking_analysis(
        units.size(), per_phase, [&](std::size_t first, std::size_t len, double *out) {
          pooled_fields(acc, t, {units.data() + first, len}, p, rho_p, fields);
          std::copy(fields.begin(), fields.end(), out);
        });
    for (std::size_t i = 0; i < per_phase; ++i) {
      if (!std::isfinite(results[i].se)) {
        continue;
      }
      const std::size_t g = p * per_phase + i;
      t.se[g] = results[i].se;
      t.block_units[g] = results[i].block_len;
      t.block_count[g] = results[i].blocks;
      t.plateau[g] = results[i].plateau ? 1.0 : 0.0;
    }
  }
}

// The bed's acceleration a_z (SPEC.md 5): the phase derivative of each bin's mean u_z
// (from the all-block means), with its error from a blocking analysis of the same
// derivative taken per unit over the units with frames at every phase (the derivative is
// linear in the unit's phase means; a cut first or last cycle is left out of the error,
// kept in the value). The bed's u_z at the phases of one cycle moves together (the bed
// bounces as a whole, more in one cycle than the next), so the phases' errors taken as
// independent, as chutepost balance did, can overstate a_z's error many times. A unit
// where the bin is empty at some phase (a surface bin) gives no derivative and is left
// out. Where the frames of a unit are consecutive in time (at f = 10 the decks dump one
// cycle's phases at a time, every 54 cycles) a slow motion of the bed, not periodic over
// the cycle, enters each unit's derivative at the wrap from the last phase to the first:
// it averages out over units, and its scatter is in the error (largest next to the wrap).
// Unvibrated runs and fewer than 3 phases: NaN.
void bed_acceleration(const ProfileAccumulator &acc, FieldTable &t) {
  const std::vector<double> w = phase_derivative_weights(t.nphase, acc.clock().period());
  if (w.empty()) {
    return;
  }
  const auto np = static_cast<std::size_t>(t.nphase), nb = t.nbins;
  std::vector<double> uz(np);
  for (std::size_t k = 0; k < nb; ++k) {
    for (std::size_t q = 0; q < np; ++q) {
      uz[q] = t.at(static_cast<int>(q), k, kUz);
    }
    for (std::size_t p = 0; p < np; ++p) {
      t.value[t.index(static_cast<int>(p), k, kAz)] = phase_derivative(w, uz, static_cast<int>(p));
    }
  }
  std::vector<std::vector<double>> series(np * nb); // per unit, [phase * nb + bin]
  for (const BlockSums *b : whole_cycles(acc)) {
    for (std::size_t k = 0; k < nb; ++k) {
      for (std::size_t q = 0; q < np; ++q) {
        const BinSums &s = b->bins[q * nb + k];
        uz[q] = s.mass > 0 ? s.mv[2] / s.mass : kNaN;
      }
      for (std::size_t p = 0; p < np; ++p) {
        series[p * nb + k].push_back(phase_derivative(w, uz, static_cast<int>(p)));
      }
    }
  }
  for (std::size_t p = 0; p < np; ++p) {
    for (std::size_t k = 0; k < nb; ++k) {
      const BlockingResult r = blocking_se(series[p * nb + k]);
      const std::size_t g = t.index(static_cast<int>(p), k, kAz);
      t.se[g] = r.se;
      t.block_units[g] = std::isfinite(r.se) ? r.block_len : kNaN;
      t.block_count[g] = r.blocks;
      t.plateau[g] = r.plateau ? 1.0 : 0.0;
    }
  }
}

} // namespace

std::size_t shown_bins(const FieldTable &t, const DepthBins &bins, double zmax) {
  std::size_t last = 0;
  for (int p = 0; p < t.nphase; ++p) {
    for (std::size_t k = 0; k < t.nbins; ++k) {
      if (t.at(p, k, kPhi) > 0) {
        last = std::max(last, k + 1);
      }
    }
  }
  std::size_t shown = 0;
  while (shown < last && bins.lo(static_cast<long>(shown)) < zmax) {
    ++shown;
  }
  return shown;
}

std::vector<const BlockSums *> whole_units(const ProfileAccumulator &acc, std::size_t p) {
  double most = 0;
  for (const auto &[key, b] : acc.blocks()) {
    most = std::max(most, b.frames[p]);
  }
  std::vector<const BlockSums *> units;
  for (const auto &[key, b] : acc.blocks()) {
    if (most > 0 && b.frames[p] == most) {
      units.push_back(&b);
    }
  }
  return units;
}

std::vector<const BlockSums *> whole_cycles(const ProfileAccumulator &acc) {
  if (acc.clock().nphase() == 1) {
    return whole_units(acc, 0); // unvibrated: the blocks of frames, as the phase's own
  }
  std::vector<const BlockSums *> units;
  for (const auto &[key, b] : acc.blocks()) {
    if (std::all_of(b.frames.begin(), b.frames.end(), [](double n) { return n > 0; })) {
      units.push_back(&b);
    }
  }
  return units;
}

void pooled_fields(const ProfileAccumulator &acc, const FieldTable &t,
                   std::span<const BlockSums *const> units, std::size_t p, double rho_p,
                   std::vector<double> &out) {
  const std::size_t nb = t.nbins;
  std::vector<BinSums> sums(nb);
  double frames = 0, cframes = 0;
  for (const BlockSums *b : units) {
    for (std::size_t i = 0; i < nb; ++i) {
      sums[i].add(b->bins[p * nb + i]);
    }
    frames += b->frames[p];
    cframes += b->contact_frames[p];
  }
  std::vector<std::array<double, 3>> u(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    for (std::size_t a = 0; a < 3; ++a) {
      u[k][a] = t.at(static_cast<int>(p), k, kUx + a);
    }
  }
  out.resize(nb * kCount);
  fields_of_phase(sums.data(), nb, frames, cframes, &u, rho_p, acc.settings().bins.dz, out.data(),
                  nullptr);
}

std::size_t FieldTable::field(const std::string &name) const {
  for (std::size_t f = 0; f < names.size(); ++f) {
    if (names[f] == name) {
      return f;
    }
  }
  throw std::out_of_range("no field " + name);
}

FieldTable compute_fields(const ProfileAccumulator &acc, double rho_p) {
  FieldTable t;
  t.names = field_names();
  t.nphase = acc.clock().nphase();
  t.nbins = acc.nbins();
  t.nfields = kCount;
  t.nblocks = acc.blocks().size();
  const auto np = static_cast<std::size_t>(t.nphase), nb = t.nbins;
  const double dz = acc.settings().bins.dz;

  // totals over blocks
  std::vector<BinSums> total(np * nb);
  std::vector<double> frames(np, 0.0), cframes(np, 0.0);
  t.blocks_used.assign(np, 0.0);
  for (const auto &[key, b] : acc.blocks()) {
    for (std::size_t i = 0; i < b.bins.size(); ++i) {
      total[i].add(b.bins[i]);
    }
    for (std::size_t p = 0; p < np; ++p) {
      frames[p] += b.frames[p];
      cframes[p] += b.contact_frames[p];
      t.blocks_used[p] += b.frames[p] > 0 ? 1.0 : 0.0;
    }
  }
  t.frames = frames;
  t.value.assign(np * nb * kCount, kNaN);
  t.se.assign(np * nb * kCount, kNaN);
  t.samples.assign(np * nb, 0.0);
  for (std::size_t p = 0; p < np; ++p) {
    fields_of_phase(total.data() + p * nb, nb, frames[p], cframes[p], nullptr, rho_p, dz,
                    t.value.data() + p * nb * kCount, nullptr);
  }
  blocking_errors(acc, rho_p, t);
  bed_acceleration(acc, t);
  for (std::size_t i = 0; i < np * nb; ++i) {
    t.samples[i] = total[i].samples;
  }
  return t;
}

} // namespace chutepost

// Bulk series of the phase-resolved profiles (SPEC.md 5, 8): per phase bin the normal
// stress at the base (BNS), the bulk volume fraction (BVF), the free surface, the
// surface velocity and the bulk stress ratio, and their means over the cycle. Their
// errors come from the profiles' own blocks (profile_fields): each block's bulk value is
// computed from its pooled sums. The bins of a depth mean, and the phases of a cycle
// mean, rise and fall together (the bed's load and packing swing from cycle to cycle)
// or against each other (a bed that dilates at one phase compacts at another): taken per
// block, their correlation is in the error as it is, neither assumed independent (too
// small an error) nor assumed to move together (the mean of the SEs, an upper bound).
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "cg/profile_fields.hpp"
#include "io/profile_table.hpp"

namespace chutepost {

struct BulkRow {
  int phase = 0;              // phase bin (the cycle mean: -1)
  double bns = 0, bns_se = 0; // normal stress on the planes of the lowest bin: mop_zz + sk_zz
  double bvf = 0, bvf_se = 0; // mean phi of bins 1 .. last - 1 (last: the highest bulk bin)
  double surface = 0;         // free surface: where phi falls below half the bulk value
  double u_surface = 0, u_surface_se = 0; // ux of bin last - 1
  double mu_zz = 0, mu_zz_se = 0;         // mean tau / sigma_zz of bins 1 .. last
  double u_mean = 0, u_mean_se = 0;       // mass-weighted mean u_x of every bin above bin 0
  // sum A / sum B of the normal momentum balance over bins 2 .. last - 1 (SPEC.md 5), with
  // a_z from u_z and from the forces; from blocks only (not a number from a CSV alone)
  double a_over_b = NAN, a_over_b_se = NAN, a_over_b_force = NAN, a_over_b_force_se = NAN;
  // sum C / sum D of the tangential balance over the same bins (C = d sigma_zx / dz,
  // D = rho_p phi g sin theta), from blocks only
  double c_over_d = NAN, c_over_d_se = NAN;
  // per value (BNS, BVF, u_surface, mu_zz, u_mean, A/B, A/B_force, C/D): 1 where its blocking
  // analysis reached a plateau, 0 where the series is short for its memory (the SE then a
  // lower bound), not a number where the errors are not from blocks or it gave no SE
  std::array<double, 8> plateau{NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
};

struct BulkByPhase {
  std::vector<BulkRow> phases; // one per phase bin
  BulkRow cycle;               // the means over the phase bins
  std::size_t cycles = 0; // the cycle mean's units: whole_cycles (unvibrated: blocks of frames)
};

// The columns a bulk value reads, at(bin, column), of one phase.
enum class BulkColumn { Phi, Ux, MopZZ, SkZZ, MuZZ, DszzDz, DszxDz, Az, AzForce, Rho };
using BulkColumns = std::function<double(std::size_t, BulkColumn)>;

// Highest bin below the free surface (phi at least half the bulk value, the bulk value
// the upper quartile of bins 1 .. shown - 1, robust to the surface's tail) and the
// surface height (z_hi of that bin), for one phase.
struct FreeSurface {
  std::size_t last = 0; // 0: no bulk bin
  double surface = 0;
};
FreeSurface free_surface(const BulkColumns &at, const std::function<double(std::size_t)> &z_hi,
                         std::size_t shown);

// Where a phase's bulk is: its highest bulk bin, the bulk bins whose stress ratio the
// all-block fields have, and the bins of its momentum balance (2 .. last - 1, whose
// centred depth derivative stays in the bulk) with the balance's fields, a_z from u_z
// or from the forces, and of its tangential balance.
struct BulkBins {
  FreeSurface top;
  std::size_t shown = 0; // the bins the profile shows
  std::vector<std::size_t> with_mu, with_balance, with_force, with_tangential;
};

// From the profiles' blocks (chutepost profiles): shown, the bins the profile shows
// (shown_bins); rho_p as for compute_fields.
BulkByPhase bulk_by_phase(const ProfileAccumulator &acc, const FieldTable &t, std::size_t shown,
                          double rho_p);

// From a profiles CSV alone (no blocks: chutepost balance --bulk): the same values, with
// the errors of the bins, and of the phases, taken as moving together (the mean of their
// SEs, an upper bound).
BulkByPhase bulk_from_table(const ProfileTable &t);

} // namespace chutepost

// Fields of the phase-averaged profiles (SPEC.md 4) from the accumulated sums, each
// with its standard error from a blocking analysis (profile_fields.cpp): the field is
// computed from the sums of blocks of L consecutive units (kinetic stress about the
// all-block mean velocity), L chosen per value where SE(L) has levelled off; the block
// length, the number of blocks and whether a plateau was reached are kept beside it.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cg/profile_sums.hpp"

namespace chutepost {

struct FieldTable {
  std::vector<std::string> names;
  int nphase = 1;
  std::size_t nbins = 0, nfields = 0, nblocks = 0;
  std::vector<double> value, se;   // [(phase * nbins + bin) * nfields + field]
  std::vector<double> block_units; // block length of each SE, in accumulator blocks
  std::vector<double> block_count; // blocks the SE is taken from (independent at a plateau)
  std::vector<double> plateau;     // 1: SE(L) levelled off; 0: series too short, flagged
  std::vector<double> frames;      // per phase
  std::vector<double> samples;     // particle centres per (phase, bin), summed over frames
  std::vector<double> blocks_used; // blocks with frames, per phase
  double at(int p, std::size_t k, std::size_t f) const {
    return value[(p * nbins + k) * nfields + f];
  }
  double err(int p, std::size_t k, std::size_t f) const {
    return se[(p * nbins + k) * nfields + f];
  }
  std::size_t index(int p, std::size_t k, std::size_t f) const {
    return (static_cast<std::size_t>(p) * nbins + k) * nfields + f;
  }
  std::size_t field(const std::string &name) const; // throws std::out_of_range
};

// rho_p: particle material density, for the inertial number.
FieldTable compute_fields(const ProfileAccumulator &acc, double rho_p);

// The bins a profile shows: up to the highest holding particle volume at some phase, and
// below zmax (bins whose lower edge is at or above it left out).
std::size_t shown_bins(const FieldTable &t, const DepthBins &bins, double zmax);

// The blocking units of phase p: the accumulator's blocks holding as many frames of that
// phase as the fullest one (a run's first or last cycle may be cut), in time order.
std::vector<const BlockSums *> whole_units(const ProfileAccumulator &acc, std::size_t p);
// The units with frames at every phase (a cut first or last cycle left out; a phase
// dumped twice in a cycle leaves it in, each phase's fields weighting its own frames):
// the cycles a quantity combining phases (a phase derivative, a cycle mean) is blocked
// over. Unvibrated runs: whole_units of the one phase.
std::vector<const BlockSums *> whole_cycles(const ProfileAccumulator &acc);
// Fields of phase p from the summed sums of `units`, as the blocking analysis computes
// them per block (kinetic stress about t's all-block mean velocity); out[k * t.nfields + f].
void pooled_fields(const ProfileAccumulator &acc, const FieldTable &t,
                   std::span<const BlockSums *const> units, std::size_t p, double rho_p,
                   std::vector<double> &out);

} // namespace chutepost

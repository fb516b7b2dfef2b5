// The bulk series (cg/bulk) as CSV: PHASES, one row per phase bin (phase_bin, phase,
// BNS, BVF, surface, u_surface, mu_zz, A_over_B, A_over_B_force, C_over_D, each value followed by
// its SE, and at the end NAME_plateau: 1 where its blocking analysis levelled off, 0
// where the series is short for its memory, nan without blocks), and CYCLE, the means
// over the cycle of all but the balance, in one row (cycles: the whole cycles its errors
// come from, an NV flow's whole blocks of frames; 0 where they are not from blocks).
// Written atomically.
#pragma once

#include <string>

#include "cg/bulk.hpp"

namespace chutepost {

void write_bulk_csv(const std::string &phases_path, const std::string &cycle_path,
                    const BulkByPhase &b, int nphase);

} // namespace chutepost

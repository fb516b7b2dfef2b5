// The bulk series (cg/bulk) as CSV: PHASES, one row per phase bin (phase_bin, phase,
// BNS, BVF, surface, u_surface, mu_zz, each value followed by its SE), and CYCLE, their
// means over the cycle in one row (cycles: the whole cycles its errors come from; 0
// where the errors are not from blocks). Written atomically.
#pragma once

#include <string>

#include "cg/bulk.hpp"

namespace chutepost {

void write_bulk_csv(const std::string &phases_path, const std::string &cycle_path,
                    const BulkByPhase &b, int nphase);

} // namespace chutepost

// The profiles CSV: a header row of names, one row per (phase bin, depth bin), every
// field followed by its standard error (`NAME_se`). Units: SPEC.md 1 (docs/chutepost.md).
#pragma once

#include <string>

#include "cg/profile_fields.hpp"

namespace chutepost {

// Writes atomically the bins shown_bins(t, bins, zmax) keeps.
void write_profiles_csv(const std::string &path, const FieldTable &t, const DepthBins &bins,
                        double zmax);

} // namespace chutepost

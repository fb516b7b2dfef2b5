// The per-frame bulk series of `chutepost steady` (surface and mean velocity, bulk
// volume fraction, kinetic energy of every frame it has seen), kept beside a run so that
// its steadiness can still be judged once early dumps are gone: pruned, or not carried
// to another machine with the run's restart (workflow/pack_state.py). One CSV: a comment
// line with the settings the values depend on, a header, one row per frame by step.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace chutepost {

struct BulkRecord {
  double time = 0, u_surface = 0, u_mean = 0, bvf = 0, ke = 0;
};
using BulkSeries = std::map<std::int64_t, BulkRecord>; // by timestep

// The series in `path` (empty when the file does not exist). Throws InputError naming
// file and line for a malformed file, and for one written with other settings than
// `settings` (its values would not be comparable with those of the dumps).
BulkSeries read_bulk_series(const std::string &path, const std::string &settings);

// Writes the series atomically, values to full double precision.
void write_bulk_series(const std::string &path, const std::string &settings,
                       const BulkSeries &series);

} // namespace chutepost

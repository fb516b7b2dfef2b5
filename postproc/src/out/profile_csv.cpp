#include "out/profile_csv.hpp"

#include <cmath>

#include "out/atomic_file.hpp"
#include "out/csv_table.hpp"

namespace chutepost {

void write_profiles_csv(const std::string &path, const FieldTable &t, const DepthBins &bins,
                        double zmax) {
  const std::size_t shown = shown_bins(t, bins, zmax);
  AtomicFile file(path);
  std::ostream &o = file.stream();
  CsvTable table(o,
                 CsvTable::concat(
                     {"phase_bin", "phase", "z_lo", "z_mid", "z_hi", "frames", "blocks", "samples"},
                     CsvTable::expand(t.names, kWithBlocking)),
                 path);
  for (int p = 0; p < t.nphase; ++p) {
    for (std::size_t k = 0; k < shown; ++k) {
      const long kk = static_cast<long>(k);
      table << p << static_cast<double>(p) / t.nphase << bins.lo(kk)
            << 0.5 * (bins.lo(kk) + bins.hi(kk)) << bins.hi(kk) << t.frames[p] << t.blocks_used[p]
            << t.samples[p * t.nbins + k];
      for (std::size_t f = 0; f < t.nfields; ++f) {
        const std::size_t g = t.index(p, k, f);
        table << t.value[g] << t.se[g] << t.block_units[g] << t.block_count[g] << t.plateau[g];
      }
      table.end_row();
    }
  }
  file.commit();
}

} // namespace chutepost

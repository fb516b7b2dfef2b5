#include "out/bulk_csv.hpp"

#include "out/atomic_file.hpp"
#include "out/csv_table.hpp"

namespace chutepost {

void write_bulk_csv(const std::string &phases_path, const std::string &cycle_path,
                    const BulkByPhase &b, int nphase) {
  const std::vector<std::string> values = CsvTable::expand({"BNS", "BVF"}, kWithSe);
  const std::vector<std::string> rest = {"surface",  "u_surface", "u_surface_se", "mu_zz",
                                         "mu_zz_se", "u_mean",    "u_mean_se"};
  const std::vector<std::string> plateaus = {"BNS_plateau", "BVF_plateau", "u_surface_plateau",
                                             "mu_zz_plateau", "u_mean_plateau"};
  const std::vector<std::string> balance = {"A_over_B_plateau", "A_over_B_force_plateau",
                                            "C_over_D_plateau"};
  AtomicFile pf(phases_path);
  CsvTable pt(
      pf.stream(),
      CsvTable::concat(
          CsvTable::concat(CsvTable::concat({"phase_bin", "phase"}, values), rest),
          CsvTable::concat(CsvTable::expand({"A_over_B", "A_over_B_force", "C_over_D"}, kWithSe),
                           CsvTable::concat(plateaus, balance))),
      phases_path);
  for (const auto &r : b.phases) {
    pt << r.phase << static_cast<double>(r.phase) / nphase << r.bns << r.bns_se << r.bvf << r.bvf_se
       << r.surface << r.u_surface << r.u_surface_se << r.mu_zz << r.mu_zz_se << r.u_mean
       << r.u_mean_se << r.a_over_b << r.a_over_b_se << r.a_over_b_force << r.a_over_b_force_se
       << r.c_over_d << r.c_over_d_se;
    for (double flag : r.plateau) {
      pt << flag;
    }
    pt.end_row();
  }
  pf.commit();
  AtomicFile cf(cycle_path);
  CsvTable ct(
      cf.stream(),
      CsvTable::concat(CsvTable::concat(CsvTable::concat({"cycles"}, values), rest), plateaus),
      cycle_path);
  const BulkRow &r = b.cycle;
  ct << static_cast<double>(b.cycles) << r.bns << r.bns_se << r.bvf << r.bvf_se << r.surface
     << r.u_surface << r.u_surface_se << r.mu_zz << r.mu_zz_se << r.u_mean << r.u_mean_se;
  for (std::size_t i = 0; i < plateaus.size(); ++i) {
    ct << r.plateau[i];
  }
  ct.end_row();
  cf.commit();
}

} // namespace chutepost

// chutepost balance: momentum balance from a profiles CSV (SPEC.md 5); on request the
// bulk series from the CSV alone.
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/inputs.hpp"
#include "cg/balance.hpp"
#include "cg/bulk.hpp"
#include "io/errors.hpp"
#include "io/run_meta.hpp"
#include "out/atomic_file.hpp"
#include "out/bulk_csv.hpp"
#include "out/csv_table.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

struct BalanceOptions {
  std::string profiles, meta, output, bulk, bulk_cycle;
  std::optional<double> theta, density, freq, gravity;
};

int run_balance(const BalanceOptions &o) {
  ProfileTable table(o.profiles);
  const std::string meta_path = beside(o.meta, o.profiles, "meta.json");
  std::optional<RunMeta> meta;
  if (fs::exists(meta_path)) {
    meta = read_run_meta(meta_path);
  }
  BalanceSettings s;
  if (o.theta) {
    s.theta_deg = *o.theta;
  } else if (meta && meta->theta) {
    s.theta_deg = *meta->theta;
  } else {
    throw UsageError("the inclination is unknown: give --theta or --meta");
  }
  s.rho_p = o.density ? *o.density : meta ? meta->density : s.rho_p;
  s.gravity = o.gravity ? *o.gravity : 1.0;
  const double f = o.freq ? *o.freq : meta && meta->vibration ? meta->vibration->freq : 0.0;
  s.period = f > 0 ? 1.0 / f : 0.0;
  if (f > 0 && table.nphase() < 3) {
    std::cerr << "chutepost balance: warning: fewer than 3 phase bins: a_z is taken as 0\n";
  }
  if (o.freq && f > 0 && table.has("az")) {
    std::cerr << "chutepost balance: warning: " << o.profiles
              << " has the bed's acceleration (az, from the run's own vibration clock): --freq "
                 "is used only where az has no error\n";
  }
  const std::string out = beside(o.output, o.profiles, "balance.csv");
  AtomicFile file(out);
  auto &os = file.stream();
  CsvTable bal(os,
               CsvTable::concat({"phase_bin", "phase", "z_mid"},
                                CsvTable::expand({"a_z", "A", "B", "A_over_B", "C", "D", "C_over_D",
                                                  "a_z_force", "B_force", "A_over_B_force"},
                                                 kWithSe)),
               out);
  for (const auto &r : momentum_balance(table, s)) {
    bal << r.phase << static_cast<double>(r.phase) / table.nphase() << r.z_mid << r.a_z << r.a_z_se
        << r.A << r.A_se << r.B << r.B_se << r.A_over_B << r.A_over_B_se << r.C << r.C_se << r.D
        << r.D_se << r.C_over_D << r.C_over_D_se << r.a_z_force << r.a_z_force_se << r.B_force
        << r.B_force_se << r.A_over_B_force << r.A_over_B_force_se;
    bal.end_row();
  }
  file.commit();
  std::cerr << "chutepost balance: -> " << out << '\n';
  if (!o.bulk.empty()) {
    // a profiles CSV alone has no blocks: errors as bulk_from_table says
    const std::string cycle = beside(o.bulk_cycle, o.bulk, "bulk-cycle.csv");
    write_bulk_csv(o.bulk, cycle, bulk_from_table(table), table.nphase());
    std::cerr << "chutepost balance: -> " << o.bulk << ", " << cycle << '\n';
  }
  return kOk;
}

} // namespace

Action add_balance_command(CLI::App &app) {
  auto *cmd = app.add_subcommand("balance", "momentum balance A/B, C/D (docs/definitions.md)");
  auto o = std::make_shared<BalanceOptions>();
  cmd->add_option("profiles", o->profiles, "profiles CSV of chutepost profiles")->required();
  cmd->add_option("--meta", o->meta, "the run's meta.json (default: beside the CSV)");
  cmd->add_option("-o,--output", o->output,
                  "balance CSV (default: balance.csv beside the profiles)");
  cmd->add_option("--bulk", o->bulk,
                  "also the bulk series from the CSV alone, errors of the bins taken as moving "
                  "together, an upper bound (chutepost profiles writes them from its blocks)");
  cmd->add_option("--bulk-cycle", o->bulk_cycle,
                  "with --bulk, their cycle means (default: bulk-cycle.csv beside --bulk)");
  cmd->add_option("--theta", o->theta, "inclination, degrees (default: meta.json)");
  cmd->add_option("--density", o->density,
                  "particle density rho_p (default: meta.json, else 6/pi)");
  cmd->add_option("--gravity", o->gravity,
                  "magnitude of gravity in the profiles' units (default 1; 9.80665 for SI "
                  "profiles, chutepost profiles --units si)");
  cmd->add_option("--freq", o->freq, "vibration frequency, 1/t0 (default: meta.json; 0: none)");
  return [o] { return run_balance(*o); };
}

} // namespace chutepost

// chutepost profiles: phase-averaged depth profiles of one run (SPEC.md 3-4).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/frame_options.hpp"
#include "app/inputs.hpp"
#include "app/paired_frames.hpp"
#include "cg/bulk.hpp"
#include "cg/profile_fields.hpp"
#include "io/dump_series.hpp"
#include "io/errors.hpp"
#include "out/atomic_file.hpp"
#include "out/bulk_csv.hpp"
#include "out/profile_csv.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

// The bulk series' default names beside the profiles: bulk.csv and bulk-cycle.csv for
// profiles.csv, STEM.bulk.csv and STEM.bulk-cycle.csv for another STEM.csv (a second
// profile of a stage, another bin width, must not overwrite the stage's bulk series).
std::string bulk_name(const std::string &profiles, const std::string &name) {
  const std::string stem = fs::path(profiles).stem().string();
  return stem == "profiles" ? name : stem + "." + name;
}

struct ProfileOptions {
  InputOptions in;
  FrameOptions frame{1}; // NV blocking units of one frame
  std::string output, summary, bulk, bulk_cycle;
  double zmax = std::numeric_limits<double>::infinity();
};

int run_profiles(const ProfileOptions &o) {
  const ResolvedInputs r = resolve_inputs(o.in);
  const PhaseClock clock = o.frame.clock(r);
  const double from = o.frame.first_time();
  ProfileAccumulator acc(o.frame.settings(r), clock);
  std::vector<std::string> mass_warnings;
  bool masses_checked = false;
  PairingReport report = for_each_paired_frame(
      r, clock, from, "profiles",
      [&](const AtomFrame &af, const ContactFrame *cf, const ContactFrame *wf) {
        if (!af.has_velocity) {
          throw InputError(af.header.file, "profiles need velocities (vx vy vz)");
        }
        check_masses(af, r, mass_warnings, masses_checked);
        acc.add(af, cf, wf);
      });
  if (acc.frames() == 0) {
    throw InputError(r.atoms.front(), "no frame left to average (all before --from, or unpaired)");
  }

  std::vector<std::string> warnings = report.warnings;
  warnings.insert(warnings.end(), mass_warnings.begin(), mass_warnings.end());
  if (acc.contacts_unmatched() > 0) {
    warnings.push_back(std::to_string(acc.contacts_unmatched()) +
                       " contacts name atoms missing from their atom frame (ignored)");
  }
  if (acc.volume_below() > 1e-9 * acc.volume_total()) {
    warnings.push_back("a fraction " + std::to_string(acc.volume_below() / acc.volume_total()) +
                       " of the flow particles' volume lies below zmin and is in no bin");
  }
  for (const auto &w : warnings) {
    std::cerr << "chutepost profiles: warning: " << w << '\n';
  }

  const double rho_p = r.atom_options.density;
  const FieldTable table = compute_fields(acc, rho_p);
  const std::string out = o.in.output_path(o.output, "profiles.csv");
  write_profiles_csv(out, table, acc.settings().bins, o.zmax);
  const std::string bulk = beside(o.bulk, out, bulk_name(out, "bulk.csv"));
  const std::string bulk_cycle = beside(o.bulk_cycle, out, bulk_name(out, "bulk-cycle.csv"));
  write_bulk_csv(bulk, bulk_cycle,
                 bulk_by_phase(acc, table, shown_bins(table, acc.settings().bins, o.zmax), rho_p),
                 table.nphase);
  const std::string summary_path =
      !o.summary.empty() ? o.summary : (fs::path(out).replace_extension(".json")).string();
  nlohmann::json j;
  j["output"] = out;
  j["bulk"] = bulk;
  j["bulk_cycle"] = bulk_cycle;
  j["frames_used"] = acc.frames();
  j["frames_skipped_before_from"] = report.skipped_before_from;
  j["first_step"] = report.first_step;
  j["last_step"] = report.last_step;
  j["vibrated"] = clock.vibrated();
  j["nphase"] = clock.nphase();
  j["blocks"] = table.nblocks;
  j["block_length"] = acc.block_length();
  j["block_unit"] =
      clock.vibrated() ? "cycles" : "frames x " + std::to_string(o.frame.frames_per_block);
  j["frames_per_phase"] = table.frames;
  // blocking analysis: *_blk in the CSV counts blocks of block_length block_units
  std::size_t values = 0, flagged = 0;
  for (std::size_t g = 0; g < table.se.size(); ++g) {
    if (std::isfinite(table.se[g])) {
      ++values;
      flagged += table.plateau[g] == 0.0 ? 1 : 0;
    }
  }
  j["standard_errors"] = {
      {"method", "blocking analysis per value: SE(L) of blocks of L units, L = 1, 2, 4, ... "
                 "(at least 4 blocks), read where L^3 > 2 N (SE(L)/SE(1))^4 (Lee et al. 2011)"},
      {"columns", "F_se, F_blk (block length in units of block_length x block_unit), F_nblk "
                  "(blocks), F_plateau (0: no plateau within the series, SE a lower bound)"},
      {"values", values},
      {"without_plateau", flagged}};
  if (flagged > 0) {
    warnings.push_back(std::to_string(flagged) + " of " + std::to_string(values) +
                       " standard errors reached no plateau of the blocking analysis (the "
                       "series is short for its correlation time): *_plateau = 0");
    std::cerr << "chutepost profiles: warning: " << warnings.back() << '\n';
  }
  j["bins"] = {{"dz", o.frame.dz}, {"zmin", o.frame.zmin}, {"count", table.nbins}};
  j["base_top"] = acc.settings().base_top;
  j["base_motion"] = o.frame.base_motion;
  j["gravity"] = acc.settings().gravity;
  j["density"] = rho_p;
  j["units"] = r.units.to_json(rho_p);
  j["inputs"] = {{"atom_files", r.atoms.size()},
                 {"contact_files", r.contacts.size()},
                 {"wall_files", r.walls.size()},
                 {"meta", r.meta ? r.meta->path : ""}};
  j["volume_fraction_below_zmin"] = acc.volume_below() / acc.volume_total();
  j["contact_virial_total"] = acc.virial_total();
  j["warnings"] = warnings;
  AtomicFile sf(summary_path);
  sf.stream() << j.dump(2) << '\n';
  sf.commit();
  std::cerr << "chutepost profiles: " << acc.frames() << " frames, " << table.nblocks
            << " blocks -> " << out << ", " << bulk << ", " << bulk_cycle << '\n';
  return kOk;
}

} // namespace

Action add_profiles_command(CLI::App &app) {
  auto *cmd =
      app.add_subcommand("profiles", "phase-averaged depth profiles (docs/definitions.md) to CSV");
  auto o = std::make_shared<ProfileOptions>();
  o->in.add_to(*cmd);
  cmd->add_option("-o,--output", o->output,
                  "profiles CSV (default: RUN/profiles.csv or ./profiles.csv)");
  cmd->add_option("--summary", o->summary, "summary JSON (default: the CSV's name with .json)");
  cmd->add_option("--bulk", o->bulk,
                  "bulk series per phase bin: BNS, BVF, surface, u_surface, mu_zz, A/B (default: "
                  "bulk.csv beside profiles.csv, STEM.bulk.csv beside STEM.csv)");
  cmd->add_option(
      "--bulk-cycle", o->bulk_cycle,
      "their means over the cycle (default: bulk-cycle.csv, or STEM.bulk-cycle.csv, beside)");
  cmd->add_option("--zmax", o->zmax, "leave out bins starting at or above this depth, d");
  o->frame.add_to(*cmd);
  return [o] { return run_profiles(*o); };
}

} // namespace chutepost

// chutepost profiles: phase-averaged depth profiles of one run (SPEC.md 3-4).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/inputs.hpp"
#include "app/paired_frames.hpp"
#include "cg/profile_fields.hpp"
#include "io/dump_series.hpp"
#include "io/errors.hpp"
#include "out/atomic_file.hpp"
#include "out/profile_csv.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

struct ProfileOptions {
  InputOptions in;
  std::string output, summary;
  int nphase = 0; // 0: from meta.json (1 without vibration)
  double dz = 1.0, zmin = 0.0, zmax = std::numeric_limits<double>::infinity();
  double from = -std::numeric_limits<double>::infinity();
  std::optional<double> freq, dt, amplitude, theta, base_top, base_rest_z;
  std::int64_t start_step = 0;
  std::string base_motion = "auto";
  std::string from_steady; // steady.json of chutepost steady: --from its from_time
  std::vector<int> flow_types;
  std::int64_t frames_per_block = 1;
};

PhaseClock make_clock(const ProfileOptions &o, const ResolvedInputs &r) {
  const auto &vib = r.meta ? r.meta->vibration : std::nullopt;
  const double dt = o.dt ? *o.dt : r.meta && r.meta->dt > 0 ? r.meta->dt : 0.0;
  if (!(dt > 0)) {
    throw UsageError("the time step is unknown: give --dt or --meta");
  }
  const double freq = o.freq ? *o.freq : vib ? vib->freq : 0.0;
  if (freq <= 0) {
    return PhaseClock::none(dt, o.start_step);
  }
  const int nphase = o.nphase > 0 ? o.nphase : vib ? vib->nphase : 8;
  const std::int64_t start = vib && !o.freq ? vib->start_step : o.start_step;
  // exact integer phases when the period is a whole number of steps
  const double steps = 1.0 / (freq * dt);
  const auto period_steps = std::llround(steps);
  const bool whole = std::fabs(steps - static_cast<double>(period_steps)) < 1e-9 * steps;
  return PhaseClock(dt, freq, nphase, start, whole ? period_steps : 0);
}

ProfileSettings make_settings(const ProfileOptions &o, const ResolvedInputs &r) {
  ProfileSettings s;
  s.bins.dz = o.dz;
  s.bins.zmin = o.zmin;
  if (!(o.dz > 0)) {
    throw UsageError("--dz must be > 0");
  }
  const auto &vib = r.meta ? r.meta->vibration : std::nullopt;
  const double g = r.units.gravity;
  if (o.theta) {
    const double t = *o.theta * std::numbers::pi / 180.0;
    s.gravity = {g * std::sin(t), 0.0, -g * std::cos(t)};
  } else if (r.meta && r.meta->theta) {
    s.gravity = {g * r.meta->gravity[0], g * r.meta->gravity[1], g * r.meta->gravity[2]};
  } else {
    throw UsageError("the inclination is unknown: give --theta or --meta");
  }
  s.base_top = o.base_top ? *o.base_top : r.meta ? r.meta->base_top : 0.0;
  if (!o.base_top && !r.meta) {
    throw UsageError("the base height is unknown: give --base-top (z of depth 0) or --meta");
  }
  s.amplitude = o.amplitude ? *o.amplitude : vib ? vib->amplitude : 0.0;
  std::string motion = o.base_motion;
  if (motion == "auto") {
    motion = s.amplitude > 0 ? "analytic" : "none";
  }
  if (motion == "analytic") {
    s.motion = BaseMotion::Analytic;
  } else if (motion == "atoms") {
    s.motion = BaseMotion::Atoms;
    const auto rest = o.base_rest_z ? o.base_rest_z : r.meta ? r.meta->base_zmean : std::nullopt;
    if (!rest) {
      throw UsageError(
          "--base-motion atoms needs the base atoms' mean height at rest: --base-rest-z");
    }
    s.base_rest_z = *rest;
  } else if (motion == "none") {
    s.motion = BaseMotion::None;
  } else {
    throw UsageError("--base-motion must be auto, analytic, atoms or none, not '" + motion + "'");
  }
  if (!o.flow_types.empty()) {
    s.flow_types = o.flow_types;
  } else if (r.meta) {
    s.flow_types = {r.meta->flow_type};
  } else {
    throw UsageError("which atom types are flow particles? give --flow-types (or --meta)");
  }
  s.frames_per_block = o.frames_per_block;
  return s;
}

int run_profiles(const ProfileOptions &o) {
  const ResolvedInputs r = resolve_inputs(o.in);
  const PhaseClock clock = make_clock(o, r);
  double from = o.from;
  if (!o.from_steady.empty()) {
    std::ifstream in(o.from_steady);
    if (!in) {
      throw IoError(o.from_steady + ": cannot open");
    }
    nlohmann::json sj;
    try {
      sj = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error &e) {
      throw InputError(o.from_steady, std::string("not valid JSON: ") + e.what());
    }
    if (!sj.value("steady", false)) {
      throw InputError(o.from_steady,
                       "the run is not steady (chutepost steady): nothing to average");
    }
    from = std::max(from,
                    sj.at("from_first_time").get<double>()); // the first steady cycle's first frame
  }
  ProfileAccumulator acc(make_settings(o, r), clock);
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
  const std::string out = !o.output.empty() ? o.output
                          : !o.in.run_dir.empty()
                              ? (fs::path(o.in.run_dir) / "profiles.csv").string()
                              : "profiles.csv";
  write_profiles_csv(out, table, acc.settings().bins, o.zmax);
  const std::string summary_path =
      !o.summary.empty() ? o.summary : (fs::path(out).replace_extension(".json")).string();
  nlohmann::json j;
  j["output"] = out;
  j["frames_used"] = acc.frames();
  j["frames_skipped_before_from"] = report.skipped_before_from;
  j["first_step"] = report.first_step;
  j["last_step"] = report.last_step;
  j["vibrated"] = clock.vibrated();
  j["nphase"] = clock.nphase();
  j["blocks"] = table.nblocks;
  j["block_length"] = acc.block_length();
  j["block_unit"] = clock.vibrated() ? "cycles" : "frames x " + std::to_string(o.frames_per_block);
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
  j["bins"] = {{"dz", o.dz}, {"zmin", o.zmin}, {"count", table.nbins}};
  j["base_top"] = acc.settings().base_top;
  j["base_motion"] = o.base_motion;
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
            << " blocks -> " << out << '\n';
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
  cmd->add_option("--nphase", o->nphase, "phase bins (default: the run's; 1 without vibration)");
  cmd->add_option("--dz", o->dz, "depth bin thickness, d")->capture_default_str();
  cmd->add_option("--zmin", o->zmin, "depth of the lowest bin's floor, d")->capture_default_str();
  cmd->add_option("--zmax", o->zmax, "leave out bins starting at or above this depth, d");
  cmd->add_option("--from", o->from,
                  "skip frames before this time (t0, since the vibration start)");
  cmd->add_option("--from-steady", o->from_steady,
                  "steady.json of chutepost steady: skip the frames before the steady start");
  cmd->add_option("--freq", o->freq,
                  "vibration frequency, 1/t0 (foreign dumps; default: meta.json)");
  cmd->add_option("--dt", o->dt, "time step, t0 (default: meta.json)");
  cmd->add_option("--start-step", o->start_step, "step of the vibration start t_v (with --freq)");
  cmd->add_option("--amplitude", o->amplitude,
                  "base displacement amplitude A, d (default: meta.json)");
  cmd->add_option("--theta", o->theta, "inclination, degrees (default: meta.json)");
  cmd->add_option("--base-top", o->base_top,
                  "z of depth 0 with the base at rest (default: meta.json)");
  cmd->add_option("--base-motion", o->base_motion,
                  "auto (analytic when vibrated), analytic (A sin 2 pi phi), atoms (mean z of "
                  "base atoms), none")
      ->capture_default_str();
  cmd->add_option("--base-rest-z", o->base_rest_z,
                  "mean z of the base atoms at rest (--base-motion atoms)");
  add_list_option(*cmd, "--flow-types", o->flow_types,
                  "atom types of flow particles (default: meta.json)");
  cmd->add_option("--frames-per-block", o->frames_per_block,
                  "frames per blocking unit without vibration (the blocking analysis groups units)")
      ->capture_default_str()
      ->check(whole_number_at_least_one());
  return [o] { return run_profiles(*o); };
}

} // namespace chutepost

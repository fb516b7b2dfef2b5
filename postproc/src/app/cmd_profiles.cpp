// chutepost profiles: phase-averaged depth profiles of one run (SPEC.md 3-4).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/inputs.hpp"
#include "cg/profile_fields.hpp"
#include "io/dump_series.hpp"
#include "io/errors.hpp"
#include "io/prefetch.hpp"
#include "out/atomic_file.hpp"
#include "out/profile_csv.hpp"
#include "out/progress.hpp"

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
  std::vector<int> flow_types;
  std::int64_t frames_per_block = 10;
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
  if (o.theta) {
    const double t = *o.theta * std::numbers::pi / 180.0;
    s.gravity = {std::sin(t), 0.0, -std::cos(t)};
  } else if (r.meta && r.meta->theta) {
    s.gravity = r.meta->gravity;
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
  if (o.frames_per_block < 1) {
    throw UsageError("--frames-per-block must be >= 1");
  }
  return s;
}

std::string summarize_steps(const std::vector<std::int64_t> &steps) {
  std::string s;
  for (std::size_t k = 0; k < steps.size() && k < 10; ++k) {
    s += (k ? " " : "") + std::to_string(steps[k]);
  }
  return steps.size() > 10 ? s + " ..." : s;
}

int run_profiles(const ProfileOptions &o) {
  const ResolvedInputs r = resolve_inputs(o.in);
  const PhaseClock clock = make_clock(o, r);
  ProfileAccumulator acc(make_settings(o, r), clock);
  AtomSeries atoms = atom_series(r.atoms, r.atom_options);
  std::optional<ContactSeries> contacts, walls;
  if (!r.contacts.empty()) {
    contacts.emplace(contact_series(r.contacts, r.pair_layout));
  }
  if (!r.walls.empty()) {
    walls.emplace(contact_series(r.walls, r.wall_layout));
  }
  std::uint64_t total_bytes = 0;
  for (const auto *list : {&r.atoms, &r.contacts, &r.walls}) {
    for (const auto &f : *list) {
      std::error_code ec;
      total_bytes += fs::file_size(f, ec);
    }
  }
  Progress progress("profiles", total_bytes, r.atoms.size() + r.contacts.size() + r.walls.size());
  // Atom and contact dumps are parsed on two worker threads, ahead of the accumulation.
  using AtomReader = Prefetcher<AtomFrame, AtomSeries>;
  using ContactReader = Prefetcher<ContactFrame, ContactSeries>;
  AtomReader atom_reader(atoms);
  std::optional<ContactReader> contact_reader, wall_reader;
  if (contacts) {
    contact_reader.emplace(*contacts);
  }
  if (walls) {
    wall_reader.emplace(*walls);
  }
  const ContactFrame *cf = contact_reader ? contact_reader->next() : nullptr;
  const ContactFrame *wf = wall_reader ? wall_reader->next() : nullptr;
  std::vector<std::int64_t> no_contacts, no_walls, unpaired_contacts, unpaired_walls;
  std::uint64_t skipped_early = 0;
  std::int64_t first_step = 0, last_step = 0;
  // Frames of a contact series before `step` have no atom frame; true when the series
  // has the frame of `step`.
  auto partner = [](std::optional<ContactReader> &reader, const ContactFrame *&f, std::int64_t step,
                    std::vector<std::int64_t> &unpaired) {
    while (f != nullptr && f->header.step < step) {
      unpaired.push_back(f->header.step);
      f = reader->next();
    }
    return f != nullptr && f->header.step == step;
  };
  while (const AtomFrame *af = atom_reader.next()) {
    const std::int64_t step = af->header.step;
    const bool c_ok = contact_reader && partner(contact_reader, cf, step, unpaired_contacts);
    const bool w_ok = wall_reader && partner(wall_reader, wf, step, unpaired_walls);
    if (clock.time(step) < o.from) {
      ++skipped_early;
    } else if (contact_reader && !c_ok) {
      no_contacts.push_back(step);
    } else if (wall_reader && !w_ok) {
      no_walls.push_back(step);
    } else {
      if (!af->has_velocity) {
        throw InputError(af->header.file, "profiles need velocities (vx vy vz)");
      }
      if (acc.frames() == 0) {
        first_step = step;
      }
      last_step = step;
      acc.add(*af, c_ok ? cf : nullptr, w_ok ? wf : nullptr);
    }
    if (c_ok) { // consumed: move on
      cf = contact_reader->next();
    }
    if (w_ok) {
      wf = wall_reader->next();
    }
    progress.update(atom_reader.bytes_done() + (contact_reader ? contact_reader->bytes_done() : 0) +
                        (wall_reader ? wall_reader->bytes_done() : 0),
                    atom_reader.files_done() + (contact_reader ? contact_reader->files_done() : 0),
                    acc.frames());
  }
  for (; cf != nullptr; cf = contact_reader->next()) {
    unpaired_contacts.push_back(cf->header.step);
  }
  for (; wf != nullptr; wf = wall_reader->next()) {
    unpaired_walls.push_back(wf->header.step);
  }
  progress.finish();
  if (acc.frames() == 0) {
    throw InputError(r.atoms.front(), "no frame left to average (all before --from, or unpaired)");
  }

  std::vector<std::string> warnings = atoms.warnings();
  for (const auto *s : {&contacts, &walls}) {
    if (*s) {
      warnings.insert(warnings.end(), (*s)->warnings().begin(), (*s)->warnings().end());
    }
  }
  auto report = [&](const std::vector<std::int64_t> &steps, const std::string &what) {
    if (!steps.empty()) {
      warnings.push_back(std::to_string(steps.size()) + " " + what + ": steps " +
                         summarize_steps(steps));
    }
  };
  report(no_contacts, "atom frames without a contact frame were skipped");
  report(no_walls, "atom frames without a wall contact frame were skipped");
  report(unpaired_contacts, "contact frames without an atom frame were ignored");
  report(unpaired_walls, "wall contact frames without an atom frame were ignored");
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
  j["frames_skipped_before_from"] = skipped_early;
  j["first_step"] = first_step;
  j["last_step"] = last_step;
  j["vibrated"] = clock.vibrated();
  j["nphase"] = clock.nphase();
  j["blocks"] = table.nblocks;
  j["block_length"] = acc.block_length();
  j["block_unit"] = clock.vibrated() ? "cycles" : "frames x " + std::to_string(o.frames_per_block);
  j["frames_per_phase"] = table.frames;
  j["bins"] = {{"dz", o.dz}, {"zmin", o.zmin}, {"count", table.nbins}};
  j["base_top"] = acc.settings().base_top;
  j["base_motion"] = o.base_motion;
  j["gravity"] = acc.settings().gravity;
  j["density"] = rho_p;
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
  auto *cmd = app.add_subcommand("profiles", "phase-averaged depth profiles (SPEC.md 3-4) to CSV");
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
  cmd->add_option("--flow-types", o->flow_types,
                  "atom types of flow particles (default: meta.json)")
      ->delimiter(',');
  cmd->add_option("--frames-per-block", o->frames_per_block,
                  "frames per error block without vibration")
      ->capture_default_str();
  return [o] { return run_profiles(*o); };
}

} // namespace chutepost

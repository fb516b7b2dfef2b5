#include "app/frame_options.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "io/errors.hpp"

namespace chutepost {

void FrameOptions::add_to(CLI::App &cmd) {
  cmd.add_option("--nphase", nphase, "phase bins (default: the run's; 1 without vibration)");
  cmd.add_option("--dz", dz, "depth bin thickness, d")->capture_default_str();
  cmd.add_option("--zmin", zmin, "depth of the lowest bin's floor, d")->capture_default_str();
  cmd.add_option("--from", from, "skip frames before this time (t0, since the vibration start)");
  cmd.add_option("--from-steady", from_steady,
                 "steady.json of chutepost steady: skip the frames before the steady start");
  cmd.add_option("--freq", freq, "vibration frequency, 1/t0 (foreign dumps; default: meta.json)");
  cmd.add_option("--dt", dt, "time step, t0 (default: meta.json)");
  cmd.add_option("--start-step", start_step, "step of the vibration start t_v (with --freq)");
  cmd.add_option("--amplitude", amplitude, "base displacement amplitude A, d (default: meta.json)");
  cmd.add_option("--theta", theta, "inclination, degrees (default: meta.json)");
  cmd.add_option("--base-top", base_top, "z of depth 0 with the base at rest (default: meta.json)");
  cmd.add_option("--base-motion", base_motion,
                 "auto (analytic when vibrated), analytic (A sin 2 pi phi), atoms (mean z of "
                 "base atoms), none")
      ->capture_default_str();
  cmd.add_option("--base-rest-z", base_rest_z,
                 "mean z of the base atoms at rest (--base-motion atoms)");
  add_list_option(cmd, "--flow-types", flow_types,
                  "atom types of flow particles (default: meta.json)");
  cmd.add_option("--frames-per-block", frames_per_block,
                 "frames per block without vibration (profiles: per blocking unit)")
      ->capture_default_str()
      ->check(whole_number_at_least_one());
}

double FrameOptions::first_time() const {
  if (from_steady.empty()) {
    return from;
  }
  std::ifstream in(from_steady);
  if (!in) {
    throw IoError(from_steady + ": cannot open");
  }
  nlohmann::json sj;
  try {
    sj = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error &e) {
    throw InputError(from_steady, std::string("not valid JSON: ") + e.what());
  }
  if (!sj.value("steady", false)) {
    throw InputError(from_steady, "the run is not steady (chutepost steady): nothing to average");
  }
  if (!sj.contains("from_first_time") || !sj["from_first_time"].is_number()) {
    throw InputError(from_steady, "expected a number from_first_time (chutepost steady's output)");
  }
  // the first steady cycle's first frame
  return std::max(from, sj["from_first_time"].get<double>());
}

PhaseClock FrameOptions::clock(const ResolvedInputs &r) const {
  const FrameOptions &o = *this;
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

ProfileSettings FrameOptions::settings(const ResolvedInputs &r) const {
  const FrameOptions &o = *this;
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

} // namespace chutepost

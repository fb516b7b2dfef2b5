// chutepost steady: is the run in a (dynamic) steady state, and from which cycle?
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/inputs.hpp"
#include "app/paired_frames.hpp"
#include "cg/steady.hpp"
#include "io/bulk_series.hpp"
#include "io/errors.hpp"
#include "out/atomic_file.hpp"
#include "out/csv_table.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

struct SteadyOptions {
  InputOptions in;
  std::string output;
  SteadyCriteria criteria;
  std::int64_t frames_per_block = 10;
  double block_time = 0;   // t0; > 0: blocks of this duration (whole cycles when vibrated)
  double min_time = 0;     // t0; a window shorter than this is never steady
  std::string bulk_series; // per-frame series kept beside the run (frames whose dumps are gone)
};

// Block of a frame: whole cycles (vibrated) or frames (NV) grouped into blocks of
// block_time t0 when it is given, else one cycle or frames_per_block frames.
std::int64_t block_key(const SteadyOptions &o, const PhaseClock &clock, double freq,
                       std::int64_t step, std::uint64_t frame, double t_first) {
  if (clock.vibrated()) {
    const auto per_block =
        o.block_time > 0 ? std::max<std::int64_t>(1, std::llround(o.block_time * freq)) : 1;
    const std::int64_t c = clock.cycle(step);
    return (c >= 0 ? c : c - per_block + 1) / per_block;
  }
  if (o.block_time > 0) {
    return static_cast<std::int64_t>(
        std::floor((clock.time(step) - t_first) / o.block_time + 1e-9));
  }
  return static_cast<std::int64_t>(frame) / o.frames_per_block;
}

// Fewest blocks in a window: min_window, and enough blocks (at their median spacing)
// to span min_time.
std::size_t window_blocks(const SteadyOptions &o, const std::vector<double> &times) {
  std::size_t need = o.criteria.min_window;
  if (o.min_time > 0 && times.size() >= 2) {
    std::vector<double> gaps;
    for (std::size_t k = 1; k < times.size(); ++k) {
      gaps.push_back(times[k] - times[k - 1]);
    }
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2),
                     gaps.end());
    const double spacing = gaps[gaps.size() / 2];
    if (spacing > 0) {
      need = std::max(need, static_cast<std::size_t>(std::ceil(o.min_time / spacing - 1e-9)));
    }
  }
  return need;
}

// What a frame's bulk values depend on besides the frame: a kept series written under
// other settings is refused rather than mixed with new values. kBulkDefinition counts
// the versions of frame_bulk's definitions: raise it when they change.
constexpr int kBulkDefinition = 1;
std::string bulk_settings(const RunMeta &m, const PhaseClock &clock, const ProfileSettings &ps) {
  std::ostringstream k;
  k << std::setprecision(17) << "bulk=" << kBulkDefinition << " dt=" << m.dt
    << " freq=" << (m.vibration ? m.vibration->freq : 0.0) << " nphase=" << clock.nphase()
    << " base_top=" << ps.base_top << " amplitude=" << ps.amplitude
    << " base_motion=" << static_cast<int>(ps.motion) << " flow_types=";
  for (std::size_t i = 0; i < ps.flow_types.size(); ++i) {
    k << (i ? "/" : "") << ps.flow_types[i];
  }
  return k.str();
}

int run_steady(const SteadyOptions &o) {
  InputOptions in = o.in;
  in.no_contacts = true; // bulk series need atoms only
  // a kept series may hold every frame (a resumed run that has not dumped yet)
  in.atoms_optional = !o.bulk_series.empty();
  const ResolvedInputs r = resolve_inputs(in);
  if (!r.meta) {
    throw UsageError("steady needs the run's meta.json (--run or --meta)");
  }
  const RunMeta &m = *r.meta;
  const PhaseClock clock = run_clock(m);
  const ProfileSettings ps = run_profile_settings(m);
  const std::string key = bulk_settings(m, clock, ps);
  BulkSeries frames = o.bulk_series.empty() ? BulkSeries{} : read_bulk_series(o.bulk_series, key);
  // a frame's dump, where it still exists, is the data: it replaces a kept value
  std::optional<double> first_dumped;
  auto add_dumped = [&](const AtomFrame &af, const ContactFrame *, const ContactFrame *) {
    const double t = clock.time(af.header.step);
    first_dumped = first_dumped ? std::min(*first_dumped, t) : t;
    const FrameBulk b = frame_bulk(af, ps, depth_origin(ps, clock, af));
    frames[af.header.step] = {t, b.u_surface, b.u_mean, b.bvf, b.ke};
  };
  if (!r.atoms.empty()) {
    for_each_paired_frame(r, clock, -std::numeric_limits<double>::infinity(), "steady", add_dumped);
  }
  if (!o.bulk_series.empty()) {
    write_bulk_series(o.bulk_series, key, frames);
  }
  // per cycle (or block of frames): sums of the frame values and the time
  // n, sum t, u_surface, u_mean, bvf, ke, first t
  std::map<std::int64_t, std::array<double, 7>> blocks;
  std::uint64_t frame = 0;
  const double freq = m.vibration ? m.vibration->freq : 0.0;
  const double t_first = frames.empty() ? 0.0 : frames.begin()->second.time;
  for (const auto &[step, f] : frames) {
    const std::int64_t block = block_key(o, clock, freq, step, frame++, t_first);
    auto [it, fresh] = blocks.try_emplace(block);
    auto &s = it->second;
    if (fresh) {
      s[6] = f.time;
    }
    s[0] += 1;
    s[1] += f.time;
    s[2] += f.u_surface;
    s[3] += f.u_mean;
    s[4] += f.bvf;
    s[5] += f.ke;
  }
  if (blocks.empty()) {
    throw InputError(r.atoms.empty() ? o.bulk_series : r.atoms.front(), "no frames");
  }
  const char *names[4] = {"u_surface", "u_mean", "bvf", "ke"};
  std::vector<Series> series(4);
  std::vector<std::int64_t> keys;
  std::vector<double> times, first_times;
  for (int q = 0; q < 4; ++q) {
    series[static_cast<std::size_t>(q)].name = names[q];
  }
  // the equivalence test's tolerances: an energy changes twice as much as the velocities
  // it is quadratic in; the volume fraction at most 0.5 % of its mean (0.003 in phi, half
  // the 24 degree bed's dilation under vibration: a 19 degree tolerance of 10 % would be
  // no test of it); velocities and energy of a bed at rest (the NV flow check's static
  // bounds, u_x in sqrt(g d), KE in m g d) have no drift to be relative to
  series[0].at_rest = series[1].at_rest = kStaticVelocity;
  series[3].at_rest = kStaticEnergy;
  series[3].tol_factor = 2.0;
  series[2].max_rel_tol = 0.005;
  // incomplete cycles (the run's last frame opens a new one) would bias the series
  double most = 0;
  for (const auto &[key, s] : blocks) {
    most = std::max(most, s[0]);
  }
  for (const auto &[key, s] : blocks) {
    if (s[0] < 0.5 * most) {
      continue;
    }
    keys.push_back(key);
    times.push_back(s[1] / s[0]);
    first_times.push_back(s[6]);
    for (int q = 0; q < 4; ++q) {
      series[static_cast<std::size_t>(q)].values.push_back(s[static_cast<std::size_t>(q) + 2] /
                                                           s[0]);
    }
  }
  SteadyCriteria criteria = o.criteria;
  criteria.min_window = window_blocks(o, times);
  const SteadyResult res = detect_steady(series, criteria);
  const std::string out = o.in.output_path(o.output, "steady.csv");
  {
    AtomicFile f(out);
    CsvTable table(
        f.stream(),
        {clock.vibrated() ? "cycle" : "block", "time", "u_surface", "u_mean", "bvf", "ke"}, out);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      table << keys[k] << times[k];
      for (const auto &s : series) {
        table << s.values[k];
      }
      table.end_row();
    }
    f.commit();
  }
  nlohmann::json j;
  j["steady"] = res.steady;
  j["unit"] = o.block_time > 0   ? "block of " + std::to_string(o.block_time) + " t0"
              : clock.vibrated() ? "cycle"
                                 : "block of " + std::to_string(o.frames_per_block) + " frames";
  j["block_time"] = o.block_time;
  j["min_time"] = o.min_time;
  j["window_time"] = res.steady && !times.empty() ? times.back() - times[res.from] : 0.0;
  j["from_index"] = res.from;
  j["from_unit"] = keys.empty() ? 0 : keys[res.from];
  j["from_time"] = times.empty() ? 0.0 : times[res.from];
  j["from_first_time"] = first_times.empty() ? 0.0 : first_times[res.from];
  j["units_total"] = keys.size();
  // profiles can start no earlier than the first frame still dumped
  j["first_dumped_time"] = first_dumped ? *first_dumped : std::numeric_limits<double>::quiet_NaN();
  j["frames"] = frames.size();
  j["criteria"] = {
      {"t_max", o.criteria.t_max},
      {"min_window", criteria.min_window},
      {"min_fraction", o.criteria.min_fraction},
      {"rel_tol", o.criteria.rel_tol},
      {"test",
       o.criteria.rel_tol > 0
           ? "equivalence: each series at rest (every block's velocity below 1e-3, ke "
             "below 1e-5) or its least-squares change over the window and that change's standard "
             "error (widened for the blocks' lag-1 autocorrelation) both within the "
             "tolerance (rel_tol of the mean, twice that for ke, at most 0.005 for bvf)"
           : "significance: the least-squares slope over the window within t_max "
             "standard errors, every series"}};
  const bool equivalence = o.criteria.rel_tol > 0;
  for (std::size_t q = 0; q < series.size(); ++q) {
    const auto &t = res.tests[q];
    j["tests"][series[q].name] = {
        {"slope", t.slope},
        {"slope_se", t.slope_se},
        {"t", t.t},
        {"scatter", t.scatter},
        {"drift_over_scatter", t.drift},
        {"relative_drift", t.relative_drift},
        {"relative_drift_se", t.relative_drift_se},
        {"se_inflation", t.se_inflation},
        {"tolerance", equivalence ? nlohmann::json(t.tolerance) : nullptr},
        {"resolved", equivalence ? nlohmann::json(t.resolved) : nullptr},
        {"at_rest", equivalence ? nlohmann::json(t.at_rest) : nullptr},
        {"steady", t.steady}};
  }
  AtomicFile jf(fs::path(out).replace_extension(".json").string());
  jf.stream() << j.dump(2) << '\n';
  jf.commit();
  std::cerr << "chutepost steady: " << (res.steady ? "steady" : "NOT steady") << " (" << keys.size()
            << " " << j["unit"].get<std::string>() << "s; "
            << (res.steady ? "from " : "tested over the last ")
            << (res.steady ? std::to_string(keys[res.from])
                           : std::to_string(keys.size() - res.from))
            << ") -> " << out << '\n';
  return kOk;
}

} // namespace

Action add_steady_command(CLI::App &app) {
  auto *cmd = app.add_subcommand("steady", "steady-state detection from per-cycle bulk series");
  auto o = std::make_shared<SteadyOptions>();
  o->in.add_to(*cmd);
  cmd->add_option("-o,--output", o->output,
                  "series CSV (default: RUN/steady.csv; summary .json beside it)");
  cmd->add_option("--t-max", o->criteria.t_max, "trend test threshold, standard errors")
      ->capture_default_str();
  cmd->add_option("--min-window", o->criteria.min_window, "fewest cycles in a steady window")
      ->capture_default_str();
  cmd->add_option("--min-fraction", o->criteria.min_fraction,
                  "least fraction of the series in the window")
      ->capture_default_str();
  cmd->add_option("--rel-tol", o->criteria.rel_tol,
                  "equivalence test: steady when each series is at rest, or its change over the "
                  "window and that change's standard error are both below this fraction of its "
                  "mean (twice that for ke, at most 0.005 for bvf; 0: significance test, "
                  "--t-max)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--frames-per-block", o->frames_per_block, "frames per block without vibration")
      ->capture_default_str()
      ->check(whole_number_at_least_one());
  cmd->add_option("--block-time", o->block_time,
                  "blocks of this many t0 (whole cycles when vibrated) instead of cycles or "
                  "--frames-per-block frames (0: off)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--min-time", o->min_time,
                  "a window shorter than this many t0 is never steady (0: --min-window alone)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--bulk-series", o->bulk_series,
                  "per-frame bulk series kept beside the run: read (frames whose dumps are gone "
                  "still count), completed from the dumps and written back");
  return [o] { return run_steady(*o); };
}

} // namespace chutepost

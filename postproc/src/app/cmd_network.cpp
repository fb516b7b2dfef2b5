// chutepost network: force-network statistics per phase and depth (SPEC.md 6).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <set>

#include "app/commands.hpp"
#include "app/frame_options.hpp"
#include "app/inputs.hpp"
#include "app/paired_frames.hpp"
#include "cg/network.hpp"
#include "io/errors.hpp"
#include "out/atomic_file.hpp"
#include "out/csv_table.hpp"
#include "out/network_segments.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

struct NetworkOptions {
  InputOptions in;
  FrameOptions frame{10};
  std::string output;
  std::optional<double> mu;
};

// The pictures' frames (one per phase, NetworkAccumulator::representative_steps) are
// known only once every frame has been seen: a second pass keeps their contacts rather
// than every frame's in memory.
void keep_pictures(const ResolvedInputs &r, const PhaseClock &clock, double from,
                   NetworkAccumulator &acc) {
  const std::vector<std::int64_t> steps = acc.representative_steps();
  const std::set<std::int64_t> wanted(steps.begin(), steps.end());
  for_each_paired_frame(r, clock, from, "network pictures",
                        [&](const AtomFrame &af, const ContactFrame *cf, const ContactFrame *wf) {
                          if (wanted.count(af.header.step) > 0) {
                            acc.keep_picture(af, cf, wf);
                          }
                        });
}

int run_network(const NetworkOptions &o) {
  const ResolvedInputs r = resolve_inputs(o.in);
  if (r.contacts.empty() && r.walls.empty()) {
    throw UsageError(
        "network statistics need contact dumps (--contacts, or --run with dumps/contacts.*)");
  }
  const PhaseClock clock = o.frame.clock(r);
  NetworkSettings s;
  s.profile = o.frame.settings(r);
  if (o.mu) {
    s.mu = *o.mu;
  } else if (r.meta && r.meta->mu) {
    s.mu = *r.meta->mu;
  } else {
    throw UsageError("the friction coefficient is unknown (no meta.json with derived.mu): give "
                     "--mu for the sliding fraction");
  }
  NetworkAccumulator acc(s, clock);
  const double from = o.frame.first_time(); // both passes skip the same frames
  const PairingReport report =
      for_each_paired_frame(r, clock, from, "network",
                            [&](const AtomFrame &af, const ContactFrame *cf,
                                const ContactFrame *wf) { acc.add(af, cf, wf); });
  for (const auto &w : report.warnings) {
    std::cerr << "chutepost network: warning: " << w << '\n';
  }
  if (report.used == 0) {
    throw InputError(
        r.atoms.front(),
        "no frame with contacts to analyse (all before --from / the steady start, or unpaired)");
  }
  keep_pictures(r, clock, from, acc);
  const std::string out = o.in.output_path(o.output, "network.csv");
  const fs::path base = fs::path(out).replace_extension("");
  const int np = acc.nphase();
  {
    AtomicFile f(out);
    auto &os = f.stream();
    const auto &names = FrameNetwork::names();
    CsvTable table(os,
                   CsvTable::concat({"phase_bin", "phase", "frames", "blocks"},
                                    CsvTable::expand({names.begin(), names.end()}, kWithBlocking)),
                   out);
    const auto summary = acc.summary();
    for (int p = 0; p < np; ++p) {
      const auto &ph = summary[static_cast<std::size_t>(p)];
      table << p << static_cast<double>(p) / np << ph.frames << ph.blocks;
      for (std::size_t k = 0; k < FrameNetwork::kCount; ++k) {
        table << ph.mean[k] << ph.se[k] << ph.block_len[k] << ph.block_count[k] << ph.plateau[k];
      }
      table.end_row();
    }
    f.commit();
  }
  {
    AtomicFile f(base.string() + "_depth.csv");
    auto &os = f.stream();
    CsvTable table(os,
                   {"phase_bin", "phase", "z_lo", "z_mid", "z_hi", "contacts_per_frame", "mean_fn",
                    "strong_fraction", "coordination"},
                   f.path());
    for (int p = 0; p < np; ++p) {
      const auto &rows = acc.depth()[static_cast<std::size_t>(p)];
      const double frames = acc.phase_frames(p);
      for (std::size_t k = 0; k < rows.size(); ++k) {
        const auto &d = rows[k];
        const double lo = s.profile.bins.lo(static_cast<long>(k)),
                     hi = s.profile.bins.hi(static_cast<long>(k));
        const double nan = std::numeric_limits<double>::quiet_NaN();
        table << p << static_cast<double>(p) / np << lo << 0.5 * (lo + hi) << hi
              << (frames > 0 ? d.contacts / frames : nan)
              << (d.contacts > 0 ? d.fn_sum / d.contacts : nan)
              << (d.contacts > 0 ? d.strong / d.contacts : nan)
              << (d.particles > 0 ? d.particle_contacts / d.particles : nan);
        table.end_row();
      }
    }
    f.commit();
  }
  {
    AtomicFile f(base.string() + "_hist.csv");
    auto &os = f.stream();
    CsvTable table(os, {"phase_bin", "phase", "x_lo", "x_mid", "x_hi", "pdf"}, f.path());
    const double ratio = std::log(s.hist_max / s.hist_min) / s.hist_bins;
    for (int p = 0; p < np; ++p) {
      const auto &h = acc.histogram()[static_cast<std::size_t>(p)];
      double total = 0;
      for (const double c : h) {
        total += c;
      }
      for (int b = 0; b < s.hist_bins; ++b) {
        const double lo = s.hist_min * std::exp(ratio * b), hi = lo * std::exp(ratio);
        // probability density of x = f_n / <f_n>
        table << p << static_cast<double>(p) / np << lo << std::sqrt(lo * hi) << hi
              << (total > 0 ? h[static_cast<std::size_t>(b)] / total / (hi - lo) : 0.0);
        table.end_row();
      }
    }
    f.commit();
  }
  {
    AtomicFile f(base.string() + "_segments.csv");
    auto &os = f.stream();
    // the frame's step beside its segments: the frame drawn can be found in the dumps
    CsvTable table(os, {"phase_bin", "phase", "step", "x1", "z1", "x2", "z2", "fn"}, f.path());
    for (int p = 0; p < np; ++p) {
      const auto &pic = acc.pictures()[static_cast<std::size_t>(p)];
      for (const auto &g : network_segments(pic.contacts, pic.z0, pic.box)) {
        table << p << static_cast<double>(p) / np << pic.step << g[0] << g[1] << g[2] << g[3]
              << g[4];
        table.end_row();
      }
    }
    f.commit();
  }
  std::cerr << "chutepost network: " << report.used << " frames -> " << out << ", " << base.string()
            << "_depth.csv, " << base.string() << "_hist.csv\n";
  return kOk;
}

} // namespace

Action add_network_command(CLI::App &app) {
  auto *cmd = app.add_subcommand(
      "network", "force-network statistics per phase and depth (docs/definitions.md)");
  auto o = std::make_shared<NetworkOptions>();
  o->in.add_to(*cmd);
  cmd->add_option("-o,--output", o->output,
                  "network CSV (default: RUN/network.csv); also *_depth.csv, *_hist.csv");
  o->frame.add_to(*cmd);
  cmd->add_option(
      "--mu", o->mu,
      "friction coefficient for the sliding fraction (default: meta.json's derived.mu)");
  return [o] { return run_network(*o); };
}

} // namespace chutepost

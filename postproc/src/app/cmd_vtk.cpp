// chutepost vtk: particles, force networks and profiles as VTK XML files for ParaView.
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"
#include "app/inputs.hpp"
#include "app/paired_frames.hpp"
#include "io/errors.hpp"
#include "out/vtk_writer.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

struct VtkOptions {
  InputOptions in;
  std::string outdir, profiles;
  std::int64_t every = 1, max_frames = 1000;
};

int run_vtk(const VtkOptions &o) {
  const ResolvedInputs r = resolve_inputs(o.in);
  if (o.every < 1 || o.max_frames < 1) {
    throw UsageError("--every and --max-frames must be >= 1");
  }
  const fs::path out = o.in.output_path(o.outdir, "vtk");
  fs::create_directories(out);
  const double dt = r.meta && r.meta->dt > 0 ? r.meta->dt : 1.0;
  const PhaseClock clock = PhaseClock::none(dt);
  std::vector<std::pair<double, std::string>> particles, network;
  std::int64_t seen = 0;
  const PairingReport report = for_each_paired_frame(
      r, clock, -1e300, "vtk",
      [&](const AtomFrame &af, const ContactFrame *cf, const ContactFrame *wf) {
        if (seen++ % o.every != 0 || static_cast<std::int64_t>(particles.size()) >= o.max_frames) {
          return;
        }
        const std::string step = std::to_string(af.header.step);
        std::vector<int> count(af.size(), 0);
        NetworkLines lines;
        for (const ContactFrame *c : {cf, wf}) {
          if (c != nullptr) {
            std::vector<int> more;
            NetworkLines l = network_lines(af, *c, &more);
            for (std::size_t i = 0; i < count.size(); ++i) {
              count[i] += more[i];
            }
            lines.a.insert(lines.a.end(), l.a.begin(), l.a.end());
            lines.b.insert(lines.b.end(), l.b.begin(), l.b.end());
            lines.fn.insert(lines.fn.end(), l.fn.begin(), l.fn.end());
            lines.ft.insert(lines.ft.end(), l.ft.begin(), l.ft.end());
          }
        }
        write_particles_vtp((out / ("particles_" + step + ".vtp")).string(), af, count);
        particles.emplace_back(clock.time(af.header.step), "particles_" + step + ".vtp");
        if (cf != nullptr || wf != nullptr) {
          write_network_vtp((out / ("network_" + step + ".vtp")).string(), lines);
          network.emplace_back(clock.time(af.header.step), "network_" + step + ".vtp");
        }
      });
  for (const auto &w : report.warnings) {
    std::cerr << "chutepost vtk: warning: " << w << '\n';
  }
  write_pvd((out / "particles.pvd").string(), particles);
  if (!network.empty()) {
    write_pvd((out / "network.pvd").string(), network);
  }
  std::string prof = o.profiles;
  if (prof.empty() && !o.in.run_dir.empty() &&
      fs::exists(fs::path(o.in.run_dir) / "profiles.csv")) {
    prof = (fs::path(o.in.run_dir) / "profiles.csv").string();
  }
  if (!prof.empty()) {
    const ProfileTable t(prof);
    std::vector<std::pair<double, std::string>> phases;
    for (int p = 0; p < t.nphase(); ++p) {
      const std::string name = "profiles_phase" + std::to_string(p) + ".vtr";
      write_profiles_vtr((out / name).string(), t, p);
      phases.emplace_back(static_cast<double>(p) / t.nphase(), name);
    }
    write_pvd((out / "profiles.pvd").string(), phases);
  }
  std::cerr << "chutepost vtk: " << particles.size() << " frames -> " << out.string()
            << "/ (particles.pvd" << (network.empty() ? "" : ", network.pvd")
            << (prof.empty() ? "" : ", profiles.pvd") << ")\n";
  return kOk;
}

} // namespace

Action add_vtk_command(CLI::App &app) {
  auto *cmd =
      app.add_subcommand("vtk", "particles, force networks and profiles as VTK files for ParaView");
  auto o = std::make_shared<VtkOptions>();
  o->in.add_to(*cmd);
  cmd->add_option("-o,--outdir", o->outdir, "output folder (default: RUN/vtk or ./vtk)");
  cmd->add_option("--every", o->every, "write every N-th frame")->capture_default_str();
  cmd->add_option("--max-frames", o->max_frames, "at most this many frames")->capture_default_str();
  cmd->add_option("--profiles", o->profiles,
                  "profiles CSV to write as grids (default: RUN/profiles.csv)");
  return [o] { return run_vtk(*o); };
}

} // namespace chutepost

// chutepost flowcurve: flow-curve data, master curves and the phi_c fit (SPEC.md 7).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/inputs.hpp"
#include "cg/flowcurve.hpp"
#include "io/errors.hpp"
#include "io/run_meta.hpp"
#include "out/atomic_file.hpp"
#include "out/csv_table.hpp"

namespace fs = std::filesystem;

namespace chutepost {
namespace {

struct FlowOptions {
  std::string profiles, meta, output;
  std::vector<std::string> calibrate; // steady runs the inertial fit pools
  MasterCurve master;
  bool fit = false, fit_inertial = false, constants_given = false;
  std::optional<double> kn, density;
};

// kn and rho_p of a profiles table: its run's meta.json (beside it unless given), then
// the options, which override.
FlowSettings flow_settings(const std::string &profiles, const std::string &meta,
                           const FlowOptions &o) {
  const std::string meta_path = beside(meta, profiles, "meta.json");
  FlowSettings s;
  if (fs::exists(meta_path)) {
    const RunMeta m = read_run_meta(meta_path);
    s.rho_p = m.density;
    s.kn = m.kn > 0 ? m.kn : s.kn;
  }
  if (o.kn) {
    s.kn = *o.kn;
  }
  if (o.density) {
    s.rho_p = *o.density;
  }
  return s;
}

// phi = phi_c - b I over the usable bins of the calibration runs (default: the input).
InertialFit calibrate_inertial(const FlowOptions &o, const std::vector<FlowPoint> &own) {
  std::vector<FlowPoint> pool;
  for (const auto &path : o.calibrate) {
    const auto pts = flow_points(ProfileTable(path), flow_settings(path, "", o));
    pool.insert(pool.end(), pts.begin(), pts.end());
  }
  const auto &pts = o.calibrate.empty() ? own : pool;
  const std::string what = o.calibrate.empty() ? o.profiles : "the --calibrate runs";
  InertialFit fi;
  try {
    fi = fit_inertial(pts);
  } catch (const std::runtime_error &e) {
    throw InputError(what, e.what());
  }
  std::cerr << "chutepost flowcurve: inertial branch phi = phi_c - b I over " << fi.n
            << " bins: phi_c = " << fi.phi_c << " +/- " << fi.phi_c_se << ", b = " << fi.b
            << " +/- " << fi.b_se << " (R^2 " << fi.r2 << ")\n";
  if (!(fi.b_se < 0.5 * std::fabs(fi.b))) {
    // one steady chute flow has nearly one I at every depth (mu(I) = tan theta): the
    // line needs steady runs at several angles
    std::cerr << "chutepost flowcurve: warning: b is not determined by " << what
              << " (its standard error exceeds half its value): pool steady runs at several "
                 "angles with --calibrate\n";
  }
  return fi;
}

int run_flowcurve(const FlowOptions &o) {
  const ProfileTable t(o.profiles);
  const FlowSettings s = flow_settings(o.profiles, o.meta, o);
  const std::vector<FlowPoint> pts = flow_points(t, s);
  MasterCurve m = o.master;
  nlohmann::json j;
  j["convention"] = "P^ = P d / kn, g^ = gammadot sqrt(rho_p d^3 / kn) (rho_p = particle density; "
                    "the alternative sqrt(m / kn) differs by sqrt(6/pi))";
  j["kn"] = s.kn;
  j["rho_p"] = s.rho_p;
  j["master"] = {{"phi_c", m.phi_c},
                 {"a_QS", m.a_qs},
                 {"a_int", m.a_int},
                 {"b", m.b},
                 {"constants_source", o.constants_given
                                          ? "user options"
                                          : std::string("defaults: measured for the study's "
                                                        "contacts in simple shear (make "
                                                        "master-curve, ") +
                                                measured::kMasterCurveSource + ")"}};
  if (o.fit_inertial) {
    const InertialFit fi = calibrate_inertial(o, pts);
    j["inertial_fit"] = {
        {"phi_c", fi.phi_c},
        {"phi_c_se", fi.phi_c_se},
        {"b", fi.b},
        {"b_se", fi.b_se},
        {"r2", fi.r2},
        {"bins", fi.n},
        {"runs", o.calibrate.empty() ? std::vector<std::string>{o.profiles} : o.calibrate}};
    m.phi_c = fi.phi_c;
    m.b = fi.b;
  }
  if (o.fit) {
    const double phi_c = fit_phi_c(pts, m);
    MasterCurve at = m;
    at.phi_c = phi_c;
    const double best = collapse_misfit(pts, at);
    at.phi_c = phi_c - 0.005;
    const double minus = collapse_misfit(pts, at);
    at.phi_c = phi_c + 0.005;
    const double plus = collapse_misfit(pts, at);
    j["fit"] = {{"phi_c", phi_c},
                {"misfit", best},
                {"misfit_minus_0.005", minus},
                {"misfit_plus_0.005", plus}};
    std::cerr << "chutepost flowcurve: best collapse at phi_c = " << phi_c << " (log misfit "
              << best << "; at -0.005: " << minus << ", +0.005: " << plus << ")\n";
    m.phi_c = phi_c;
  }
  j["phi_c_used"] = m.phi_c;
  j["b_used"] = m.b;
  j["misfit"] = collapse_misfit(pts, m);
  const InertialMisfit im = inertial_branch_misfit(pts, m);
  j["inertial_branch"] = {{"rms_log_misfit", im.rms},
                          {"points_below_phi_c", im.below},
                          {"usable_points", im.usable},
                          {"test", "log(P* / b^2 g*^2) over the usable points below phi_c"}};
  std::size_t usable = 0;
  for (const auto &p : pts) {
    usable += p.flag.empty();
  }
  j["points"] = pts.size();
  j["usable_points"] = usable;

  const std::string out = beside(o.output, o.profiles, "flowcurve.csv");
  {
    AtomicFile f(out);
    auto &os = f.stream();
    CsvTable table(os,
                   {"phase_bin", "phase", "z_mid", "phi", "P", "gammadot", "I", "P_hat", "g_hat",
                    "P_star", "g_star", "branch", "flag"},
                   out);
    for (const auto &p : pts) {
      double Ps = 0, gs = 0;
      scale(p, m.phi_c, Ps, gs);
      table << p.phase << static_cast<double>(p.phase) / t.nphase() << p.z_mid << p.phi << p.P
            << p.gammadot << p.I << p.P_hat << p.g_hat << Ps << gs
            << (p.phi < m.phi_c ? "below" : "above") << p.flag;
      table.end_row();
    }
    f.commit();
  }
  const fs::path base = fs::path(out).replace_extension("");
  {
    AtomicFile f(base.string() + "_master.csv");
    CsvTable master(f.stream(), {"g_star", "P_star_below", "P_star_above"}, f.path());
    for (int k = 0; k <= 160; ++k) {
      const double g = std::pow(10.0, -8.0 + 0.0625 * k);
      master << g << m.below(g) << m.above(g);
      master.end_row();
    }
    f.commit();
  }
  AtomicFile jf(base.string() + ".json");
  jf.stream() << j.dump(2) << '\n';
  jf.commit();
  std::cerr << "chutepost flowcurve: " << usable << " of " << pts.size() << " bins usable -> "
            << out << '\n';
  return kOk;
}

} // namespace

Action add_flowcurve_command(CLI::App &app) {
  auto *cmd = app.add_subcommand("flowcurve",
                                 "flow-curve data, master curves, phi_c fit (docs/definitions.md)");
  auto o = std::make_shared<FlowOptions>();
  cmd->add_option("profiles", o->profiles, "profiles CSV of chutepost profiles")->required();
  cmd->add_option("--meta", o->meta, "the run's meta.json (default: beside the CSV)");
  cmd->add_option("-o,--output", o->output,
                  "flow-curve CSV (default: flowcurve.csv beside the profiles)");
  cmd->add_option("--phi-c", o->master.phi_c, "critical volume fraction")->capture_default_str();
  cmd->add_option("--a-qs", o->master.a_qs, "quasi-static plateau a_QS")->capture_default_str();
  cmd->add_option("--a-int", o->master.a_int, "intermediate coefficient a_int")
      ->capture_default_str();
  cmd->add_option("--b", o->master.b, "inertial coefficient b")->capture_default_str();
  auto *fit =
      cmd->add_flag("--fit-phi-c", o->fit, "fit phi_c by best collapse (and report +/-0.005)");
  auto *inertial = cmd->add_flag("--fit-inertial", o->fit_inertial,
                                 "calibrate phi_c and b on steady inertial flow: "
                                 "phi = phi_c - b I");
  inertial->excludes(fit);
  add_list_option(*cmd, "--calibrate", o->calibrate,
                  "profiles CSVs of steady runs (several angles) for --fit-inertial "
                  "(default: the input)")
      ->check(CLI::ExistingFile)
      ->needs(inertial);
  cmd->add_option("--kn", o->kn, "normal stiffness (default: meta.json, else 2e5)");
  cmd->add_option("--density", o->density,
                  "particle density rho_p (default: meta.json, else 6/pi)");
  return [o, cmd] {
    for (const char *name : {"--phi-c", "--a-qs", "--a-int", "--b"}) {
      o->constants_given = o->constants_given || cmd->count(name) > 0;
    }
    return run_flowcurve(*o);
  };
}

} // namespace chutepost

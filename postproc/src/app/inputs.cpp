#include "app/inputs.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include "io/dump_series.hpp"
#include "io/errors.hpp"

namespace fs = std::filesystem;

namespace chutepost {

void InputOptions::add_to(CLI::App &cmd) {
  cmd.add_option("dumps", atoms, "atom dump files or globs (text, .gz or .bin), any order");
  cmd.add_option("--run", run_dir, "run stage directory of the pipeline (meta.json, dumps/)");
  cmd.add_option("--meta", meta_file, "the run's meta.json (default: RUN/meta.json)");
  add_list_option(cmd, "--contacts", contacts,
                  "contact (pair/gran/local) dump files or quoted globs");
  add_list_option(cmd, "--walls", walls,
                  "wall contact (wall/gran/local) dump files or quoted globs");
  cmd.add_flag("--no-contacts", no_contacts, "ignore contact dumps even where present");
  add_list_option(cmd, "--columns", columns,
                  "column names of binary atom dumps (default: meta.json)");
  add_list_option(cmd, "--contact-keywords", contact_keywords,
                  "keywords of the compute pair/gran/local that wrote the contact dumps "
                  "(default: meta.json, else the decks': pos,id,force,force_normal,"
                  "force_tangential,delta,contactPoint)");
  cmd.add_option("--radius", radius, "particle radius when the dump has no radius/diameter column");
  cmd.add_option("--density", density,
                 "particle density for masses when the dump has no mass "
                 "column (default: meta.json, else 6/pi in lj units; none in si)");
  cmd.add_option("--units", units,
                 "unit system of the dumps: lj (d, m, t0; g = 1; stresses in m g / d^2) or si "
                 "(m, kg, s; g = 9.80665 m/s^2; stresses in Pa)")
      ->capture_default_str()
      ->check(CLI::IsMember({"lj", "si"}));
  cmd.add_option("--gravity", gravity,
                 "magnitude of gravity in the dumps' units (default: 1 in lj, 9.80665 in si)");
}

PhaseClock run_clock(const RunMeta &m) {
  const auto &vib = m.vibration;
  return vib ? PhaseClock(vib->dt, vib->freq, vib->nphase, vib->start_step, vib->period_steps)
             : PhaseClock::none(m.dt);
}

ProfileSettings run_profile_settings(const RunMeta &m) {
  const auto &vib = m.vibration;
  ProfileSettings s;
  s.base_top = m.base_top;
  s.motion = vib && vib->amplitude > 0 ? BaseMotion::Analytic : BaseMotion::None;
  s.amplitude = vib ? vib->amplitude : 0.0;
  s.flow_types = {m.flow_type};
  return s;
}

std::string InputOptions::output_path(const std::string &given, const std::string &name) const {
  return !given.empty() ? given : !run_dir.empty() ? (fs::path(run_dir) / name).string() : name;
}

std::string beside(const std::string &given, const std::string &file, const std::string &name) {
  return !given.empty() ? given : (fs::path(file).parent_path() / name).string();
}

ResolvedInputs resolve_inputs(const InputOptions &opt) {
  ResolvedInputs r;
  std::string meta_path = opt.meta_file;
  if (meta_path.empty() && !opt.run_dir.empty()) {
    meta_path = (fs::path(opt.run_dir) / "meta.json").string();
  }
  if (!meta_path.empty()) {
    r.meta = read_run_meta(meta_path);
    if (r.meta->running) {
      std::cerr << "chutepost: note: " << meta_path
                << " says the stage has not finished (running, interrupted or failed): reading the "
                   "frames dumped so far\n";
    }
  }
  auto glob_in_run = [&](const char *pattern) -> std::vector<std::string> {
    const fs::path dumps = fs::path(opt.run_dir) / "dumps";
    std::error_code ec;
    bool any = false;
    for (const auto &e : fs::directory_iterator(dumps, ec)) {
      if (e.path().filename().string().rfind(pattern, 0) == 0) {
        any = true;
        break;
      }
    }
    if (!any) {
      return {};
    }
    return expand_inputs({(dumps / (std::string(pattern) + "*")).string()});
  };
  r.atoms = expand_inputs(opt.atoms);
  r.contacts = expand_inputs(opt.contacts);
  r.walls = expand_inputs(opt.walls);
  if (!opt.run_dir.empty()) {
    if (r.atoms.empty()) {
      r.atoms = glob_in_run("atoms.");
    }
    if (r.contacts.empty()) {
      r.contacts = glob_in_run("contacts.");
    }
    if (r.walls.empty()) {
      r.walls = glob_in_run("wallcontacts.");
    }
  }
  if (opt.no_contacts) {
    r.contacts.clear();
    r.walls.clear();
  }
  if (r.atoms.empty() && !opt.atoms_optional) {
    throw UsageError("no atom dumps: give dump files, or --run DIR with DIR/dumps/atoms.*");
  }
  r.atom_options.binary_columns = !opt.columns.empty() ? opt.columns
                                  : r.meta             ? r.meta->atom_columns
                                                       : std::vector<std::string>{};
  r.atom_options.radius = opt.radius;
  const bool si = opt.units == "si";
  r.units.system = opt.units;
  r.units.gravity = opt.gravity ? *opt.gravity : si ? 9.80665 : 1.0;
  if (si) {
    r.units.stress = "Pa";
    r.units.length = "m";
    r.units.time = "s";
  }
  if (opt.density) {
    r.atom_options.density = *opt.density;
    r.units.density_source = "--density";
  } else if (r.meta) {
    r.atom_options.density = r.meta->density;
    r.units.density_source = "meta.json";
  } else {
    // no density in SI: a dump without masses must say what its particles are made of
    r.atom_options.density = si ? std::numeric_limits<double>::quiet_NaN() : r.atom_options.density;
    r.units.density_source = si ? "none" : "default 6/pi (lj units, m = 1 for d = 1)";
  }
  std::vector<std::string> keywords = opt.contact_keywords;
  if (keywords.empty()) {
    keywords = r.meta && !r.meta->contact_keywords.empty() ? r.meta->contact_keywords
                                                           : default_pair_keywords();
  }
  r.pair_layout = contact_layout(keywords, false);
  r.wall_layout = contact_layout(r.meta && !r.meta->wall_contact_keywords.empty()
                                     ? r.meta->wall_contact_keywords
                                     : default_wall_keywords(),
                                 true);
  return r;
}

CLI::Validator whole_number_at_least_one() {
  return CLI::Validator(
      [](std::string &text) -> std::string {
        std::size_t used = 0;
        long long value = 0;
        try {
          value = std::stoll(text, &used);
        } catch (const std::exception &) {
          used = 0;
        }
        if (used != text.size() || value < 1) {
          return "expected a whole number >= 1, found '" + text + "'";
        }
        return "";
      },
      "INT>=1");
}

nlohmann::json Units::to_json(double density) const {
  return {{"system", system},   {"gravity", gravity},
          {"density", density}, {"density_source", density_source},
          {"stress", stress},   {"length", length},
          {"time", time}};
}

void check_masses(const AtomFrame &af, const ResolvedInputs &r, std::vector<std::string> &warnings,
                  bool &checked) {
  if (checked || af.has_mass) {
    return;
  }
  checked = true;
  if (std::isnan(r.atom_options.density)) {
    throw UsageError("the atom dumps have no mass column and --units si has no default density: "
                     "give --density (kg/m^3)");
  }
  if (r.units.density_source.rfind("default", 0) == 0) {
    warnings.push_back("the atom dumps have no mass column: masses from the " +
                       r.units.density_source + " density; give --density if that is not it");
  }
}

} // namespace chutepost

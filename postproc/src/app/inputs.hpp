// Where a command's inputs come from: a run directory of the project's pipeline
// (meta.json + dumps/), or dump files given one by one with the run's parameters as
// options (foreign dumps).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cg/phase.hpp"
#include "cg/profile_sums.hpp"
#include "io/atom_dump.hpp"
#include "io/contact_dump.hpp"
#include "io/run_meta.hpp"

namespace chutepost {

// The unit system of the dumps: what gravity and masses are in, and what the outputs are
// then in (written into every summary JSON).
struct Units {
  std::string system = "lj";
  double gravity = 1.0;       // magnitude of g in the dumps' units
  std::string density_source; // --density, meta.json, or the default of the system
  std::string stress = "m g / d^2", length = "d", time = "t0 = sqrt(d / g)";
  nlohmann::json to_json(double density) const;
};

struct InputOptions {
  std::string run_dir, meta_file;
  std::vector<std::string> atoms, contacts, walls;
  std::vector<std::string> columns, contact_keywords;
  std::optional<double> radius, density, gravity;
  std::string units = "lj"; // lj (d, m, t0; g = 1) or si (m, kg, s; g = 9.80665)
  bool no_contacts = false;
  bool atoms_optional = false; // the caller has the frames' values from elsewhere

  void add_to(CLI::App &cmd);
  // Where an output goes: the path given, else NAME in the run folder (--run), else NAME
  // in the current folder.
  std::string output_path(const std::string &given, const std::string &name) const;
};

// A file that belongs beside another (a table's meta.json, its balance.csv): the path
// given, else NAME in the folder of `file`.
std::string beside(const std::string &given, const std::string &file, const std::string &name);

struct ResolvedInputs {
  std::optional<RunMeta> meta;
  std::vector<std::string> atoms, contacts, walls;
  AtomReadOptions atom_options;
  ContactLayout pair_layout, wall_layout;
  Units units;
};

// The phase clock of a run of the pipeline, as its meta.json describes it.
PhaseClock run_clock(const RunMeta &m);

// Depth frame and flow types of a run as its meta.json describes them: base height,
// base motion (analytic when vibrated), amplitude, flow particle type.
ProfileSettings run_profile_settings(const RunMeta &m);

// Once per run, at the first frame without a mass column: a UsageError when no density is
// known (si), a warning (into warnings; the caller prints them) when a default density is used.
void check_masses(const AtomFrame &af, const ResolvedInputs &r, std::vector<std::string> &warnings,
                  bool &checked);

// Throws UsageError when nothing or something inconsistent was given.
ResolvedInputs resolve_inputs(const InputOptions &opt);

// A list option: one value per use, comma-separated or repeated (`--flow-types 1,2` or
// `--flow-types 1 --flow-types 2`); file lists also take a quoted glob
// (`--contacts 'dumps/contacts.*.txt'`). Never more than one token, so that a list
// option cannot swallow the positional dump files after it.
template <class T>
CLI::Option *add_list_option(CLI::App &cmd, const std::string &name, std::vector<T> &values,
                             const std::string &help) {
  return cmd.add_option(name, values, help + " (one value per use: comma-separated or repeated)")
      ->delimiter(',')
      ->allow_extra_args(false);
}

// A whole number >= 1 (frames per block and other counts); the message names the rule.
CLI::Validator whole_number_at_least_one();

} // namespace chutepost

// Where a command's inputs come from: a run directory of the project's pipeline
// (meta.json + dumps/), or dump files given one by one with the run's parameters as
// options (foreign dumps).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cg/phase.hpp"
#include "cg/profile_sums.hpp"
#include "io/atom_dump.hpp"
#include "io/contact_dump.hpp"
#include "io/run_meta.hpp"

namespace chutepost {

struct InputOptions {
  std::string run_dir, meta_file;
  std::vector<std::string> atoms, contacts, walls;
  std::vector<std::string> columns, contact_keywords;
  std::optional<double> radius, density;
  bool no_contacts = false;

  void add_to(CLI::App &cmd);
};

struct ResolvedInputs {
  std::optional<RunMeta> meta;
  std::vector<std::string> atoms, contacts, walls;
  AtomReadOptions atom_options;
  ContactLayout pair_layout, wall_layout;
};

// The phase clock of a run of the pipeline, as its meta.json describes it.
PhaseClock run_clock(const RunMeta &m);

// Depth frame and flow types of a run as its meta.json describes them: base height,
// base motion (analytic when vibrated), amplitude, flow particle type.
ProfileSettings run_profile_settings(const RunMeta &m);

// Throws UsageError when nothing or something inconsistent was given.
ResolvedInputs resolve_inputs(const InputOptions &opt);

// A whole number >= 1 (frames per block and other counts); the message names the rule.
CLI::Validator whole_number_at_least_one();

} // namespace chutepost

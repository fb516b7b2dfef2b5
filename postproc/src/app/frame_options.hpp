// The options that place frames in phase and depth, registered once for every
// subcommand that bins frames (profiles, network): time step and vibration (the phase
// clock), inclination, the depth origin and how the base moves, depth bins, flow types,
// frames per block and the first time used (--from, or the steady start of
// --from-steady). Each falls back on the run's meta.json, so a foreign dump (a flat wall,
// walls all round, no meta.json) gives them on the command line.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/inputs.hpp"
#include "cg/phase.hpp"
#include "cg/profile_sums.hpp"

namespace chutepost {

struct FrameOptions {
  explicit FrameOptions(std::int64_t frames_per_block_default)
      : frames_per_block(frames_per_block_default) {}

  int nphase = 0; // 0: from meta.json (1 without vibration)
  double dz = 1.0, zmin = 0.0;
  double from = -std::numeric_limits<double>::infinity();
  std::optional<double> freq, dt, amplitude, theta, base_top, base_rest_z;
  std::int64_t start_step = 0;
  std::string from_steady; // steady.json of chutepost steady: frames before its start skipped
  std::string base_motion = "auto";
  std::vector<int> flow_types;
  std::int64_t frames_per_block;

  void add_to(CLI::App &cmd);
  // Throw UsageError naming the option when neither it nor meta.json says.
  PhaseClock clock(const ResolvedInputs &r) const;
  ProfileSettings settings(const ResolvedInputs &r) const;
  // The first time used, t0: --from, or the steady start of --from-steady if later.
  double first_time() const;
};

} // namespace chutepost

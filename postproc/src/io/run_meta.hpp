// The run metadata that workflow/stage.py writes (meta.json), so that users need not
// repeat parameters: time step, vibration, gravity, base height, types, dump layouts.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace chutepost {

struct Vibration {
  double freq = 0.0, amplitude = 0.0, dt = 0.0, Gamma = 0.0;
  std::int64_t phase_steps = 0, period_steps = 0, start_step = 0;
  int nphase = 1;
};

struct RunMeta {
  std::string path, stage, mode;
  bool running = false; // status "running": the stage's frames so far, not its whole run
  double dt = 0.0;
  std::optional<Vibration> vibration;
  std::optional<double> theta;
  std::array<double, 3> gravity{0, 0, -1};
  double base_top = 4.0;
  std::optional<double> base_zmean; // mean height of the base spheres at rest
  int flow_type = 2, base_type = 1;
  double density = 1.909859317102744;
  double kn = 0.0;          // 0: not recorded
  std::optional<double> mu; // friction coefficient the deck used (derived.mu)
  std::vector<std::string> atom_columns, contact_keywords, wall_contact_keywords;
};

// Throws InputError naming the file and the key that is missing or malformed.
RunMeta read_run_meta(const std::string &path);

} // namespace chutepost

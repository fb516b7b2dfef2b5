// The subcommands of chutepost. Each registers its options on a CLI11 app and returns
// an action to run after parsing.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace chutepost {

using Action = std::function<int()>;

Action add_info_command(CLI::App &app);
Action add_profiles_command(CLI::App &app);
Action add_balance_command(CLI::App &app);
Action add_network_command(CLI::App &app);
Action add_vtk_command(CLI::App &app);
Action add_flowcurve_command(CLI::App &app);
Action add_steady_command(CLI::App &app);

} // namespace chutepost

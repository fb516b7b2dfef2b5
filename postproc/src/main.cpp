// chutepost: post-processor of vibrated-chute dumps (see README and SPEC.md).
#include <CLI/CLI.hpp>

#include <iostream>

#include "version.hpp"

int main(int argc, char **argv) {
  CLI::App app{"chutepost: phase-averaged profiles of vibrated chute flows"};
  app.set_version_flag("--version", std::string(chutepost::version()));
  app.require_subcommand(0, 1);
  CLI11_PARSE(app, argc, argv);
  if (app.get_subcommands().empty()) {
    std::cout << app.help();
  }
  return 0;
}

// chutepost: post-processor of vibrated-chute dumps (README, docs/chutepost.md, SPEC.md).
// Results go to files, messages to stderr; exit codes: 0 ok, 2 usage, 3 bad data, 4 I/O.
#include <CLI/CLI.hpp>

#include <iostream>

#include "app/commands.hpp"
#include "io/errors.hpp"
#include "version.hpp"

int main(int argc, char **argv) {
  using namespace chutepost;
  CLI::App app{"chutepost: phase-averaged profiles of vibrated chute flows"};
  app.set_version_flag("--version", std::string(version()));
  app.require_subcommand(1);
  const Action info = add_info_command(app);
  const Action profiles = add_profiles_command(app);
  const Action balance = add_balance_command(app);
  const Action network = add_network_command(app);
  const Action vtk = add_vtk_command(app);
  const Action flowcurve = add_flowcurve_command(app);
  const Action steady = add_steady_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion &e) {
    return app.exit(e);
  } catch (const CLI::ParseError &e) {
    app.exit(e);
    std::cerr << "(list options take one value per use, comma-separated or repeated: "
                 "--flow-types 1,2; file lists a quoted glob: --contacts 'dumps/contacts.*.txt')\n";
    return kUsage;
  }
  const std::string name = app.get_subcommands().front()->get_name();
  try {
    if (name == "info") {
      return info();
    }
    if (name == "balance") {
      return balance();
    }
    if (name == "network") {
      return network();
    }
    if (name == "vtk") {
      return vtk();
    }
    if (name == "flowcurve") {
      return flowcurve();
    }
    if (name == "steady") {
      return steady();
    }
    return profiles();
  } catch (const UsageError &e) {
    std::cerr << "chutepost " << name << ": error: " << e.what() << '\n';
    return kUsage;
  } catch (const InputError &e) {
    std::cerr << "chutepost " << name << ": bad input: " << e.what() << '\n';
    return kBadData;
  } catch (const IoError &e) {
    std::cerr << "chutepost " << name << ": " << e.what() << '\n';
    return kIoError;
  } catch (const std::exception &e) {
    std::cerr << "chutepost " << name << ": internal error: " << e.what() << '\n';
    return kBadData;
  }
}

// The `basin` command line: thin wiring of the library stages. Exit codes: 0 success, 1 bad input, 2 bad
// usage.
#include <algorithm>
#include <iostream>
#include <new>

#include "basin/error.hpp"
#include "cli.hpp"

#ifndef BASIN_VERSION
#define BASIN_VERSION "0.0.0"
#endif

int main(int argc, char** argv) {
  using namespace basin::cli;
  CLI::App app{
      "basin: segmentation-aware mesh decimation (watershed segmentation, then reduction that keeps "
      "region boundaries)"};
  app.set_version_flag("--version", std::string("basin ") + BASIN_VERSION);
  app.require_subcommand(1);
  std::function<int()> run;
  auto commands = command_registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& c : commands) c.second(app, &run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A first word that is no command (a typo: `basin decimat`) is what CLI11 calls a missing subcommand.
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        names += (names.empty() ? "" : ", ") + sub->get_name();
      }
      std::cerr << "basin: '" << argv[1] << "' is not a command (" << names << "; see basin --help)\n";
      return kExitUsage;
    }
    std::cerr << "basin: " << e.what() << " (see basin --help)\n";
    return kExitUsage;
  }
  try {
    return run ? run() : kExitUsage;
  } catch (const UsageError& e) {
    std::cerr << "basin: " << e.what() << "\n";
    return kExitUsage;
  } catch (const basin::OptionError& e) {
    std::cerr << "basin: " << e.what() << "\n";
    return kExitUsage;
  } catch (const basin::Error& e) {
    std::cerr << "basin: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const basin::InvariantError& e) {
    std::cerr << "basin: internal error (a bug in basin; please report it with the input): " << e.what()
              << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "basin: out of memory\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "basin: " << e.what() << "\n";
    return kExitBadInput;
  }
}

// arplace: the command-line front end (DESIGN.md §6). Exit codes: 0 success, 2 invalid input or
// usage (one line on stderr naming file, field and problem), 3 unreadable or incompatible model,
// 1 internal error.
#include "commands.hpp"

#include "arplace/error.hpp"

#include <iostream>
#include <map>
#include <string>

int main(int argc, char** argv) {
  CLI::App app{"arplace: Action-Related Places, where a mobile manipulator should stand to grasp"};
  app.require_subcommand(1);
  std::map<CLI::App*, arplace::cli::Runner> runners;
  auto add = [&](arplace::cli::Runner (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    arplace::cli::Runner runner = adder(app);
    runners[app.get_subcommands({}).at(before)] = std::move(runner);
  };
  add(arplace::cli::addQueryCommand);
  add(arplace::cli::addBenchCommand);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "arplace: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    for (CLI::App* sub : app.get_subcommands())
      if (runners.count(sub)) return runners[sub]();
    return 2;
  } catch (const arplace::ModelError& e) {
    std::cerr << "arplace: " << e.what() << '\n';
    return 3;
  } catch (const arplace::InvalidInput& e) {
    std::cerr << "arplace: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "arplace: internal error: " << e.what() << '\n';
    return 1;
  }
}

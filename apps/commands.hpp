#pragma once
// Subcommands of the `arplace` program. Each cmd_*.cpp registers itself with a static
// CommandRegistration; main() adds them in name order and runs the chosen one.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace arplace::cli {

/// Runs the parsed subcommand; returns the exit code.
using Runner = std::function<int()>;
/// Adds one subcommand to the app and returns its runner.
using Adder = std::function<Runner(CLI::App&)>;

struct CommandEntry {
  std::string name;
  Adder add;
};

/// All registered subcommands.
std::vector<CommandEntry>& commandRegistry();

/// `static CommandRegistration reg{"query", addQueryCommand};` in a cmd_*.cpp file.
struct CommandRegistration {
  CommandRegistration(std::string name, Adder add) { commandRegistry().push_back({std::move(name), std::move(add)}); }
};

}  // namespace arplace::cli

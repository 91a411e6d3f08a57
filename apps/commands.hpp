#pragma once
// Subcommands of the `arplace` program. Each cmd_*.cpp registers itself with a static
// CommandRegistration; main() adds them in name order and runs the chosen one.
#include "arplace/base/parallel.hpp"
#include "arplace/io/atomic_file.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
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

/// The most worker threads any --jobs accepts: arplace::kMaxJobs (base/parallel.hpp).

/// One output option of a command and the value it was given ("--json", "out.json").
struct OutputOption {
  std::string_view option;
  const std::string& value;
};

/// Checks a command's output options before anything runs. File options (--json, --png, --csv,
/// --out FILE, ...) may be `-`, standard output (io::writeFileAtomically), at most one of them;
/// directory options (--report, --layers, --out DIR) may not.
/// @returns whether a file option is `-`: the command then prints nothing else on stdout
/// @throws InvalidInput "--png: '-' (stdout) is already taken by --json" or "--report: a
///         directory, cannot be '-' (stdout)"
bool checkOutputOptions(std::initializer_list<OutputOption> files, std::initializer_list<OutputOption> directories = {});

/// io::createOutputDirectory (io/atomic_file.hpp): "DIR: --report: cannot create the directory: <why>".
using io::createOutputDirectory;

/// The CLI11 check of a seed option: an unsigned 64-bit integer as written ("-5" would wrap around).
const CLI::Validator& seedCheck();

/// Refuses a numeric option outside [lo, hi] (NaN included): "--jobs: must be in [1, 1024], got -5".
/// @throws InvalidInput naming the option, the range and the value
void requireInRange(std::string_view option, std::int64_t value, std::int64_t lo, std::int64_t hi);
/// The same for a real number, `unit` after the range ("[0.001, 100] m/s").
void requireInRange(std::string_view option, double value, double lo, double hi, std::string_view unit);

}  // namespace arplace::cli

// arplace: the command-line front end (docs/design.md §6). Exit codes: 0 success, 2 invalid input or
// usage (one line on stderr naming file, field and problem), 3 unreadable or incompatible model,
// 1 internal error. A failed write to stdout (a full disk, /dev/full) is exit 2 "stdout: cannot
// write".
#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/base/text.hpp"
#include "arplace/io/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <string>

namespace arplace::cli {
std::vector<CommandEntry>& commandRegistry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

bool checkOutputOptions(std::initializer_list<OutputOption> files, std::initializer_list<OutputOption> directories) {
  const OutputOption* toStdout = nullptr;
  for (const OutputOption& file : files) {
    if (file.value != io::kStdoutPath) continue;
    if (toStdout != nullptr)
      throw InvalidInput("", file.option, "'-' (stdout) is already taken by " + std::string(toStdout->option));
    toStdout = &file;
  }
  for (const OutputOption& dir : directories)
    if (dir.value == io::kStdoutPath)
      throw InvalidInput("", dir.option, "names a directory, it cannot be '-' (stdout)");
  return toStdout != nullptr;
}

const CLI::Validator& seedCheck() {
  static const CLI::Validator check(
      [](std::string& text) -> std::string {
        std::uint64_t seed = 0;
        const auto res = std::from_chars(text.data(), text.data() + text.size(), seed);
        if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size())
          return "must be an integer in [0, 18446744073709551615], got " + text;
        return "";
      },
      "SEED");
  return check;
}

void requireInRange(std::string_view option, std::int64_t value, std::int64_t lo, std::int64_t hi) {
  if (value < lo || value > hi)
    throw InvalidInput("", option,
                       "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(value));
}

void requireInRange(std::string_view option, double value, double lo, double hi, std::string_view unit) {
  if (!(value >= lo && value <= hi))
    throw InvalidInput("", option,
                       "must be in [" + shortestDecimal(lo) + ", " + shortestDecimal(hi) + "]" +
                           (unit.empty() ? "" : " ") + std::string(unit) + ", got " + shortestDecimal(value));
}
}  // namespace arplace::cli

namespace {

// Flushes what the command printed; false (and a message) when any of it could not be written.
bool stdoutWritten() {
  errno = 0;
  std::cout.flush();
  const bool ok = std::cout.good() && std::fflush(stdout) == 0 && !std::ferror(stdout);
  if (!ok)
    std::cerr << "arplace: stdout: cannot write: " << (errno != 0 ? std::strerror(errno) : "some output was lost")
              << '\n';
  return ok;
}

int runCommand(const std::map<CLI::App*, arplace::cli::Runner>& runners, CLI::App& app) {
  try {
    for (CLI::App* sub : app.get_subcommands())
      if (runners.count(sub)) return runners.at(sub)();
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"arplace: Action-Related Places, where a mobile manipulator should stand to grasp"};
  app.require_subcommand(1);
  std::map<CLI::App*, arplace::cli::Runner> runners;
  std::vector<arplace::cli::CommandEntry> entries = arplace::cli::commandRegistry();
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const arplace::cli::CommandEntry& entry : entries) {
    const std::size_t before = app.get_subcommands({}).size();
    arplace::cli::Runner runner = entry.add(app);
    runners[app.get_subcommands({}).at(before)] = std::move(runner);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    const int code = app.exit(e);
    return stdoutWritten() ? code : 2;
  } catch (const CLI::CallForAllHelp& e) {
    const int code = app.exit(e);
    return stdoutWritten() ? code : 2;
  } catch (const CLI::ParseError& e) {
    std::cerr << "arplace: " << e.what() << " (see --help)\n";
    return 2;
  }
  const int code = runCommand(runners, app);
  if (code == 0 && !stdoutWritten()) return 2;  // a failed command has said why already
  return code;
}

#pragma once
// Subcommands of the `arplace` program. Each registers itself on the CLI11 app and runs when chosen.
#include <CLI/CLI.hpp>

#include <functional>

namespace arplace::cli {

using Runner = std::function<int()>;

/// `arplace query SCENE ...` (DESIGN.md §6).
Runner addQueryCommand(CLI::App& app);
/// `arplace bench [--json FILE]`.
Runner addBenchCommand(CLI::App& app);

}  // namespace arplace::cli

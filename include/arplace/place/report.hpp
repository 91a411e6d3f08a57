#pragma once
/// @file report.hpp
/// The answer to a query as the command line and services report it (DESIGN.md §6 `query --json`).

#include "arplace/grid/grid.hpp"
#include "arplace/place/query.hpp"

#include <map>
#include <optional>
#include <string>

namespace arplace {

struct QueryReport {
  std::string object;
  BestPlace best;                   ///< cell of highest utility (= highest p while w_time = w_energy = 0)
  double pMax = 0.0;                ///< highest probability on the grid
  std::optional<double> utility;    ///< of the best cell; empty when it cannot be computed yet
  std::string utilityNote;          ///< why utility is empty
  std::string diagnosis = "ok";     ///< ok | reperceive_object | relocalize | task_difficult
  std::string scheme;               ///< RL / LR for two objects, empty otherwise
  std::map<std::string, double> timingMs;
  GridGeometry grid;
  int edgesComputed = 0;
};

}  // namespace arplace

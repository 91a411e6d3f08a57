#pragma once
/// @file report.hpp
/// What `arplace evaluate CONFIG --out DIR` writes (DESIGN.md §6, docs/evaluation.md):
/// DIR/summary.json, DIR/report.md, DIR/placement_trials.csv and one bar chart per sweep like
/// dissertation Fig. 4.30 (DIR/placement_<sweep>.png).

#include "arplace/eval/config.hpp"
#include "arplace/eval/placement.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace arplace {

/// summary.json: {"format": "arplace-evaluation", "version": 1, "config", "seed", "runner",
/// "object", "grasp", "arm", "trials_per_level", "model_notes", "synthetic_models", "jobs",
/// "wall_s", "placement": [{"sweep", "sigma_obj", "sigma_rob", "strategy", "trials", "successes",
/// "success_ratio", "ci95": [low, high], "chi2" (null for ARPLACE or undefined),
/// "p_value_vs_arplace" (null for ARPLACE), "predicted_p" (mean score of ARPLACE's cells, null
/// otherwise), "reasons": {reason: count}}, ...], "utility": [], "two_objects": []}.
std::string placementSummaryJson(const EvaluationSetup& setup, const PlacementResults& results);

/// One row per (level, trial, strategy): sweep, sigmas, trial, strategy, true and perceived
/// object, chosen place, commanded pose, outcome, reason, duration.
std::string placementTrialsCsv(const PlacementConfig& config, const PlacementResults& results);

/// The markdown report: setup, per-sweep tables (ratio, 95% interval, chi-square p against
/// ARPLACE), the dissertation's numbers beside ours, failure reasons, ARPLACE's predicted against
/// realised success, and the levels where ARPLACE is not significantly better than FIXED.
std::string placementReportMarkdown(const EvaluationSetup& setup, const PlacementResults& results,
                                    const std::vector<std::string>& pictures);

/// Files written by writeEvaluationOutputs.
struct EvaluationFiles {
  std::filesystem::path summary;
  std::filesystem::path report;
  std::filesystem::path trials;
  std::vector<std::filesystem::path> pictures;
};

/// Writes every file (atomically) into `dir`, creating it.
/// @throws arplace::Error naming the path when a file cannot be written
EvaluationFiles writeEvaluationOutputs(const std::filesystem::path& dir, const EvaluationSetup& setup,
                                       const PlacementResults& results);

}  // namespace arplace

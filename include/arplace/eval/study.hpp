#pragma once
/// @file study.hpp
/// The evaluation studies behind one interface (docs/evaluation.md): the placement study of
/// dissertation 4.5, the utility study of 6.3.6, the two-object study of 5.6.3.3 and the
/// exploration-efficiency study of 3.5. Each is one Study registered once in evaluationStudies();
/// the config parser, prepareEvaluation, summary.json, report.md and `arplace evaluate` loop over
/// that table instead of naming the studies. A study is one file of src/eval (study_<name>.cpp)
/// and one line in the table (src/eval/study.cpp).
///
/// A study's data keeps its own types: its section in EvaluationConfig (e.g. `placement`), what
/// prepareEvaluation loads for it in EvaluationSetup, its results in EvaluationResults.

#include "arplace/eval/config.hpp"
#include "arplace/eval/report.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace arplace {

/// A study's section of an evaluation config being parsed (src/eval/study_hooks.hpp).
struct StudySection;
/// summary.json being written (src/eval/study_hooks.hpp).
struct SummaryJson;

/// How a study runs.
struct StudyRunOptions {
  int jobs = 1;  ///< worker threads, each with its own episode runner; results do not depend on it
  /// (work units done, total) after each unit, serialised; may be empty.
  std::function<void(long, long)> progress;
};

/// One evaluation study. Implementations are stateless: what a study reads and produces lives in
/// the EvaluationConfig, EvaluationSetup and EvaluationResults passed in.
class Study {
 public:
  virtual ~Study() = default;

  /// The name of its config section, of its `--studies` entry and of its progress lines
  /// ("two_objects").
  virtual std::string_view name() const = 0;
  /// Whether `config` has this study (its section was given and not dropped).
  virtual bool configured(const EvaluationConfig& config) const = 0;
  /// Removes the study from `config` (`arplace evaluate --studies` without it).
  virtual void drop(EvaluationConfig& config) const = 0;
  /// Runs the study on what `setup` loaded and stores its results in `results`. Call only when
  /// configured(setup.config).
  /// @throws InvalidInput for inputs the study rejects; whatever the episode runner throws
  virtual void run(const EvaluationSetup& setup, const StudyRunOptions& options,
                   EvaluationResults& results) const = 0;
  /// Whether `results` hold this study's results for `setup` (it is configured and ran).
  virtual bool ran(const EvaluationSetup& setup, const EvaluationResults& results) const = 0;
  /// The unit of its progress, "evaluate <name>: <done>/<total> <units>" ("object poses"); `done`
  /// for units that count more than one thing ("trials (12 episodes)").
  virtual std::string progressUnits(const EvaluationSetup& setup, long done) const = 0;
  /// Off a terminal, the progress is one line every this many units [1] (and one at the end).
  virtual long progressEvery() const = 0;
  /// Its table on the console (stdout of `arplace evaluate`): a line with the config, the counts
  /// and the wall time, then one row per result cell. Call only when ran(setup, results).
  virtual void printTable(const EvaluationSetup& setup, const EvaluationResults& results,
                          std::FILE* out) const = 0;

  // The steps of the evaluation's own code (config_yaml.cpp, report.cpp), in the order they run.

  /// Parses the study's section into `config` (the config's own fields are parsed already).
  /// @throws InvalidInput naming the source, the field path, the value, line and column
  virtual void parse(const StudySection& section, EvaluationConfig& config) const = 0;
  /// Completes its part of `setup.config` and loads and checks what its section names (scenes,
  /// the success model of its grasp, ...). Call only when configured(setup.config).
  /// @throws InvalidInput naming the config file and the field
  virtual void prepare(EvaluationSetup& setup) const = 0;
  /// The seed of its section (the config's top-level seed) [1].
  virtual std::uint64_t seed(const EvaluationConfig& config) const = 0;
  /// The wall time of its run [s]; 0 when it did not run.
  virtual double wallS(const EvaluationResults& results) const = 0;
  /// The worker threads its results record; nullopt when they record none.
  virtual std::optional<int> jobs(const EvaluationResults& results) const;
  /// Adds its members to summary.json: always its own member ("placement": [] when it did not
  /// run), and top-level fields of its section when configured.
  virtual void summarize(const EvaluationSetup& setup, const EvaluationResults& results,
                         SummaryJson& summary) const = 0;
  /// Writes its files into `dir` (existing), records them in `files` and returns its section of
  /// report.md. Call only when ran(setup, results).
  /// @throws arplace::Error naming a path that cannot be written
  virtual std::string writeOutputs(const std::filesystem::path& dir, const EvaluationSetup& setup,
                                   const EvaluationResults& results, EvaluationFiles& files) const = 0;
};

/// The registered studies, in the order they are parsed, prepared, run, reported and printed:
/// placement, utility, two_objects, exploration.
const std::vector<const Study*>& evaluationStudies();

/// The registered study called `name`; nullptr when there is none.
const Study* findStudy(std::string_view name);

/// The registered studies' names joined by ", " ("placement, utility, two_objects, exploration").
std::string studyNames();
/// Keeps only the studies called `names` in `config` (`arplace evaluate --studies`, the Python
/// module's evaluate(studies=...)); `configName` names the config and `source` the option in errors.
/// @throws InvalidInput (source `source`) for an unknown name or a study the config does not have
void selectStudies(EvaluationConfig& config, const std::vector<std::string>& names, std::string_view configName,
                   std::string_view source);

}  // namespace arplace

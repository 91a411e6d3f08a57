// The table of the evaluation studies (study.hpp) and what they share (study_hooks.hpp).
#include "arplace/eval/study.hpp"

#include "arplace/base/error.hpp"
#include "study_hooks.hpp"

#include <algorithm>
#include <set>

namespace arplace {

// Each study is one file, src/eval/study_<name>.cpp, defining its accessor; this table registers it.
const Study& placementStudy();
const Study& utilityStudy();
const Study& twoObjectsStudy();
const Study& explorationStudy();

const std::vector<const Study*>& evaluationStudies() {
  static const std::vector<const Study*> studies{&placementStudy(), &utilityStudy(), &twoObjectsStudy(),
                                                 &explorationStudy()};
  return studies;
}

const Study* findStudy(std::string_view name) {
  for (const Study* study : evaluationStudies())
    if (study->name() == name) return study;
  return nullptr;
}

std::string studyNames() {
  std::string names;
  for (const Study* study : evaluationStudies())
    names += (names.empty() ? "" : ", ") + std::string(study->name());
  return names;
}

std::optional<int> Study::jobs(const EvaluationResults&) const { return std::nullopt; }

void throwSectionProblem(std::string_view source, const std::string& section, const std::string& problem) {
  const std::size_t colon = problem.find(": ");
  if (colon == std::string::npos) throw InvalidInput(source, section, problem);
  throw InvalidInput(source, section + "." + problem.substr(0, colon), problem.substr(colon + 2));
}

std::vector<std::string> writeBarCharts(const std::filesystem::path& dir,
                                        const std::vector<std::pair<std::string, render::BarChart>>& charts,
                                        EvaluationFiles& files) {
  std::vector<std::string> names;
  for (const auto& [name, chart] : charts) {
    render::writeBarChartPng(chart, dir / name);
    files.pictures.push_back(dir / name);
    names.push_back(name);
  }
  return names;
}

bool anySyntheticModel(const std::map<std::string, std::string>& modelNotes) {
  return std::any_of(modelNotes.begin(), modelNotes.end(),
                     [](const auto& n) { return n.second.find("SYNTHETIC") != std::string::npos; });
}

void selectStudies(EvaluationConfig& config, const std::vector<std::string>& names, std::string_view configName,
                   std::string_view source) {
  std::set<const Study*> wanted;
  for (const std::string& name : names) {
    const Study* study = findStudy(name);
    if (study == nullptr) throw InvalidInput(source, "", "unknown study '" + name + "' (expected " + studyNames() + ")");
    wanted.insert(study);
  }
  for (const Study* study : evaluationStudies())
    if (wanted.count(study) != 0 && !study->configured(config))
      throw InvalidInput(source, "", std::string(configName) + " has no " + std::string(study->name()) + " study");
  for (const Study* study : evaluationStudies())
    if (wanted.count(study) == 0) study->drop(config);
}

}  // namespace arplace

// The shipped models (models/side_right.gsm.json, models/top_right.gsm.json) are learned by this
// code from the shipped MuJoCo datasets (data/*.csv.gz, gathered by `arplace gather` with
// configs/gather_{side,top}.yaml): relearning them with the options of `make models` reproduces
// the files. Tolerance: every number within 1e-6 absolute (landmarks in metres: 1 um) or 1e-9
// relative, every string, flag and array length equal. The same binary reproduces the files bit
// for bit; the tolerance allows for another optimisation level (the sanitizer build) changing the
// last bits of floating-point sums.
//
// It also checks the issue-4 targets of the shipped side model: training accuracy >= 95 %,
// hold-out accuracy >= 93 %, the first two modes >= 90 % of the energy, and at most 2 KB as
// 32-bit floats.
#include "arplace/geometry/polygon.hpp"
#include "arplace/io/experience_store.hpp"
#include "arplace/io/gsm_json.hpp"
#include "arplace/learn/learner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

namespace arplace {
namespace {

const std::filesystem::path kSource = ARPLACE_SOURCE_DIR;

// Compares two JSON documents; numbers within the tolerance above. Reports the first difference.
void expectSameJson(const nlohmann::json& a, const nlohmann::json& b, const std::string& path, int& failures) {
  if (failures > 5) return;
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (!(std::abs(x - y) <= 1e-6 || std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y)))) {
      ADD_FAILURE() << path << ": " << x << " vs " << y;
      ++failures;
    }
    return;
  }
  if (a.type() != b.type()) {
    ADD_FAILURE() << path << ": " << a.type_name() << " vs " << b.type_name();
    ++failures;
    return;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) {
      ADD_FAILURE() << path << ": " << a.size() << " vs " << b.size() << " elements";
      ++failures;
      return;
    }
    for (std::size_t i = 0; i < a.size(); ++i) expectSameJson(a[i], b[i], path + "[" + std::to_string(i) + "]", failures);
  } else if (a.is_object()) {
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) {
        ADD_FAILURE() << path << "." << key << ": missing in the relearned model";
        ++failures;
        continue;
      }
      expectSameJson(value, b[key], path + "." + key, failures);
    }
    for (const auto& [key, value] : b.items())
      if (!a.contains(key)) {
        ADD_FAILURE() << path << "." << key << ": not in the shipped model";
        ++failures;
      }
  } else if (a != b) {
    ADD_FAILURE() << path << ": " << a.dump() << " vs " << b.dump();
    ++failures;
  }
}

// The options `make models` uses (`arplace learn --store data/<grasp>_right.csv.gz --grasp G
// --arm right`): the command's defaults, orientation-free for the top grasp.
LearnResult relearn(const std::string& grasp) {
  LearnOptions options;
  options.grasp = grasp;
  options.arm = Arm::Right;
  options.orientationFree = grasp == "top";
  options.jobs = 2;
  options.source = "data/" + grasp + "_right.csv.gz";
  return learnModel(io::readExperienceCsv(kSource / "data" / (grasp + "_right.csv.gz")), options);
}

class ShippedModel : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedModel, RelearningFromTheShippedDatasetReproducesTheShippedFile) {
  const std::string grasp = GetParam();
  const LearnResult result = relearn(grasp);
  const std::filesystem::path file = kSource / "models" / (grasp + "_right.gsm.json");
  const nlohmann::json shipped = nlohmann::json::parse(io::modelToJson(io::loadModel(file)));
  const nlohmann::json relearned = nlohmann::json::parse(io::modelToJson(result.model));
  int failures = 0;
  expectSameJson(shipped, relearned, grasp + "_right.gsm.json", failures);
  EXPECT_EQ(failures, 0);
  if (grasp == "top") {
    EXPECT_EQ(result.model.features, std::vector<std::string>{"dx_obj"});  // orientation-free (3.6.2)
  }
}

INSTANTIATE_TEST_SUITE_P(SideAndTop, ShippedModel, ::testing::Values("side", "top"));

TEST(ShippedSideModel, MeetsTheAccuracyEnergyAndSizeTargets) {
  const GeneralizedSuccessModel m = io::loadModel(kSource / "models" / "side_right.gsm.json");
  ASSERT_TRUE(m.training.trainingAccuracy.has_value());
  EXPECT_GE(*m.training.trainingAccuracy, 0.95);
  ASSERT_TRUE(m.training.holdoutAccuracy.has_value());
  EXPECT_GE(*m.training.holdoutAccuracy, 0.93);
  ASSERT_GE(m.training.energy.size(), 2u);
  EXPECT_GE(m.training.energy[1], 0.90);
  const std::size_t numbers = modelNumberCount(m);
  EXPECT_LE(4 * numbers, 2048u) << numbers << " numbers";
}

TEST(ShippedModels, BoundariesTakeTheSimplicityFastPath) {
  // The online cost rests on it (geometry/polygon.hpp): the boundaries the learned models
  // reconstruct over their whole domain (5 mm x 1 deg lattice) are clearly star-shaped, so the
  // simple-polygon test is O(n) instead of the sweep.
  for (const char* grasp : {"side", "top"}) {
    const GeneralizedSuccessModel m = io::loadModel(kSource / "models" / (std::string(grasp) + "_right.gsm.json"));
    int boundaries = 0, star = 0;
    for (double dx = 0.0; dx <= 0.8; dx += 0.005)
      for (double deg = -180.0; deg < 180.0; deg += m.usesYaw() ? 1.0 : 400.0) {
        const std::optional<Polygon> b = m.reconstruct(dx, deg * kPi / 180.0);
        if (!b) continue;
        ++boundaries;
        star += isClearlyStarShaped(*b) ? 1 : 0;
      }
    EXPECT_GT(boundaries, 50) << grasp;  // top: one yaw per dx (orientation-free), 5 mm apart over its domain
    EXPECT_EQ(star, boundaries) << grasp;
  }
}

}  // namespace
}  // namespace arplace

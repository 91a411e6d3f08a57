// Scenes on ROS map_server maps through the program (docs/maps.md): the map's occupied cells keep
// the best place away, `query --ros-map` writes map_server files that read back as the --grid
// output within one grey level, and bad maps exit 2 naming the scene, its field and the map.
#include "arplace/grid/grid.hpp"
#include "arplace/io/grid_json.hpp"
#include "arplace/io/ros_map.hpp"
#include "support/run_cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace cli_maps_test {  // named: the unity build puts several test files in one unit

using arplace::test::CliRun;
using arplace::test::runCli;
using arplace::test::slurp;

// The kitchen's room as a map: 7 m x 7 m at 5 cm from (0, -1), walls 10 cm thick on its rim and
// a cabinet at x in [1.8, 2.1], y in [1.45, 1.9], west of the table where cup1's best place is
// without the map (x 2.275, y 1.675).
constexpr double kCabinet[4] = {1.8, 1.45, 2.1, 1.9};

std::string kitchenMapPgm() {
  const int n = 140;
  std::string pgm = "P5\n" + std::to_string(n) + " " + std::to_string(n) + "\n255\n";
  for (int row = 0; row < n; ++row) {
    const int iy = n - 1 - row;
    for (int ix = 0; ix < n; ++ix) {
      const double x = (ix + 0.5) * 0.05, y = -1.0 + (iy + 0.5) * 0.05;
      const bool wall = ix < 2 || iy < 2 || ix >= n - 2 || iy >= n - 2;
      const bool cabinet = x > kCabinet[0] && x < kCabinet[2] && y > kCabinet[1] && y < kCabinet[3];
      pgm.push_back(static_cast<char>(wall || cabinet ? 0 : 254));
    }
  }
  return pgm;
}

const std::string kMapYaml =
    "image: kitchen.pgm\nresolution: 0.05\norigin: [0.0, -1.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

class CliMaps : public arplace::test::CliTest {
 protected:
  CliMaps() : CliTest("arplace_cli_maps") {}
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    scene_ = copyShippedScene("kitchen.scene.yaml", "kitchen.scene.yaml");
    fs::create_directories(dir_ / "scenes/maps");
    std::ofstream(dir_ / "scenes/maps/kitchen.yaml") << kMapYaml;
    std::ofstream(dir_ / "scenes/maps/kitchen.pgm", std::ios::binary) << kitchenMapPgm();
    onMap_ = path("scenes/kitchen_on_map.scene.yaml");
    std::ofstream(onMap_) << slurp(scene_) << "map: {file: maps/kitchen.yaml, unknown: occupied}\n";
  }
  nlohmann::json query(const std::string& scene, const std::string& extra = "") {
    const CliRun r = runCli("query " + scene + " --object cup1 --no-diagnosis --json - " + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }
  std::string scene_;
  std::string onMap_;
};

TEST_F(CliMaps, TheMapsOccupiedCellsKeepTheBestPlaceARobotRadiusAway) {
  const nlohmann::json plain = query(scene_);
  const nlohmann::json onMap = query(onMap_);
  ASSERT_TRUE(plain["best"]["found"].get<bool>());
  ASSERT_TRUE(onMap["best"]["found"].get<bool>());
  const double x = onMap["best"]["x"].get<double>(), y = onMap["best"]["y"].get<double>();
  // Without the map the best place is where the cabinet stands grown by the robot's 0.25 m.
  const auto gap = [](double px, double py) {
    const double gx = std::max({kCabinet[0] - px, px - kCabinet[2], 0.0});
    const double gy = std::max({kCabinet[1] - py, py - kCabinet[3], 0.0});
    return std::hypot(gx, gy);
  };
  EXPECT_LT(gap(plain["best"]["x"].get<double>(), plain["best"]["y"].get<double>()), 0.25);
  EXPECT_GE(gap(x, y), 0.25 - 1e-9) << x << ", " << y;
  EXPECT_LE(onMap["best"]["p"].get<double>(), plain["best"]["p"].get<double>());
  // The grid covers the map (7 m x 7 m from (0, -1)) though the scene gives no bounds.
  EXPECT_LE(onMap["grid"]["origin"][0].get<double>(), 0.0);
  EXPECT_LE(onMap["grid"]["origin"][1].get<double>(), -1.0);
}

TEST_F(CliMaps, RosMapOutputReadsBackAsTheGridWithinOneGreyLevel) {
  const std::string out = path("out/arplace.yaml");
  fs::create_directories(dir_ / "out");
  const CliRun r = runCli("query " + onMap_ + " --object cup1 --no-diagnosis --grid " + path("g.json") +
                          " --ros-map " + out + " --layers " + path("layers"));
  ASSERT_EQ(r.code, 0) << r.err;
  const arplace::Grid grid = arplace::io::loadGrid(path("g.json"));
  const arplace::OccupancyMap map = arplace::io::loadRosMap(out);
  ASSERT_EQ(map.width, grid.width());
  ASSERT_EQ(map.height, grid.height());
  EXPECT_NEAR(map.origin.x, grid.geometry().origin.x(), 1e-12);
  EXPECT_NEAR(map.origin.y, grid.geometry().origin.y(), 1e-12);
  const arplace::io::GreyImage image =
      arplace::io::parseMapImage(slurp(dir_ / "out/arplace.pgm"), "arplace.pgm");
  double worst = 0.0;
  for (int iy = 0; iy < grid.height(); ++iy)
    for (int ix = 0; ix < grid.width(); ++ix) {
      const std::size_t pixel = static_cast<std::size_t>(grid.height() - 1 - iy) * grid.width() + ix;
      worst = std::max(worst, std::abs(image.samples[pixel] / 255.0 - grid.at(ix, iy)));
      EXPECT_LE(std::abs(map.at(ix, iy) - 100.0 * (1.0 - grid.at(ix, iy))), 0.5 + 50.0 / 255.0 + 1e-6);
    }
  EXPECT_LE(worst, 0.5 / 255.0 + 1e-7);
  // The utility and the travel time beside it, each layer beside its picture.
  for (const char* name : {"arplace_utility", "arplace_travel_time"}) {
    EXPECT_TRUE(fs::exists(dir_ / "out" / (std::string(name) + ".pgm"))) << name;
    EXPECT_NO_THROW(arplace::io::loadRosMap(dir_ / "out" / (std::string(name) + ".yaml"))) << name;
  }
  int layers = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "layers")) {
    if (e.path().extension() != ".png") continue;
    ++layers;
    fs::path yaml = e.path();
    yaml.replace_extension(".yaml");
    EXPECT_NO_THROW(arplace::io::loadRosMap(yaml)) << yaml;
  }
  EXPECT_GT(layers, 3);
}

TEST_F(CliMaps, BadMapsAndOutputsExitTwoNamingTheFileAndField) {
  const CliRun dash = runCli("query " + onMap_ + " --object cup1 --ros-map -");
  EXPECT_EQ(dash.code, 2);
  EXPECT_NE(dash.err.find("--ros-map: writes two files (OUT.yaml and OUT.pgm), it cannot be '-' (stdout)"),
            std::string::npos)
      << dash.err;
  fs::remove(dir_ / "scenes/maps/kitchen.pgm");
  const CliRun missing = runCli("query " + onMap_ + " --object cup1");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find(onMap_ + ": map.file: " + path("scenes/maps/kitchen.pgm") + ": cannot read"),
            std::string::npos)
      << missing.err;
  std::ofstream(dir_ / "scenes/maps/kitchen.yaml") << kMapYaml << "mode: fuzzy\n";
  const CliRun mode = runCli("query " + onMap_ + " --object cup1");
  EXPECT_EQ(mode.code, 2);
  EXPECT_NE(mode.err.find("kitchen.yaml: mode: expected trinary, scale or raw, got 'fuzzy'"), std::string::npos)
      << mode.err;
}

}  // namespace cli_maps_test

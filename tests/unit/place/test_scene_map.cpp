// A scene on a map (scene.map, place/obstacles.hpp, utility/passability.hpp): occupied cells are
// certain obstacles grown by the robot radius and block travel, scale-mode cells lower p without
// blocking, furniture adds on top, and the grid covers the map when the scene gives no bounds.
#include "arplace/place/obstacles.hpp"

#include "arplace/base/error.hpp"
#include "arplace/utility/passability.hpp"
#include "support/errors.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace arplace {
namespace scene_map_test {  // named: the unity build puts several test files in one unit

// A 4 m x 3 m map at 5 cm from (-1, -1), free but for cell values set by `paint`.
template <class F>
Scene sceneOnMap(F&& paint) {
  Scene s;
  s.grid.resolution = 0.05;
  s.robot.pose = Pose2{0.0, 0.0, 0.0};
  auto map = std::make_shared<OccupancyMap>();
  map->width = 80;
  map->height = 60;
  map->resolution = 0.05;
  map->origin = Pose2{-1.0, -1.0, 0.0};
  map->cells.assign(80 * 60, 0);
  for (int iy = 0; iy < 60; ++iy)
    for (int ix = 0; ix < 80; ++ix) paint(ix, iy, map->cells[static_cast<std::size_t>(iy) * 80 + static_cast<std::size_t>(ix)]);
  s.map = SceneMap{"office.yaml", UnknownCells::Occupied, map};
  return s;
}

TEST(SceneMap, OccupiedCellsAreCertainGrownObstaclesThatBlockTravelAndScaleCellsOnlyLowerP) {
  // Column 40 (x in [1.0, 1.05]) occupied, column 60 (x in [2.0, 2.05]) at occupancy 50.
  const Scene s = sceneOnMap([](int ix, int, std::int8_t& v) { v = ix == 40 ? 100 : ix == 60 ? 50 : 0; });
  const GridGeometry world = sceneGridGeometry(s);
  ObstacleOptions o;
  o.robotRadius = 0.25;
  const Grid occupancy = obstacleProbability(s, world, o);
  const Grid blocked = blockedCells(s, world, 0.25);
  const auto at = [&](const Grid& g, double x, double y) {
    const Index2 c = *world.cellOf(Vector2(x, y));
    return g.at(c.x(), c.y());
  };
  // Within the radius of the wall (centres closer than 0.25 m to [1.0, 1.05]) p_O is 1 and the
  // cell blocked; at 0.275 m from it nothing.
  for (const double x : {0.775, 1.025, 1.275}) {
    EXPECT_EQ(at(occupancy, x, 0.5), 1.0f) << x;
    EXPECT_EQ(at(blocked, x, 0.5), 1.0f) << x;
  }
  EXPECT_EQ(at(occupancy, 0.725, 0.5), 0.0f);
  EXPECT_EQ(at(blocked, 0.725, 0.5), 0.0f);
  // The scale-mode column: p_O 0.5 within the radius, passable.
  EXPECT_FLOAT_EQ(at(occupancy, 2.025, 0.5), 0.5f);
  EXPECT_EQ(at(blocked, 2.025, 0.5), 0.0f);
  // Precomputed map occupancy gives the same mask.
  const Grid map = mapOccupancy(s, world, 0.25);
  EXPECT_EQ(maxAbsDifference(blockedCells(s, world, 0.25, &map), blocked), 0.0);
}

TEST(SceneMap, FurnitureAddsOnTopOfTheMapAndTheSumIsCappedAtOne) {
  Scene s = sceneOnMap([](int ix, int, std::int8_t& v) { v = ix >= 50 && ix < 54 ? 40 : 0; });
  Table t = Table::rectangle("desk", Pose2{1.6, 0.5, 0.0}, 0.8, 0.6);
  t.covariance = Matrix2::Identity() * 0.0025;  // blurred edges: values between 0 and 1
  s.tables.push_back(t);
  const GridGeometry world = sceneGridGeometry(s);
  ObstacleOptions o;
  o.robotRadius = 0.25;
  const Grid both = obstacleProbability(s, world, o);
  Scene noMap = s;
  noMap.map.reset();
  const Grid furniture = obstacleProbability(noMap, world, o);
  const Grid map = mapOccupancy(s, world, 0.25);
  double largest = 0.0;
  for (std::size_t i = 0; i < both.data().size(); ++i) {
    EXPECT_FLOAT_EQ(both.data()[i], std::min(1.0f, furniture.data()[i] + map.data()[i]));
    largest = std::max(largest, static_cast<double>(both.data()[i]));
  }
  EXPECT_EQ(largest, 1.0);
}

TEST(SceneMap, WithoutBoundsTheGridCoversTheMapAndTheLimitNamesIt) {
  Scene s = sceneOnMap([](int, int, std::int8_t&) {});
  const GridGeometry g = sceneGridGeometry(s);
  EXPECT_LE(g.origin.x(), -1.2 + 1e-9);  // the robot at 0 grown by the 1.2 m margin
  EXPECT_GE(g.upperCorner().x(), 3.0 - 1e-9);  // the map's right edge
  EXPECT_GE(g.upperCorner().y(), 2.0 - 1e-9);
  validateScene(s, "office.scene.yaml");
  auto huge = std::make_shared<OccupancyMap>(*s.map->cells);
  huge->resolution = 2.0;  // 160 m x 120 m at the scene's 5 cm: 7.7 million cells
  s.map->cells = huge;
  EXPECT_NE(test::messageOf([&] { validateScene(s, "office.scene.yaml"); })
                .find("(the grid covers the map: give grid.bounds, or a coarser resolution)"),
            std::string::npos);
  s.map->file.clear();
  EXPECT_NE(test::messageOf([&] { validateScene(s, "office.scene.yaml"); }).find("office.scene.yaml: map.file: must not be empty"),
            std::string::npos);
}

}  // namespace scene_map_test
}  // namespace arplace

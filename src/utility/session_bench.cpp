// The case-study scene in code and the session benchmark (utility/session.hpp).
#include "arplace/error.hpp"
#include "arplace/utility/session.hpp"

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace arplace {

Scene makeCaseStudyScene() {
  // Keep equal to scenes/case_study/05_plan_choice.scene.yaml (test_session checks it).
  Scene s;
  s.grid.resolution = 0.05;
  s.grid.bounds = std::array<double, 4>{1.0, 0.0, 6.0, 4.5};
  s.samples = {100, 1};
  s.robot.pose = Pose2{3.5, 2.95, 3.14159};
  s.robot.covariance = Vector3(0.0016, 0.0016, 0.0).asDiagonal();
  Table table = Table::rectangle("kitchen_table", Pose2{3.1, 1.7, 1.5708}, 1.2, 0.8);
  table.height = 0.727;
  table.covariance = Matrix2::Identity() * 0.0004;
  s.tables.push_back(table);
  const auto obstacle = [&](const char* name, double x, double y, double yaw, double l, double w, double variance) {
    Obstacle o{name, Pose2{x, y, yaw}, l, w, std::nullopt};
    if (variance > 0.0) o.covariance = Matrix2::Identity() * variance;
    s.obstacles.push_back(o);
  };
  obstacle("worktable_1", 2.3, 0.3, 0.0, 1.6, 0.6, 0.0004);
  obstacle("worktable_chair", 1.95, 0.85, 0.0, 0.45, 0.45, 0.0004);
  obstacle("worktable_2", 4.2, 0.3, 0.0, 1.2, 0.6, 0.0004);
  obstacle("tv_table", 2.0, 4.2, 0.0, 1.0, 0.5, 0.0004);
  obstacle("cupboard", 1.25, 3.2, 0.0, 0.4, 0.6, 0.0004);
  obstacle("fridge", 5.7, 4.1, 0.0, 0.6, 0.6, 0.0);
  obstacle("stove_sink", 5.8, 2.4, 1.5708, 2.0, 0.4, 0.0);
  obstacle("dishwasher", 5.8, 0.95, 0.0, 0.4, 0.6, 0.0);
  const auto object = [&](const char* name, double x, double y, double variance,
                          std::vector<std::pair<std::string, double>> types) {
    SceneObject o;
    o.name = name;
    o.table = "kitchen_table";
    o.position = Vector2(x, y);
    o.covariance = Vector3(variance, variance, 0.0).asDiagonal();
    o.types = std::move(types);
    s.objects.push_back(o);
  };
  object("obj1", 2.93, 1.5, 0.0009, {{"cup", 0.15}, {"glass", 0.85}});
  object("obj2", 3.0, 1.9, 0.0009, {{"cup", 0.25}, {"glass", 0.75}});
  s.task.arms = {Arm::Right, Arm::Left};
  s.task.wSuccess = 30.0;
  s.task.wTime = 0.1;
  s.task.wEnergy = 0.0;
  s.models = "../../models";
  s.putDown = Pose2{5.25, 0.95, 0.0};
  return s;
}

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

BenchmarkRow makeRow(const std::string& caseName, const std::string& step, int samples, std::vector<double>& times) {
  BenchmarkRow row;
  row.caseName = caseName;
  row.step = step;
  row.resolution = 0.05;
  row.samples = samples;
  row.medianMs = percentile(times, 50.0);
  row.p10Ms = percentile(times, 10.0);
  row.p90Ms = percentile(times, 90.0);
  return row;
}

// Runs `update` then result() `runs` times on `session` (after one warm-up) and returns the rows
// of the overall time and the stages.
std::vector<BenchmarkRow> measure(const std::string& caseName, Session& session, int runs,
                                  const std::function<void(int)>& update) {
  update(-1);
  session.result();
  std::vector<double> overall;
  std::map<std::string, std::vector<double>> stages;
  for (int run = 0; run < runs; ++run) {
    const auto start = Clock::now();
    update(run);
    const SessionResult& r = session.result();
    overall.push_back(msSince(start));
    for (const auto& [k, v] : r.stageMs) stages[k].push_back(v);
  }
  const int samples = session.scene().samples.objectSamples;
  std::vector<BenchmarkRow> rows;
  for (auto& [k, v] : stages) rows.push_back(makeRow(caseName, k, samples, v));
  rows.push_back(makeRow(caseName, "overall", samples, overall));
  return rows;
}

}  // namespace

std::vector<BenchmarkRow> runSessionBenchmark(const ModelCatalog& catalog, int runs) {
  ARPLACE_REQUIRE(runs >= 1, "at least one run");
  const Scene scene = makeCaseStudyScene();
  std::vector<BenchmarkRow> rows;

  // A whole step: every stage recomputed on a warm session.
  {
    Session session(scene, catalog);
    std::vector<BenchmarkRow> more =
        measure("case_study_step", session, runs, [&](int) { session.invalidateAll(); });
    for (BenchmarkRow& row : more)
      if (row.step == "overall") {
        row.dissertationMs = 500.0;
        row.dissertationNote =
            "8.2: complex ARPlaces with many obstacles 'well below 500 milliseconds' (Matlab; a simple ARPlace "
            "40-50 ms, 8.1); plans for several objects need more ARPlaces, 'an option only used when there are "
            "sufficient computational resources' (7.5.2)";
      }
    rows.insert(rows.end(), more.begin(), more.end());
  }
  // The same from a new session: cold buffers (allocations, the travel-time planner's arena).
  {
    Session(scene, catalog).result();  // warm-up of the thread-local engines
    std::optional<Session> session;
    std::vector<double> overall;
    for (int run = 0; run < runs; ++run) {
      const auto start = Clock::now();
      session.emplace(scene, catalog);
      session->result();
      overall.push_back(msSince(start));
    }
    rows.push_back(makeRow("case_study_new_session", "overall", scene.samples.objectSamples, overall));
  }
  {
    Session session(scene, catalog);
    const Pose2 a = scene.robot.pose;
    const Pose2 b{a.x - 0.05, a.y, a.yaw};
    const auto more = measure("session_robot_moved", session, runs,
                              [&](int run) { session.moveRobot(run % 2 == 0 ? b : a); });
    rows.insert(rows.end(), more.begin(), more.end());
  }
  {
    Session session(scene, catalog);
    const Obstacle chair{"chair", Pose2{2.15, 1.85, 0.0}, 0.45, 0.45, Matrix2::Identity() * 0.0009};
    bool present = false;
    const auto more = measure("session_obstacle_added", session, runs, [&](int) {
      if (present)
        session.removeObstacle("chair");
      else
        session.addObstacle(chair);
      present = !present;
    });
    rows.insert(rows.end(), more.begin(), more.end());
  }
  {
    Session session(scene, catalog);
    const SceneObject& o = scene.objects[0];
    const Matrix3 sharper = Vector3(0.0004, 0.0004, 0.0).asDiagonal();
    const auto more = measure("session_object_estimate", session, runs, [&](int run) {
      session.setObjectEstimate(o.name, o.position, o.yaw, run % 2 == 0 ? sharper : o.covariance);
    });
    rows.insert(rows.end(), more.begin(), more.end());
  }
  return rows;
}

}  // namespace arplace

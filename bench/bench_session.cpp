// Google Benchmark of the incremental session (pipeline/session.hpp) on the chapter-7 case study
// (makeCaseStudyScene: the kitchen of scenes/case_study step 5, two objects with two types each,
// both arms, four edges, eight pieces of furniture, travel time, the two-object place, plans A-E).
// Issue 6's targets: a full step <= 5 ms on one core, a robot-only update <= 1 ms. Run:
//   ./build/bench/arplace_bench_session --benchmark_format=json
// The models are the shipped ones (models/catalog.yaml, found from this file's location, or the
// directory in $ARPLACE_MODELS); without them the synthetic in-code catalog (makeBenchCatalog).
#include "arplace/io/catalog_yaml.hpp"
#include "arplace/io/scene_yaml.hpp"
#include "arplace/pipeline/report.hpp"
#include "arplace/pipeline/session.hpp"
#include "fixtures/benchmark.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

namespace {

const arplace::ModelCatalog& catalog() {
  static const arplace::ModelCatalog c = [] {
    namespace fs = std::filesystem;
    const char* env = std::getenv("ARPLACE_MODELS");
    const fs::path dir = env != nullptr ? fs::path(env) : fs::path(__FILE__).parent_path().parent_path() / "models";
    if (fs::exists(dir / "catalog.yaml")) return arplace::io::loadCatalog(dir);
    return arplace::makeBenchCatalog();
  }();
  return c;
}

// Every stage recomputed on a warm session: a full step.
void caseStudyStep(benchmark::State& state) {
  const arplace::Scene scene = arplace::makeCaseStudyScene();
  arplace::Session session(scene, catalog());
  session.result();
  for (auto _ : state) {
    session.invalidateAll();
    const arplace::SessionResult& r = session.result();
    benchmark::DoNotOptimize(&r);
  }
  state.SetLabel("2 objects x 2 types x 2 arms x 4 edges, obstacles, travel time, plans A-E");
}

// A new session and its first result (cold buffers).
void caseStudyNewSession(benchmark::State& state) {
  const arplace::Scene scene = arplace::makeCaseStudyScene();
  arplace::Session(scene, catalog()).result();  // warm-up
  for (auto _ : state) {
    arplace::Session fresh(scene, catalog());
    const arplace::SessionResult& r = fresh.result();
    benchmark::DoNotOptimize(&r);
  }
}

// The robot moves by 5 cm back and forth: travel time, utilities and plans.
void robotMoved(benchmark::State& state) {
  const arplace::Scene scene = arplace::makeCaseStudyScene();
  arplace::Session session(scene, catalog());
  session.result();
  const arplace::Pose2 a = scene.robot.pose;
  const arplace::Pose2 b{a.x - 0.05, a.y, a.yaw};
  bool flip = false;
  for (auto _ : state) {
    session.moveRobot(flip ? a : b);
    flip = !flip;
    const arplace::SessionResult& r = session.result();
    benchmark::DoNotOptimize(&r);
  }
}

// A chair appears and disappears: obstacles, passability, travel time, utilities, plans.
void obstacleAdded(benchmark::State& state) {
  const arplace::Scene scene = arplace::makeCaseStudyScene();
  arplace::Session session(scene, catalog());
  session.result();
  const arplace::Obstacle chair{"chair", arplace::Pose2{2.15, 1.85, 0.0}, 0.45, 0.45,
                                arplace::Matrix2::Identity() * 0.0009};
  bool present = false;
  for (auto _ : state) {
    if (present)
      session.removeObstacle("chair");
    else
      session.addObstacle(chair);
    present = !present;
    const arplace::SessionResult& r = session.result();
    benchmark::DoNotOptimize(&r);
  }
}

// obj1's estimate alternates between two covariances: its ARPlace, the pair, utilities, plans.
void objectEstimate(benchmark::State& state) {
  const arplace::Scene scene = arplace::makeCaseStudyScene();
  arplace::Session session(scene, catalog());
  session.result();
  const arplace::SceneObject& o = scene.objects[0];
  const arplace::Matrix3 sharper = arplace::Vector3(0.0004, 0.0004, 0.0).asDiagonal();
  bool flip = false;
  for (auto _ : state) {
    session.setObjectEstimate(o.name, o.position, o.yaw, flip ? o.covariance : sharper);
    flip = !flip;
    const arplace::SessionResult& r = session.result();
    benchmark::DoNotOptimize(&r);
  }
}

}  // namespace

// The one-shot query of the shipped kitchen (scenes/kitchen.scene.yaml), no diagnosis: the C++
// side of the Python module's overhead (bench/python_overhead.py times arplace.query on the same).
void kitchenSceneQuery(benchmark::State& state, const std::string& object) {
  namespace fs = std::filesystem;
  const arplace::Scene scene =
      arplace::io::loadScene(fs::path(__FILE__).parent_path().parent_path() / "scenes" / "kitchen.scene.yaml");
  arplace::AnswerOptions options;
  options.diagnose = false;
  for (auto _ : state) {
    const arplace::QueryAnswer a = arplace::answerQuery(scene, catalog(), {object}, arplace::sceneGridGeometry(scene), options);
    benchmark::DoNotOptimize(&a);
  }
  state.SetLabel("scenes/kitchen.scene.yaml, " + object + ", no diagnosis");
}

BENCHMARK_CAPTURE(kitchenSceneQuery, cup1, std::string("cup1"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(kitchenSceneQuery, obj2, std::string("obj2"))->Unit(benchmark::kMicrosecond);
BENCHMARK(caseStudyStep)->Unit(benchmark::kMillisecond);
BENCHMARK(caseStudyNewSession)->Unit(benchmark::kMillisecond);
BENCHMARK(robotMoved)->Unit(benchmark::kMillisecond);
BENCHMARK(obstacleAdded)->Unit(benchmark::kMillisecond);
BENCHMARK(objectEstimate)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

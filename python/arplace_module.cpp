// The Python module `arplace` (docs/python.md): scenes, catalogs, one-shot queries with numpy views
// of the engine's grids, sessions, travel time, learning and gathering. An adapter over the core,
// io, sim and learn: it computes nothing itself.
//
// Conventions of the bindings:
//  - every computation runs with the GIL released (several Python threads may query at once; a
//    Session serialises its own calls with a mutex);
//  - grids of a query result are read-only numpy views of the result's buffers (no copy; the array
//    keeps the result alive); grids of a session are copies (the session re-uses its buffers);
//  - the reports are the JSON of the command line (io/result_json.hpp) as Python objects;
//  - arplace::InvalidInput, ModelError and Error become arplace.InvalidInput, ModelError and Error
//    with the command line's messages.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "arplace/base/error.hpp"
#include "arplace/base/parallel.hpp"
#include "arplace/eval/config.hpp"
#include "arplace/eval/report.hpp"
#include "arplace/eval/study.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/catalog_yaml.hpp"
#include "arplace/io/experience_store.hpp"
#include "arplace/io/gsm_json.hpp"
#include "arplace/io/result_json.hpp"
#include "arplace/io/robot_yaml.hpp"
#include "arplace/io/scene_yaml.hpp"
#include "arplace/io/strict_yaml.hpp"
#include "arplace/learn/learner.hpp"
#include "arplace/pipeline/report.hpp"
#include "arplace/pipeline/session.hpp"
#include "arplace/place/obstacles.hpp"
#include "arplace/sim/capability_map.hpp"
#include "arplace/sim/capability_map_file.hpp"
#include "arplace/sim/gather.hpp"
#include "arplace/sim/gather_config.hpp"
#include "arplace/sim/runner_config.hpp"
#include "arplace/utility/passability.hpp"
#include "arplace/utility/travel_time.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace arplace::python {
namespace {

// What the errors of the bindings' own argument checks name as their source.
constexpr const char* kSource = "arplace (Python)";
// Nesting of a scene dictionary (the scene format nests at most four levels).
constexpr int kMaxDictDepth = 32;

// ---- scenes and catalogs --------------------------------------------------------------------

/// A scene with the path its relative file names (models, map.file) are resolved against.
struct PyScene {
  Scene scene;
  fs::path path;
};

struct PyCatalog {
  ModelCatalog catalog;
  fs::path directory;
};

/// A Generalized Success Model (docs/design.md §3) and where it came from.
struct PyModel {
  GeneralizedSuccessModel model;
  std::string source;
};

// A Python value as YAML for the scene parser: strings always double-quoted (so a quoted number
// stays an error, as in a file), numbers in Python's shortest round-trip form.
void emitYaml(YAML::Emitter& out, py::handle value, const std::string& field, int depth) {
  if (depth > kMaxDictDepth)
    throw InvalidInput(kSource, field, "nested deeper than " + std::to_string(kMaxDictDepth) + " levels");
  if (value.is_none()) {
    out << YAML::Null;
  } else if (py::isinstance<py::bool_>(value)) {
    out << (value.cast<bool>() ? "true" : "false");
  } else if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) {
    out << py::repr(value).cast<std::string>();
  } else if (py::isinstance<py::str>(value)) {
    out << YAML::DoubleQuoted << value.cast<std::string>();
  } else if (py::isinstance<py::dict>(value)) {
    out << YAML::BeginMap;
    for (const auto& [k, v] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k))
        throw InvalidInput(kSource, field, "keys must be strings, got " + py::repr(k).cast<std::string>());
      const std::string key = k.cast<std::string>();
      out << YAML::Key << key << YAML::Value;
      emitYaml(out, v, field.empty() ? key : field + "." + key, depth + 1);
    }
    out << YAML::EndMap;
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    out << YAML::Flow << YAML::BeginSeq;
    int i = 0;
    for (py::handle item : value) emitYaml(out, item, field + "[" + std::to_string(i++) + "]", depth + 1);
    out << YAML::EndSeq;
  } else if (py::hasattr(value, "tolist")) {  // numpy arrays and scalars
    emitYaml(out, value.attr("tolist")(), field, depth);
  } else {
    throw InvalidInput(
        kSource, field.empty() ? "scene" : field,
        "cannot be given as " + py::str(py::type::of(value).attr("__name__")).cast<std::string>());
  }
}

PyScene sceneFromDict(const py::dict& d, const std::optional<std::string>& path) {
  YAML::Emitter out;
  emitYaml(out, d, "", 0);
  const fs::path at = path ? fs::path(*path) : fs::current_path() / "scene.yaml";
  std::string text = out.c_str();
  py::gil_scoped_release release;
  return PyScene{io::parseSceneAt(text, at), at};
}

// Catalog.from_dict: the catalog's fields as YAML for the same parser (buildCatalog), with the
// Model objects among `grasps` replaced by entries that name them; an entry that is a string is a
// model file relative to `path`'s directory.
PyCatalog catalogFromDict(const py::dict& d, const std::optional<std::string>& path) {
  const fs::path at = path ? fs::path(*path) : fs::current_path() / "catalog.yaml";
  py::dict copy = d.attr("copy")();                     // shallow: the caller's dict is not changed
  std::map<std::string, GeneralizedSuccessModel> held;  // entry -> model
  if (copy.contains("grasps") && py::isinstance<py::dict>(copy["grasps"])) {
    py::dict grasps;
    for (const auto& [g, arms] : copy["grasps"].cast<py::dict>()) {
      if (!py::isinstance<py::dict>(arms)) {
        grasps[g] = arms;
        continue;
      }
      py::dict entries;
      for (const auto& [a, m] : arms.cast<py::dict>()) {
        if (py::isinstance<PyModel>(m)) {
          const std::string entry =
              "<model " + py::str(g).cast<std::string>() + "/" + py::str(a).cast<std::string>() + ">";
          held.emplace(entry, m.cast<const PyModel&>().model);
          entries[a] = py::str(entry);
        } else {
          entries[a] = m;
        }
      }
      grasps[g] = entries;
    }
    copy["grasps"] = grasps;
  }
  YAML::Emitter out;
  emitYaml(out, copy, "", 0);
  const std::string text = out.c_str();
  py::gil_scoped_release release;
  ModelCatalog c =
      io::buildCatalog(text, at.string(), [&](const std::string&, Arm, const std::string& entry) {
        const auto it = held.find(entry);
        if (it != held.end()) return std::pair<GeneralizedSuccessModel, std::string>(it->second, entry);
        const fs::path file = at.parent_path() / entry;
        return std::pair<GeneralizedSuccessModel, std::string>(io::loadModel(file), file.string());
      });
  return PyCatalog{std::move(c), at.parent_path()};
}

std::vector<std::string> objectNames(const Scene& scene) {
  std::vector<std::string> names;
  for (const SceneObject& o : scene.objects) names.push_back(o.name);
  return names;
}

py::dict geometryDict(const GridGeometry& g) {
  py::dict d;
  d["origin"] = py::make_tuple(g.origin.x(), g.origin.y());
  d["resolution"] = g.resolution;
  d["width"] = g.width;
  d["height"] = g.height;
  return d;
}

// ---- arguments -------------------------------------------------------------------------------

// A Python value cast to T; a value of another type is InvalidInput naming the field.
template <class T>
T castField(py::handle v, const std::string& field, const char* expected) {
  try {
    return py::cast<T>(v);
  } catch (const py::cast_error&) {
    throw InvalidInput(kSource, field,
                       std::string("expected ") + expected + ", got " + py::repr(v).cast<std::string>());
  }
}

// The items of a list or tuple (not of a string or a dict).
std::vector<py::handle> sequence(py::handle v, const std::string& field) {
  if (!py::isinstance<py::list>(v) && !py::isinstance<py::tuple>(v))
    throw InvalidInput(kSource, field, "expected a list, got " + py::repr(v).cast<std::string>());
  std::vector<py::handle> items;
  for (py::handle item : v) items.push_back(item);
  return items;
}

std::vector<std::vector<double>> matrixRows(py::handle v, const std::string& field) {
  return castField<std::vector<std::vector<double>>>(v, field, "a matrix (a list of rows of numbers)");
}

// `jobs=` of the long calls: 1 to kMaxJobs worker threads.
void requireJobs(int jobs) {
  if (jobs < 1 || jobs > kMaxJobs)
    throw InvalidInput(kSource, "jobs", "must be in [1, " + std::to_string(kMaxJobs) + "]");
}

// ---- grids as numpy --------------------------------------------------------------------------

// A read-only (height, width) float32 view of `grid`'s cells (row 0 at the grid origin, the
// --grid layout) that keeps `owner` alive; None for an empty grid.
py::object view(const Grid& grid, py::handle owner) {
  if (grid.data().empty()) return py::none();
  const GridGeometry& g = grid.geometry();
  const auto h = static_cast<py::ssize_t>(g.height), w = static_cast<py::ssize_t>(g.width);
  py::array_t<float> a({h, w},
                       {w * static_cast<py::ssize_t>(sizeof(float)), static_cast<py::ssize_t>(sizeof(float))},
                       grid.data().data(), owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

// A session's grid copied while the GIL is released (the session re-uses its buffers); toArray
// makes the writable numpy array once the GIL is held again.
struct Cells {
  std::vector<float> values;
  GridGeometry geometry;
};

Cells cellsOf(const Grid& g) { return {std::vector<float>(g.data().begin(), g.data().end()), g.geometry()}; }

py::object toArray(const Cells& cells) {
  if (cells.values.empty()) return py::none();
  py::array_t<float> a(
      {static_cast<py::ssize_t>(cells.geometry.height), static_cast<py::ssize_t>(cells.geometry.width)});
  std::copy(cells.values.begin(), cells.values.end(), a.mutable_data());
  return a;
}

py::object fromJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// ---- queries ---------------------------------------------------------------------------------

struct PyQueryResult {
  QueryAnswer answer;
  py::object report;  // the query JSON as Python objects, made on first use
};

const py::object& reportOf(PyQueryResult& r) {
  if (!r.report) r.report = fromJson(io::queryReportToJson(r.answer.report));
  return r.report;
}

std::vector<std::string> queriedObjects(const PyScene& s, const std::optional<std::string>& object,
                                        const std::optional<std::vector<std::string>>& objects) {
  if (object && objects) throw InvalidInput(kSource, "object/objects", "give one of them, not both");
  if (objects) {
    if (objects->size() != 2)
      throw InvalidInput(kSource, "objects",
                         "expected two object names, got " + std::to_string(objects->size()));
    return *objects;
  }
  if (object) return {*object};
  if (s.scene.objects.size() == 1) return {s.scene.objects.front().name};
  std::string list;
  for (const std::string& n : objectNames(s.scene)) list += (list.empty() ? "" : ", ") + n;
  throw InvalidInput(s.path.string(), "objects", "object=NAME is required, the scene has: " + list);
}

// The catalog given, else the one of the scene's models directory, loaded into `loaded`.
const ModelCatalog& catalogFor(const PyScene& s, const PyCatalog* catalog,
                               std::optional<ModelCatalog>& loaded) {
  if (catalog != nullptr) return catalog->catalog;
  loaded = io::loadCatalog(io::modelsDirectory(s.scene, s.path));
  return *loaded;
}

std::unique_ptr<PyQueryResult> query(const PyScene& s, const std::optional<std::string>& object,
                                     const std::optional<std::vector<std::string>>& objects,
                                     const PyCatalog* catalog, bool diagnose, bool layers, bool plans,
                                     bool completeTravel, double repellerRadius) {
  const std::vector<std::string> names = queriedObjects(s, object, objects);
  if (!(repellerRadius >= kMinRepellerRadius && repellerRadius <= kMaxRepellerRadius))
    throw InvalidInput(kSource, "repeller_radius",
                       "must be in [" + io::yaml::formatNumber(kMinRepellerRadius) + ", " +
                           io::yaml::formatNumber(kMaxRepellerRadius) + "] m, got " +
                           io::yaml::formatNumber(repellerRadius));
  auto out = std::make_unique<PyQueryResult>();
  py::gil_scoped_release release;
  AnswerOptions options;
  options.diagnose = diagnose;
  options.keepLayers = layers;
  options.plans = plans;
  options.completeTravel = completeTravel || layers;
  options.repellerOptions.radius = repellerRadius;
  std::optional<ModelCatalog> loaded;
  out->answer =
      answerQuery(s.scene, catalogFor(s, catalog, loaded), names, sceneGridGeometry(s.scene), options);
  return out;
}

// ---- travel time ----------------------------------------------------------------------------

/// The robot's travel-time field over a scene's grid (dissertation 6.2.3; `arplace traveltime`).
struct PyTravelTime {
  TravelTimeField field;
};

py::dict costDict(const TravelCost& c) {
  py::dict d;
  d["reachable"] = c.reachable();
  d["seconds"] = c.reachable() ? py::object(py::float_(c.seconds)) : py::none();
  d["metres"] = c.reachable() ? py::object(py::float_(c.metres)) : py::none();
  d["radians"] = c.reachable() ? py::object(py::float_(c.radians)) : py::none();
  return d;
}

std::unique_ptr<PyTravelTime> travelTime(const PyScene& s, const PyCatalog* catalog, double speed,
                                         double turnSpeed) {
  MotionModel model;
  model.forwardSpeed = model.backwardSpeed = speed;
  model.turnLeftSpeed = model.turnRightSpeed = turnSpeed;
  auto out = std::make_unique<PyTravelTime>();
  py::gil_scoped_release release;
  validateMotionModel(model, kSource);
  // Only the robot's radius is needed: without a catalog its catalog.yaml is read, not its models.
  double radius = 0.0;
  if (catalog != nullptr) {
    radius = catalog->catalog.robotRadius;
  } else {
    const fs::path file = io::modelsDirectory(s.scene, s.path) / "catalog.yaml";
    radius = io::parseCatalog(io::readFile(file), file.string(), nullptr).robotRadius;
  }
  const GridGeometry world = sceneGridGeometry(s.scene);
  if (!world.cellOf(s.scene.robot.pose.translation()))
    throw InvalidInput(s.path.string(), "robot.pose", "outside the scene's grid");
  TravelTimePlanner planner;
  planner.compute(blockedCells(s.scene, world, radius), s.scene.robot.pose, model, out->field);
  return out;
}

// ---- learning -------------------------------------------------------------------------------

/// What learn() returns: the model and how well it explains its experience (3.3-3.5).
struct PyLearnResult {
  PyModel model;
  LearnEvaluation evaluation;
  std::vector<StepTiming> timings;
  int poses = 0, boundaries = 0, rows = 0;
  bool evaluated = false;
};

std::unique_ptr<PyLearnResult> learn(const std::string& store, const std::string& grasp,
                                     const std::string& arm, const std::string& robot, double energy,
                                     std::uint64_t seed, int jobs, bool evaluate,
                                     std::optional<bool> orientationFree) {
  const std::optional<Arm> a = armFromString(arm);
  if (!a) throw InvalidInput(kSource, "arm", "expected 'right' or 'left', got '" + arm + "'");
  if (grasp.empty()) throw InvalidInput(kSource, "grasp", "must not be empty");
  if (!(energy > 0.0 && energy <= 1.0))
    throw InvalidInput(kSource, "energy", "must be in (0, 1], got " + io::yaml::formatNumber(energy));
  if (jobs < 0 || jobs > kMaxJobs)
    throw InvalidInput(kSource, "jobs", "must be in [0, " + std::to_string(kMaxJobs) + "] (0: every core)");
  LearnOptions options;
  options.grasp = grasp;
  options.arm = *a;
  options.robot = robot;
  options.orientationFree = orientationFree.value_or(grasp == "top");  // the command line's default
  options.energy = energy;
  options.seed = seed;
  options.jobs = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.evaluate = evaluate;
  options.source = store;
  auto out = std::make_unique<PyLearnResult>();
  py::gil_scoped_release release;
  const std::vector<Experience> rows = io::readExperience(store, grasp, *a);
  LearnResult r = learnModel(rows, options);
  out->model = PyModel{std::move(r.model), store};
  out->evaluation = r.evaluation;
  out->timings = r.timings;
  out->poses = static_cast<int>(r.poses.size());
  for (const PoseResult& p : r.poses) out->boundaries += p.boundary.found ? 1 : 0;
  out->rows = r.rows;
  out->evaluated = evaluate;
  return out;
}

// ---- gathering ------------------------------------------------------------------------------

// `arplace gather` from Python. The progress callback (and, without one, a check for signals) runs
// on the calling thread between episodes with the GIL held; an exception it raises, or Ctrl-C,
// stops the gathering after committing the rows finished so far (the next gather resumes there).
py::dict gatherPy(const std::string& configPath, const std::string& storePath, int jobs, long limit,
                  std::optional<std::pair<int, int>> shard, const py::object& progress, double interval) {
  requireJobs(jobs);
  if (limit < 0 || limit > kMaxGatherLimit)
    throw InvalidInput(kSource, "limit", "must be in [0, " + std::to_string(kMaxGatherLimit) + "]");
  if (!(interval >= 0.0 && interval <= 3600.0))
    throw InvalidInput(kSource, "progress_interval", "must be in [0, 3600] s");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw InvalidInput(kSource, "progress", "must be callable or None");
  GatherOptions options;
  options.jobs = jobs;
  options.limit = limit;
  if (shard) {
    if (!(shard->second >= 1 && shard->first >= 0 && shard->first < shard->second))
      throw InvalidInput(kSource, "shard", "expected (index, count) with 0 <= index < count");
    options.shard = GatherShard{shard->first, shard->second};
  }
  options.progressIntervalS = progress.is_none() ? std::min(interval, 0.2) : interval;
  options.progress = [&progress](const GatherProgress& p) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (progress.is_none()) return;
    py::dict d;
    d["done"] = p.done;
    d["total"] = p.total;
    d["elapsed_s"] = p.elapsedS;
    d["rate_per_s"] = p.ratePerS;
    d["eta_s"] = p.etaS >= 0.0 ? py::object(py::float_(p.etaS)) : py::none();
    progress(d);
  };
  GatherSummary summary;
  long rows = 0;
  {
    py::gil_scoped_release release;
    const io::GatherConfig config = io::loadGatherConfig(configPath);
    const RobotDescription robot = io::loadRobot(config.robot);
    const std::vector<std::unique_ptr<Prefilter>> owned = io::makePrefilters(config, robot, configPath);
    std::vector<const Prefilter*> prefilters;
    for (const auto& f : owned) prefilters.push_back(f.get());
    const EpisodeRunnerFactory factory = makeRunnerFactory(config, robot);
    io::ExperienceStore store(storePath);
    summary = gather(config.plan, factory, prefilters, store, options);
    rows = store.count();
  }
  py::dict d = fromJson(gatherSummaryJson(summary));
  d["store_rows"] = rows;
  return d;
}

// ---- episodes -------------------------------------------------------------------------------

/// The episode runner of a gathering configuration (its robot, runner, grasp, arm and object):
/// one navigate-reach-grasp-lift episode per call (3.2). Not thread-safe in C++, so calls are
/// serialised.
class PyEpisodeRunner {
 public:
  explicit PyEpisodeRunner(const std::string& configPath) {
    py::gil_scoped_release release;
    config_ = io::loadGatherConfig(configPath);
    const RobotDescription robot = io::loadRobot(config_.robot);
    io::requireArm(robot, config_.plan.arm, config_.robot.string());
    runner_ = makeRunnerFactory(config_, robot)();
  }

  py::dict run(double objDx, double objDpsi, double robDx, double robDy, double robDpsi, std::uint64_t seed) {
    for (const auto& [v, field] :
         {std::pair{objDx, "obj_dx"}, std::pair{objDpsi, "obj_dpsi"}, std::pair{robDx, "rob_dx"},
          std::pair{robDy, "rob_dy"}, std::pair{robDpsi, "rob_dpsi"}})
      if (!std::isfinite(v)) throw InvalidInput(kSource, field, "must be finite");
    EpisodeRequest r;
    r.grasp = config_.plan.grasp;
    r.object = config_.plan.object;
    r.arm = config_.plan.arm;
    r.objDx = objDx;
    r.objDpsi = objDpsi;
    r.robDx = robDx;
    r.robDy = robDy;
    r.robDpsi = robDpsi;
    r.seed = seed;
    EpisodeResult result;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(mutex_);
      result = runner_->run(r);
    }
    py::dict d;
    d["outcome"] = std::string(toString(result.outcome));
    d["reason"] = result.reason;
    d["duration_s"] = result.durationS;
    return d;
  }

  py::dict task() const {
    py::dict d;
    d["grasp"] = config_.plan.grasp;
    d["object"] = config_.plan.object;
    d["arm"] = std::string(toString(config_.plan.arm));
    d["runner"] = std::string(toString(config_.runner));
    return d;
  }

 private:
  io::GatherConfig config_;
  std::unique_ptr<EpisodeRunner> runner_;
  std::mutex mutex_;
};

// ---- evaluation -------------------------------------------------------------------------------

// `arplace evaluate` from Python: the configured studies (or `studies`), then report.md,
// summary.json and the pictures in `out` (made if missing); returns summary.json. progress(study,
// done, total) after each work unit, serialised, with the GIL; an exception from it or Ctrl-C
// stops the study once its running units are done, and nothing is written.
py::object evaluatePy(const std::string& configPath, const std::string& out, int jobs,
                      const std::optional<std::vector<std::string>>& studies, const py::object& progress) {
  requireJobs(jobs);
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw InvalidInput(kSource, "progress", "must be callable or None");
  std::string summary;
  {
    py::gil_scoped_release release;
    EvaluationConfig config = loadEvaluationConfig(configPath);
    if (studies) selectStudies(config, *studies, configPath, "studies");
    const EvaluationSetup setup = prepareEvaluation(config);
    EvaluationResults all;
    for (const Study* study : evaluationStudies()) {
      if (!study->configured(setup.config)) continue;
      StudyRunOptions options;
      options.jobs = jobs;
      const std::string name(study->name());
      options.progress = [&progress, name](long done, long total) {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!progress.is_none()) progress(name, done, total);
      };
      study->run(setup, options, all);
    }
    io::createOutputDirectory(out, "out");
    writeEvaluationOutputs(out, setup, all);
    summary = evaluationSummaryJson(setup, all);
  }
  return fromJson(summary);
}

// ---- capability maps --------------------------------------------------------------------------

/// An arm's capability map (3.2.2, docs/capability-map.md): which tool poses around the base the
/// arm reaches, per voxel, approach direction and roll.
struct PyCapabilityMap {
  CapabilityMap map;
};

Eigen::Vector3d tripleFrom(py::handle v, const std::string& field) {
  const auto seq = castField<std::vector<double>>(v, field, "three numbers");
  if (seq.size() != 3)
    throw InvalidInput(kSource, field, "expected three numbers, got " + std::to_string(seq.size()));
  return Eigen::Vector3d(seq[0], seq[1], seq[2]);
}

std::unique_ptr<PyCapabilityMap> buildCapabilityMapPy(const std::string& robotPath, const std::string& arm,
                                                      double voxel, int directions, int rolls, int jobs,
                                                      std::uint64_t seed, int restarts,
                                                      const py::object& progress) {
  const std::optional<Arm> side = armFromString(arm);
  if (!side) throw InvalidInput(kSource, "arm", "expected 'right' or 'left', got '" + arm + "'");
  requireJobs(jobs);
  if (restarts < 0 || restarts > kMaxIkRestarts)
    throw InvalidInput(kSource, "restarts", "must be in [0, " + std::to_string(kMaxIkRestarts) + "]");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw InvalidInput(kSource, "progress", "must be callable or None");
  CapabilityMapOptions options;
  options.voxelSize = voxel;
  options.directions = directions;
  options.rolls = rolls;
  options.jobs = jobs;
  options.seed = seed;
  options.restarts = restarts;
  // After each (direction, roll) unit, from the worker that finished it, one call at a time: with
  // the GIL, a check for Ctrl-C; an exception stops the build once the running units are done.
  options.progress = [&progress](std::size_t done, std::size_t total) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none()) progress(done, total);
  };
  py::gil_scoped_release release;
  const RobotDescription robot = io::loadRobot(robotPath);
  return std::make_unique<PyCapabilityMap>(
      PyCapabilityMap{buildCapabilityMap(io::requireArm(robot, *side, robotPath), robot.name, options)});
}

// ---- sessions --------------------------------------------------------------------------------

Pose2 poseFrom(py::handle v, const std::string& field) {
  const auto seq = castField<std::vector<double>>(v, field, "(x, y, yaw)");
  if (seq.size() != 3)
    throw InvalidInput(kSource, field,
                       "expected (x, y, yaw), got " + std::to_string(seq.size()) + " numbers");
  return Pose2{seq[0], seq[1], seq[2]};
}

Vector2 pointFrom(py::handle v, const std::string& field) {
  const auto seq = castField<std::vector<double>>(v, field, "(x, y)");
  if (seq.size() != 2)
    throw InvalidInput(kSource, field, "expected (x, y), got " + std::to_string(seq.size()) + " numbers");
  return Vector2(seq[0], seq[1]);
}

// A square matrix of size 2 or 3 as a 3x3 (a 2x2 has zero yaw entries, as in the scene file).
Matrix3 covarianceFrom(py::handle v, const std::string& field, bool allowTwo) {
  const auto rows = matrixRows(
      py::hasattr(v, "tolist") ? v.attr("tolist")() : py::reinterpret_borrow<py::object>(v), field);
  const std::size_t n = rows.size();
  const bool square = std::all_of(rows.begin(), rows.end(), [&](const auto& r) { return r.size() == n; });
  if (!square || !(n == 3 || (allowTwo && n == 2)))
    throw InvalidInput(kSource, field, allowTwo ? "expected a 2x2 or 3x3 matrix" : "expected a 3x3 matrix");
  Matrix3 m = Matrix3::Zero();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) m(static_cast<int>(i), static_cast<int>(j)) = rows[i][j];
  return m;
}

Matrix2 covariance2From(py::handle v, const std::string& field) {
  const auto rows = matrixRows(
      py::hasattr(v, "tolist") ? v.attr("tolist")() : py::reinterpret_borrow<py::object>(v), field);
  if (rows.size() != 2 || rows[0].size() != 2 || rows[1].size() != 2)
    throw InvalidInput(kSource, field, "expected a 2x2 matrix");
  Matrix2 m;
  m << rows[0][0], rows[0][1], rows[1][0], rows[1][1];
  return m;
}

template <class T>
T* findNamed(std::vector<T>& items, const std::string& name) {
  for (T& t : items)
    if (t.name == name) return &t;
  return nullptr;
}

class PySession {
  // Runs f with the GIL released and the session locked.
  template <class F>
  auto locked(F&& f) {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    return f();
  }

 public:
  PySession(const PyScene& s, const PyCatalog* catalog, std::optional<std::vector<std::string>> places,
            std::optional<std::vector<std::string>> pair, bool completeTravel)
      : path_(s.path) {
    std::optional<ModelCatalog> loaded;
    const ModelCatalog& c = catalogFor(s, catalog, loaded);
    SessionOptions options;
    options.places = std::move(places);
    if (pair) {
      if (pair->size() != 2) throw InvalidInput(kSource, "pair", "expected two object names");
      options.pair = std::move(*pair);
    }
    options.completeTravel = completeTravel;
    py::gil_scoped_release release;
    session_ = std::make_unique<Session>(s.scene, c, std::move(options));
  }

  // Every change is made to a copy of the belief, then applied at once (Session::applyScene): a
  // bad field changes nothing. The session stays locked from the copy to the change, so that
  // updates from several threads are not lost (the mutex is only ever waited for without the GIL).
  void update(const py::kwargs& changes) {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(mutex_);
    Scene next = session_->scene();
    {
      py::gil_scoped_acquire gil;
      applyChanges(next, changes);
    }
    session_->applyScene(next);
  }

  py::object result() {
    std::string text = locked([&] { return io::sessionResultToJson(session_->result()); });
    return fromJson(text);
  }

  py::object grid(const std::optional<std::string>& object) {
    return toArray(locked([&] {
      requirePair(object);
      session_->result();
      return cellsOf(object ? session_->combined(*object) : session_->pairCombined());
    }));
  }

  py::object utility(const std::optional<std::string>& object) {
    return toArray(locked([&] {
      requirePair(object);
      session_->result();
      return cellsOf(object ? session_->utility(*object) : session_->pairUtility());
    }));
  }

  PyScene scene() {
    return locked([&] { return PyScene{session_->scene(), path_}; });
  }
  py::dict world() {
    const GridGeometry g = locked([&] { return session_->world(); });
    return geometryDict(g);
  }

 private:
  static void applyChanges(Scene& next, const py::kwargs& changes) {
    for (const auto& [k, v] : changes) {
      const std::string key = k.cast<std::string>();
      if (key == "robot_pose") {
        next.robot.pose = poseFrom(v, key);
      } else if (key == "robot_covariance") {
        next.robot.covariance = covarianceFrom(v, key, true);
      } else if (key == "objects") {
        for (const auto& [name, fields] : castField<py::dict>(v, key, "a dict"))
          updateObject(next, castField<std::string>(name, key, "object names"),
                       castField<py::dict>(fields, key, "a dict"));
      } else if (key == "add_obstacles") {
        for (py::handle o : sequence(v, key))
          next.obstacles.push_back(obstacleFrom(castField<py::dict>(o, key, "a dict")));
      } else if (key == "remove_obstacles") {
        for (py::handle o : sequence(v, key)) {
          const std::string name = castField<std::string>(o, key, "a name");
          const auto it = std::find_if(next.obstacles.begin(), next.obstacles.end(),
                                       [&](const Obstacle& x) { return x.name == name; });
          if (it == next.obstacles.end())
            throw InvalidInput(kSource, "remove_obstacles", "no obstacle named '" + name + "'");
          next.obstacles.erase(it);
        }
      } else if (key == "move_obstacles") {
        for (const auto& [name, pose] : castField<py::dict>(v, key, "a dict")) {
          const std::string n = castField<std::string>(name, key, "obstacle names");
          Obstacle* o = findNamed(next.obstacles, n);
          if (o == nullptr) throw InvalidInput(kSource, "move_obstacles", "no obstacle named '" + n + "'");
          o->pose = poseFrom(pose, "move_obstacles." + o->name);
        }
      } else if (key == "failures") {
        for (py::handle f : sequence(v, key)) next.failures.push_back(pointFrom(f, key));
      } else if (key == "clear_failures") {
        if (castField<bool>(v, key, "True or False")) next.failures.clear();
      } else if (key == "scene") {
        next = castField<const PyScene&>(v, key, "an arplace.Scene").scene;
      } else {
        throw InvalidInput(kSource, key,
                           "unknown update; known: robot_pose, robot_covariance, objects, add_obstacles, "
                           "remove_obstacles, move_obstacles, failures, clear_failures, scene");
      }
    }
  }

  void requirePair(const std::optional<std::string>& object) const {
    if (!object && session_->pairObjects().empty())
      throw InvalidInput(kSource, "object", "the session has no pair: name an object");
  }

  static void updateObject(Scene& next, const std::string& name, const py::dict& fields) {
    SceneObject* o = findNamed(next.objects, name);
    if (o == nullptr) throw InvalidInput(kSource, "objects", "no object named '" + name + "'");
    for (const auto& [k, v] : fields) {
      const std::string key = castField<std::string>(k, "objects." + name, "field names");
      const std::string field = "objects." + name + "." + key;
      if (key == "position") {
        o->position = pointFrom(v, field);
      } else if (key == "yaw") {
        o->yaw = v.is_none() ? std::nullopt
                             : std::optional<double>(castField<double>(v, field, "a number or None"));
      } else if (key == "covariance") {
        o->covariance = covarianceFrom(v, field, true);
      } else if (key == "types") {
        o->types.clear();
        for (const auto& [t, p] : castField<py::dict>(v, field, "a dict type -> probability"))
          o->types.emplace_back(castField<std::string>(t, field, "a type name"),
                                castField<double>(p, field, "a number"));
      } else {
        throw InvalidInput(kSource, field, "unknown field; known: position, yaw, covariance, types");
      }
    }
  }

  static Obstacle obstacleFrom(const py::dict& d) {
    Obstacle o;
    for (const auto& [k, v] : d) {
      const std::string key = castField<std::string>(k, "add_obstacles", "field names");
      if (key == "name")
        o.name = castField<std::string>(v, "add_obstacles.name", "a name");
      else if (key == "pose")
        o.pose = poseFrom(v, "add_obstacles.pose");
      else if (key == "length")
        o.length = castField<double>(v, "add_obstacles.length", "a number [m]");
      else if (key == "width")
        o.width = castField<double>(v, "add_obstacles.width", "a number [m]");
      else if (key == "covariance")
        o.covariance = covariance2From(v, "add_obstacles.covariance");
      else
        throw InvalidInput(kSource, "add_obstacles." + key,
                           "unknown field; known: name, pose, length, width, covariance");
    }
    if (o.name.empty()) throw InvalidInput(kSource, "add_obstacles.name", "every obstacle needs a name");
    return o;
  }

  std::unique_ptr<Session> session_;
  fs::path path_;
  std::mutex mutex_;
};

}  // namespace
}  // namespace arplace::python

PYBIND11_MODULE(_arplace, m) {
  using namespace arplace;
  using namespace arplace::python;
  m.doc() =
      "ARPlace: where a mobile manipulator should stand so that its next grasp succeeds (docs/python.md)";

  // Errors, with the command line's messages (exit 2: InvalidInput, exit 3: ModelError).
  static py::exception<Error> error(m, "Error");
  static py::exception<InvalidInput> invalid(m, "InvalidInput", error.ptr());
  static py::exception<ModelError> model(m, "ModelError", error.ptr());
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      invalid(e.what());
    } catch (const ModelError& e) {
      model(e.what());
    } catch (const Error& e) {
      error(e.what());
    } catch (const PreconditionError& e) {
      error((std::string("internal error: ") + e.what()).c_str());
    }
  });

  py::class_<PyScene>(m, "Scene",
                      "A scene (docs/design.md §4): robot estimate, tables, obstacles, objects, map.")
      .def_static(
          "from_dict", &sceneFromDict, py::arg("scene"), py::arg("path") = py::none(),
          "A scene from a dict with the fields of a *.scene.yaml file, validated by the same code with "
          "the same messages. `path` stands for the file: relative `models` and `map.file` are resolved "
          "against its directory (default: ./scene.yaml).")
      .def_property_readonly(
          "objects", [](const PyScene& s) { return objectNames(s.scene); },
          "the object names, in scene order")
      .def_property_readonly(
          "robot_pose",
          [](const PyScene& s) {
            const Pose2& p = s.scene.robot.pose;
            return py::make_tuple(p.x, p.y, p.yaw);
          },
          "the robot's mean pose (x, y, yaw) [m, rad] in W")
      .def_property_readonly(
          "shapes",
          [](const PyScene& s) {
            py::list out;
            for (const ObstacleShape& shape : sceneObstacleShapes(s.scene)) {
              py::list outline;
              for (const Vector2& v : shape.outline) outline.append(py::make_tuple(v.x(), v.y()));
              py::dict d;
              d["name"] = shape.name;
              d["outline"] = outline;
              out.append(d);
            }
            return out;
          },
          "every table, then every obstacle: name ('tables[0] kitchen_table') and outline, counter-clockwise "
          "(x, y) [m] in W at the mean pose")
      .def_property_readonly(
          "path", [](const PyScene& s) { return s.path.string(); },
          "the file the scene was read from (or stands for)")
      .def_property_readonly(
          "grid", [](const PyScene& s) { return geometryDict(sceneGridGeometry(s.scene)); },
          "the world grid of a query: origin (x, y) [m] of cell (0, 0)'s corner, resolution [m], "
          "width, height [cells]")
      .def_property_readonly("models_directory",
                             [](const PyScene& s) { return io::modelsDirectory(s.scene, s.path).string(); })
      .def(
          "to_yaml", [](const PyScene& s) { return io::sceneToYaml(s.scene); },
          "the scene as *.scene.yaml text (read back to an equal scene)")
      .def("__repr__", [](const PyScene& s) {
        return "<arplace.Scene " + s.path.string() + ": " + std::to_string(s.scene.objects.size()) +
               " objects>";
      });

  m.def(
      "load_scene",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return PyScene{io::loadScene(path), path};
      },
      py::arg("path"),
      "Reads a *.scene.yaml file and the map it names. Raises InvalidInput naming file and field.");

  py::class_<PyModel>(m, "Model",
                      "A Generalized Success Model (docs/design.md §3): p(success) of a grasp and arm "
                      "as a function of the robot's pose relative to the table edge and the object.")
      .def_property_readonly("grasp", [](const PyModel& x) { return x.model.grasp; })
      .def_property_readonly("arm", [](const PyModel& x) { return std::string(toString(x.model.arm)); })
      .def_property_readonly(
          "features", [](const PyModel& x) { return x.model.features; },
          "the task parameters it depends on: ['dx_obj', 'dpsi_obj'] or ['dx_obj']")
      .def_property_readonly("modes", [](const PyModel& x) { return x.model.modeCount(); })
      .def(
          "to_dict", [](const PyModel& x) { return fromJson(io::modelToJson(x.model)); },
          "the model file's JSON as Python objects")
      .def(
          "save",
          [](const PyModel& x, const std::string& path) {
            py::gil_scoped_release release;
            io::saveModel(x.model, path);
          },
          py::arg("path"), "writes the model file (*.gsm.json) atomically")
      .def("__repr__", [](const PyModel& x) {
        return "<arplace.Model " + x.model.grasp + "/" + std::string(toString(x.model.arm)) + ", " +
               std::to_string(x.model.modeCount()) + " modes>";
      });
  m.def(
      "load_model",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return PyModel{io::loadModel(path), path};
      },
      py::arg("path"), "Reads a model file (*.gsm.json). Raises ModelError naming the file and field.");

  py::class_<PyLearnResult>(m, "LearnResult",
                            "The learned model and its evaluation (`arplace learn --json`).")
      .def_property_readonly("model", [](const PyLearnResult& r) { return r.model; })
      .def_property_readonly(
          "poses", [](const PyLearnResult& r) { return r.poses; }, "object poses in the experience")
      .def_property_readonly(
          "boundaries", [](const PyLearnResult& r) { return r.boundaries; },
          "poses with a classification boundary")
      .def_property_readonly(
          "rows", [](const PyLearnResult& r) { return r.rows; }, "experiences of the grasp and arm")
      .def_property_readonly(
          "evaluation",
          [](const PyLearnResult& r) {
            py::dict d;
            const LearnEvaluation& e = r.evaluation;
            d["training_accuracy"] = e.trainingAccuracy;
            d["training_accuracy_executed"] = e.executedTrainingAccuracy;
            if (r.evaluated) {
              d["holdout_accuracy"] = e.holdoutAccuracy;
              d["holdout_accuracy_executed"] = e.executedHoldoutAccuracy;
              py::dict lpo;
              lpo["poses"] = e.leaveOutPoses;
              lpo["mean_landmark_error_m"] = e.leaveOutMeanError;
              lpo["mean_iou"] = e.leaveOutMeanIou;
              d["leave_pose_out"] = lpo;
            }
            return d;
          },
          "accuracies (the keys of `arplace learn --json`); hold-out and leave-pose-out with evaluate=True")
      .def_property_readonly(
          "timings",
          [](const PyLearnResult& r) {
            py::dict d;
            for (const StepTiming& t : r.timings) d[py::str(t.step)] = t.seconds;
            return d;
          },
          "[s] per step (3.3-3.5)");
  m.def("learn", &learn, py::arg("store"), py::arg("grasp"), py::arg("arm") = "right", py::kw_only(),
        py::arg("robot") = "b21r", py::arg("energy") = 0.95, py::arg("seed") = 1, py::arg("jobs") = 1,
        py::arg("evaluate") = true, py::arg("orientation_free") = py::none(),
        "Learns a Generalized Success Model from an experience store (SQLite, .csv or .csv.gz): `arplace "
        "learn`. "
        "orientation_free: features {dx_obj} only (default: for the top grasp). Releases the GIL.");

  m.def("gather", &gatherPy, py::arg("config"), py::arg("store"), py::kw_only(), py::arg("jobs") = 1,
        py::arg("limit") = 0, py::arg("shard") = py::none(), py::arg("progress") = py::none(),
        py::arg("progress_interval") = 0.5,
        "Runs a gathering configuration (configs/gather_*.yaml) into an SQLite experience store: `arplace "
        "gather`. "
        "progress(dict(done, total, elapsed_s, rate_per_s, eta_s)) is called at most every progress_interval "
        "seconds; Ctrl-C or an exception from progress stops it after committing the rows finished (a second "
        "call resumes). Returns the summary (the keys of `arplace gather --json`). Releases the GIL.");

  py::class_<PyCapabilityMap>(
      m, "CapabilityMap",
      "An arm's capability map (3.2.2): reachability per voxel around the base, approach "
      "direction and roll (`arplace capmap`).")
      .def_property_readonly(
          "header", [](const PyCapabilityMap& c) { return fromJson(io::capabilityMapHeaderJson(c.map)); },
          "`capmap info --json`: robot, arm, voxel_size [m], origin, dims, directions, rolls, ...")
      .def(
          "query",
          [](const PyCapabilityMap& c, py::handle tool, py::handle approach, double roll, py::handle base) {
            const Eigen::Vector3d t = tripleFrom(tool, "tool");
            const Eigen::Vector3d a = tripleFrom(approach, "approach");
            BasePose2 b;
            if (!base.is_none()) {
              const Eigen::Vector3d v = tripleFrom(base, "base");
              b = {v.x(), v.y(), v.z()};
            }
            return fromJson(io::capabilityAnswerJson(queryCapability(c.map, t, a, roll, b)));
          },
          py::arg("tool"), py::arg("approach"), py::arg("roll") = 0.0, py::arg("base") = py::none(),
          "Is the tool at `tool` (x, y, z) [m] approaching along `approach` with `roll` [rad] reachable, "
          "from a "
          "base at `base` (dx, dy, yaw) in the tool's frame (None: `tool` is in the base frame)? The keys of "
          "`capmap query --json`: tool_in_base, reachable, nearest, score, index.")
      .def(
          "reachability_index",
          [](const PyCapabilityMap& c) {
            const CapabilityMapHeader& h = c.map.header();
            py::array_t<float> a({static_cast<py::ssize_t>(h.dims[2]), static_cast<py::ssize_t>(h.dims[1]),
                                  static_cast<py::ssize_t>(h.dims[0])});
            float* out = a.mutable_data();
            for (long v = 0; v < static_cast<long>(h.voxelCount()); ++v)
              out[v] = static_cast<float>(c.map.reachabilityIndex(v));
            return a;
          },
          "the fraction of reachable samples of each voxel, float32 (nz, ny, nx): [iz, iy, ix] is the voxel "
          "whose "
          "centre is origin + (ix + 0.5, iy + 0.5, iz + 0.5) * voxel_size in the base frame")
      .def(
          "save",
          [](const PyCapabilityMap& c, const std::string& path) {
            py::gil_scoped_release release;
            io::saveCapabilityMap(c.map, path);
          },
          py::arg("path"), "writes the map file (*.capmap) atomically");
  m.def(
      "load_capability_map",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return PyCapabilityMap{io::loadCapabilityMap(path)};
      },
      py::arg("path"), "Reads a capability map file. Raises ModelError naming the file and field.");
  const CapabilityMapOptions defaults;
  m.def("build_capability_map", &buildCapabilityMapPy, py::arg("robot"), py::arg("arm") = "right",
        py::kw_only(), py::arg("voxel") = defaults.voxelSize, py::arg("directions") = defaults.directions,
        py::arg("rolls") = defaults.rolls, py::arg("jobs") = 1, py::arg("seed") = defaults.seed,
        py::arg("restarts") = defaults.restarts, py::arg("progress") = py::none(),
        "Builds an arm's capability map by numerical IK (KDL; `arplace capmap build`): voxel [m], approach "
        "directions per voxel, rolls per direction. progress(done, total) after each (direction, roll) unit; "
        "Ctrl-C stops the build once the running units are done. Releases the GIL.");

  py::class_<PyEpisodeRunner>(
      m, "EpisodeRunner",
      "The episode runner of a gathering configuration (configs/gather_*.yaml: robot, runner "
      "mujoco | analytic, grasp, arm, object): one navigate-reach-grasp-lift episode per run().")
      .def(py::init<const std::string&>(), py::arg("config"))
      .def(
          "run", &PyEpisodeRunner::run, py::arg("obj_dx"), py::arg("obj_dpsi"), py::arg("rob_dx"),
          py::arg("rob_dy"), py::arg("rob_dpsi") = 0.0, py::arg("seed") = 0,
          "One episode in the relative feature space (docs/design.md §2): the object at obj_dx [m] from the "
          "edge "
          "turned by obj_dpsi [rad], the base commanded to (rob_dx, rob_dy) [m] with yaw rob_dpsi [rad], the "
          "episode's random stream `seed` (a stored row's sim_seed). Returns outcome (success | failure | "
          "unreachable), reason and duration_s (simulated). Releases the GIL.")
      .def_property_readonly("task", &PyEpisodeRunner::task,
                             "grasp, object, arm and runner of the configuration");

  m.def("evaluate", &evaluatePy, py::arg("config"), py::arg("out"), py::kw_only(), py::arg("jobs") = 1,
        py::arg("studies") = py::none(), py::arg("progress") = py::none(),
        "Runs an evaluation config (evaluation/*.yaml) in the simulator and writes report.md, summary.json "
        "and the "
        "pictures into `out`: `arplace evaluate`. Returns summary.json. progress(study, done, total) after "
        "each "
        "work unit; Ctrl-C stops it cleanly (nothing is written). Releases the GIL.");

  py::class_<PyCatalog>(m, "Catalog", "The models a scene's objects are grasped with (models/catalog.yaml).")
      .def_static("from_dict", &catalogFromDict, py::arg("catalog"), py::arg("path") = py::none(),
                  "A catalog from the fields of catalog.yaml (robot_radius, types, grasps), checked by the "
                  "same code; "
                  "a grasp's arm may name a model file (relative to `path`'s directory) or be a Model.")
      .def_property_readonly("directory", [](const PyCatalog& c) { return c.directory.string(); })
      .def_property_readonly(
          "robot_radius", [](const PyCatalog& c) { return c.catalog.robotRadius; }, "[m]")
      .def_property_readonly(
          "types", [](const PyCatalog& c) { return c.catalog.typeGrasps; }, "object type -> its grasps");
  m.def(
      "load_catalog",
      [](const std::string& directory) {
        py::gil_scoped_release release;
        return PyCatalog{io::loadCatalog(directory), directory};
      },
      py::arg("directory"),
      "Loads DIR/catalog.yaml and its models. Raises InvalidInput, ModelError (a model file).");

  py::class_<PyQueryResult>(m, "QueryResult",
                            "The answer of query(): grids as read-only numpy views, the report.")
      .def_property_readonly(
          "grid", [](py::object self) { return view(self.cast<PyQueryResult&>().answer.probability, self); },
          "final probability of success per cell, float32 (height, width), row 0 at the grid "
          "origin (the --grid layout): obstacles and repeller applied")
      .def_property_readonly(
          "basic", [](py::object self) { return view(self.cast<PyQueryResult&>().answer.basic, self); },
          "p_S (or p12 for two objects) before obstacles and repeller")
      .def_property_readonly(
          "occupancy",
          [](py::object self) { return view(self.cast<PyQueryResult&>().answer.occupancy, self); },
          "p_O, the probability that the robot at a cell overlaps an obstacle")
      .def_property_readonly(
          "utility", [](py::object self) { return view(self.cast<PyQueryResult&>().answer.utility, self); },
          "eq. 6.1 per cell [s], -inf where p = 0 or unreachable (None without utility)")
      .def_property_readonly(
          "travel_time",
          [](py::object self) { return view(self.cast<PyQueryResult&>().answer.travelSeconds, self); },
          "travel time to each cell with the yaw its grasp needs [s], +inf unreachable")
      .def_property_readonly(
          "layers",
          [](py::object self) {
            py::dict d;
            for (const Layer& l : self.cast<PyQueryResult&>().answer.layers)
              d[py::str(l.name)] = view(l.grid, self);
            return d;
          },
          "with query(layers=True): every intermediate grid by name (per edge, arm and type, "
          "merged, unoccupied, repeller, combined), pipeline order")
      .def_property_readonly(
          "report", [](PyQueryResult& r) { return reportOf(r); },
          "the whole report: the JSON of `arplace query --json` as Python objects")
      .def_property_readonly(
          "best", [](PyQueryResult& r) { return py::object(reportOf(r)["best"]); },
          "the best place: x, y [m], yaw [rad] in the world frame, p, utility [s], arm, edge, "
          "grasp, table, type, travel_s, energy_j (query JSON's `best`)")
      .def_property_readonly("p_max", [](const PyQueryResult& r) { return r.answer.report.pMax; })
      .def_property_readonly(
          "diagnosis", [](const PyQueryResult& r) { return r.answer.report.diagnosis; },
          "ok | reperceive_object | relocalize | task_difficult")
      .def_property_readonly(
          "timings", [](const PyQueryResult& r) { return r.answer.report.timingMs; },
          "[ms] per stage, and overall (the report's timing_ms)")
      .def_property_readonly(
          "plans",
          [](PyQueryResult& r) {
            const auto rep = py::reinterpret_borrow<py::dict>(reportOf(r));
            return rep.contains("plans") ? py::object(rep["plans"]) : py::none();
          },
          "with query(objects=[a, b], plans=True): plans A-E (Fig. 7.15)")
      .def_property_readonly(
          "geometry", [](const PyQueryResult& r) { return geometryDict(r.answer.probability.geometry()); },
          "origin (x, y) [m], resolution [m], width, height of the grids")
      .def_property_readonly(
          "origin",
          [](const PyQueryResult& r) {
            const GridGeometry& g = r.answer.probability.geometry();
            return py::make_tuple(g.origin.x(), g.origin.y());
          },
          "world (x, y) [m] of the outer corner of cell (0, 0)")
      .def_property_readonly(
          "resolution", [](const PyQueryResult& r) { return r.answer.probability.geometry().resolution; },
          "cell size [m]")
      .def_property_readonly(
          "extent",
          [](const PyQueryResult& r) {
            const GridGeometry& g = r.answer.probability.geometry();
            const Vector2 hi = g.upperCorner();
            return py::make_tuple(g.origin.x(), hi.x(), g.origin.y(), hi.y());
          },
          "(x_min, x_max, y_min, y_max) [m], for matplotlib's imshow(origin='lower', extent=...)");

  m.def("query", &query, py::arg("scene"), py::arg("object") = py::none(), py::arg("objects") = py::none(),
        py::arg("catalog") = nullptr, py::kw_only(), py::arg("diagnose") = true, py::arg("layers") = false,
        py::arg("plans") = false, py::arg("complete_travel") = false, py::arg("repeller_radius") = 0.25,
        "The ARPlace of one object (object=NAME) or the two-object place (objects=[A, B]): `arplace query`. "
        "The catalog defaults to the scene's models directory. Releases the GIL.");

  py::class_<PyTravelTime>(
      m, "TravelTime",
      "The robot's travel time from its mean pose to every cell and heading (8 headings, "
      "the 5 cm lattice of 6.2.3): Dijkstra over the passability mask of the scene.")
      .def(
          "seconds",
          [](const PyTravelTime& t, std::optional<double> yaw) {
            const Grid g = yaw ? t.field.timeGrid(*yaw) : [&] {
              Grid any(t.field.geometry(), 0.0f);
              for (int iy = 0; iy < any.height(); ++iy)
                for (int ix = 0; ix < any.width(); ++ix)
                  any.at(ix, iy) = static_cast<float>(t.field.costAnyYaw(ix, iy).seconds);
              return any;
            }();
            return toArray(cellsOf(g));
          },
          py::arg("yaw") = py::none(),
          "time [s] to each cell ending with world yaw `yaw` [rad] (None: any final yaw), +inf where "
          "unreachable; "
          "float32 (height, width)")
      .def(
          "cost_to",
          [](const PyTravelTime& t, double x, double y, std::optional<double> yaw) {
            const std::optional<Index2> cell = std::isfinite(x) && std::isfinite(y)
                                                   ? t.field.geometry().cellOf(Vector2(x, y))
                                                   : std::nullopt;
            if (!cell)
              throw InvalidInput(kSource, "cost_to",
                                 "(" + io::yaml::formatNumber(x) + ", " + io::yaml::formatNumber(y) +
                                     ") is outside the grid");
            if (yaw && !std::isfinite(*yaw))
              throw InvalidInput(kSource, "cost_to", "yaw must be finite or None");
            return costDict(yaw ? t.field.costTo(Vector2(x, y), *yaw)
                                : t.field.costAnyYaw(cell->x(), cell->y()));
          },
          py::arg("x"), py::arg("y"), py::arg("yaw") = py::none(),
          "the drive to world (x, y) [m] ending with yaw [rad] (None: any): reachable, seconds, metres, "
          "radians")
      .def_property_readonly("geometry",
                             [](const PyTravelTime& t) { return geometryDict(t.field.geometry()); });

  m.def("travel_time", &travelTime, py::arg("scene"), py::arg("catalog") = nullptr, py::kw_only(),
        py::arg("speed") = MotionModel{}.forwardSpeed, py::arg("turn_speed") = MotionModel{}.turnLeftSpeed,
        "The travel time from the scene's robot pose over the scene's grid (`arplace traveltime`): speed "
        "forward "
        "and backward [m/s], turn_speed [rad/s]; the robot radius of the catalog (default: the scene's "
        "models/catalog.yaml). Releases the GIL.");

  py::class_<PySession>(
      m, "Session",
      "A belief updated incrementally (least commitment, ch. 7): only what an update touches is "
      "recomputed. Safe to share between threads (calls are serialised).")
      .def(py::init<const PyScene&, const PyCatalog*, std::optional<std::vector<std::string>>,
                    std::optional<std::vector<std::string>>, bool>(),
           py::arg("scene"), py::arg("catalog") = nullptr, py::kw_only(), py::arg("places") = py::none(),
           py::arg("pair") = py::none(), py::arg("complete_travel") = false)
      .def("update", &PySession::update,
           "Changes the belief, all at once or not at all: robot_pose=(x, y, yaw), robot_covariance (2x2 or "
           "3x3), objects={name: {position, yaw, covariance, types}}, add_obstacles=[{name, pose, length, "
           "width, covariance}], remove_obstacles=[names], move_obstacles={name: pose}, failures=[(x, y)], "
           "clear_failures=True, scene=Scene (the next belief).")
      .def("result", &PySession::result,
           "Recomputes what the updates made stale: a dict with every object's best place, the pair's, the "
           "plans, `recomputed` (the stages this refresh recomputed), states_settled, refresh_ms, stage_ms.")
      .def("grid", &PySession::grid, py::arg("object") = py::none(),
           "a copy of the object's final probability grid (None: the pair's), float32 (height, width)")
      .def("utility", &PySession::utility, py::arg("object") = py::none(),
           "a copy of the object's utility grid [s] (None: the pair's)")
      .def_property_readonly("scene", &PySession::scene, "the current belief (a copy)")
      .def_property_readonly("world", &PySession::world, "the session's world grid");
}

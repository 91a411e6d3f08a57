// `arplace learn`: a Generalized Success Model from an experience store (dissertation 3.3-3.4).
#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/gsm/pdm.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/experience_store.hpp"
#include "arplace/io/gsm_json.hpp"
#include "arplace/learn/learner.hpp"
#include "arplace/render/learn_png.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

namespace arplace::cli {
namespace {

struct LearnArgs {
  std::string store;
  std::string grasp;
  std::string arm = "right";
  std::string out;
  std::string report;
  std::string json;
  std::string robot = "b21r";
  double energy = 0.95;
  int jobs = 0;
  std::uint64_t seed = 1;
  bool orientationFree = false;
  bool withYaw = false;
  bool noEvaluation = false;
};

std::vector<Polygon> alignedPolygons(const Alignment& a) {
  std::vector<Polygon> out;
  for (Eigen::Index c = 0; c < a.landmarks.cols(); ++c) out.push_back(landmarkPolygon(a.landmarks, c));
  return out;
}

void writeReport(const LearnResult& result, const LearnArgs& args, const std::vector<Experience>& rows,
                 std::vector<StepTiming> extra) {
  const auto start = std::chrono::steady_clock::now();
  const std::filesystem::path dir(args.report);
  createOutputDirectory(dir, "--report");
  const std::string name = result.model.grasp + " grasp, " + std::string(toString(result.model.arm)) + " arm";

  // The pictures need the rows per pose again (the result keeps only the per-pose summary); the
  // grouping is deterministic, so pose i of the grouping is pose i of the result.
  const GroupedExperience grouped = groupByPose(rows, result.options.grasp, result.options.arm, result.options.source);
  std::vector<render::PosePanel> panels;
  for (std::size_t i = 0; i < grouped.poses.size() && i < result.poses.size(); ++i) {
    render::PosePanel panel;
    panel.objDx = result.poses[i].objDx;
    panel.objDpsi = result.poses[i].featureDpsi;
    panel.bases = grouped.poses[i].bases;
    panel.outcomes = grouped.poses[i].outcomes;
    panel.boundary = result.poses[i].boundary.contour;
    if (result.poses[i].column >= 0) panel.landmarks = landmarkPolygon(result.alignment.landmarks, result.poses[i].column);
    panels.push_back(std::move(panel));
  }
  render::writePngBytes(render::renderBoundariesPng(panels, "Classification boundaries per object pose (" + name + ")"),
                        dir / "boundaries.png");
  std::vector<Polygon> boundaries = alignedPolygons(result.alignment);
  const Polygon mean = landmarkPolygon(result.alignment.mean, 0);
  render::writePngBytes(render::renderAlignedPng(boundaries, mean, "Aligned landmarks (" + name + ")"), dir / "aligned.png");

  // Modes: the PDM of all modes, each varied between its smallest and largest training weight.
  const PointDistributionModel all = fitPointDistributionModel(result.alignment.landmarks, 1.0);
  std::vector<render::ModeVariation> modes;
  const double total = all.eigenvalues.sum();
  for (Eigen::Index j = 0; j < std::min<Eigen::Index>(3, all.modes.cols()); ++j) {
    render::ModeVariation v;
    char label[64];
    std::snprintf(label, sizeof label, "mode %d (%.1f%% of the energy)", static_cast<int>(j + 1),
                  total > 0.0 ? 100.0 * all.eigenvalues[j] / total : 0.0);
    v.label = label;
    const double lo = all.weights.row(j).minCoeff(), hi = all.weights.row(j).maxCoeff();
    for (int s = 0; s < 5; ++s) {
      const double b = lo + (hi - lo) * s / 4.0;
      v.variations.push_back(landmarkPolygon(all.mean + b * all.modes.col(j), 0));
    }
    modes.push_back(std::move(v));
  }
  ReportPictures pictures;
  if (!modes.empty())
    render::writePngBytes(render::renderModesPng(boundaries, landmarkPolygon(all.mean, 0), modes, "First deformation modes (" + name + ")"),
                          dir / "modes.png");
  else
    pictures.modes.clear();
  extra.push_back({"6. Report pictures", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  const std::string md = learnReportMarkdown(result, std::filesystem::path(args.store).filename().string(), pictures, extra);
  io::writeFileAtomically(dir / "report.md", md);
}

int runLearn(const LearnArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::optional<Arm> arm = armFromString(args.arm);
  if (!arm) throw InvalidInput("", "--arm", "expected 'right' or 'left', got '" + args.arm + "'");
  if (args.grasp.empty()) throw InvalidInput("", "--grasp", "must not be empty");
  if (!(args.energy > 0.0 && args.energy <= 1.0))
    throw InvalidInput("", "--energy", "must be in (0, 1], got " + std::to_string(args.energy));
  if (args.orientationFree && args.withYaw)
    throw InvalidInput("", "--orientation-free", "cannot be combined with --with-yaw");
  requireInRange("--jobs", args.jobs, 0, kMaxJobs);
  const bool toStdout = checkOutputOptions({{"--out", args.out}, {"--json", args.json}}, {{"--report", args.report}});

  LearnOptions options;
  options.grasp = args.grasp;
  options.arm = *arm;
  options.robot = args.robot;
  options.orientationFree = args.orientationFree || (args.grasp == "top" && !args.withYaw);
  options.energy = args.energy;
  options.seed = args.seed;
  options.jobs = args.jobs > 0 ? args.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.evaluate = !args.noEvaluation;
  options.source = args.store;

  auto t = std::chrono::steady_clock::now();
  std::vector<Experience> rows = io::readExperience(args.store, args.grasp, arm, "--store");
  const double readSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  const LearnResult result = learnModel(rows, options);
  io::saveModel(result.model, args.out);

  std::vector<StepTiming> extra{{"0. Read the experience store", readSeconds}};
  if (!args.report.empty()) writeReport(result, args, rows, extra);
  const double commandSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const GeneralizedSuccessModel& m = result.model;
  int boundaries = 0;
  for (const PoseResult& p : result.poses) boundaries += p.boundary.found ? 1 : 0;
  if (!args.json.empty()) {
    nlohmann::json j;
    j["model"] = args.out;
    j["grasp"] = m.grasp;
    j["arm"] = std::string(toString(m.arm));
    j["features"] = m.features;
    j["poses"] = result.poses.size();
    j["boundaries"] = boundaries;
    j["experiments"] = m.training.experiments;
    j["executed"] = m.training.executed;
    j["gamma"] = m.training.svmGamma;
    j["modes"] = m.modeCount();
    j["energy"] = m.training.energy;
    j["r2"] = m.training.r2;
    j["training_accuracy"] = result.evaluation.trainingAccuracy;
    j["training_accuracy_executed"] = result.evaluation.executedTrainingAccuracy;
    if (options.evaluate) {
      j["holdout_accuracy"] = result.evaluation.holdoutAccuracy;
      j["holdout_accuracy_executed"] = result.evaluation.executedHoldoutAccuracy;
      j["leave_pose_out"] = {{"poses", result.evaluation.leaveOutPoses},
                             {"mean_landmark_error_m", result.evaluation.leaveOutMeanError},
                             {"mean_iou", result.evaluation.leaveOutMeanIou}};
    }
    nlohmann::json timings = nlohmann::json::object();
    timings[extra.front().step] = extra.front().seconds;
    for (const StepTiming& s : result.timings) timings[s.step] = s.seconds;
    timings["command"] = commandSeconds;
    j["timing_s"] = timings;
    j["jobs"] = options.jobs;
    io::writeFileAtomically(args.json, j.dump(2) + "\n");
  }
  if (!toStdout) {
    std::printf("learned %s (%s arm, features %s): %zu poses, %d with a boundary, %d rows (%d executed)\n", m.grasp.c_str(),
                std::string(toString(m.arm)).c_str(), m.usesYaw() ? "dx_obj, dpsi_obj" : "dx_obj", result.poses.size(),
                boundaries, m.training.experiments, m.training.executed);
    std::printf("svm gamma %g 1/m^2; accuracy training %.4f", m.training.svmGamma, result.evaluation.trainingAccuracy);
    if (options.evaluate) std::printf(", hold-out %.4f", result.evaluation.holdoutAccuracy);
    std::printf("\n%d mode(s), energy", m.modeCount());
    for (std::size_t i = 0; i < std::min<std::size_t>(3, m.training.energy.size()); ++i) std::printf(" %.3f", m.training.energy[i]);
    std::printf(", R^2");
    for (double r2 : m.training.r2) std::printf(" %.3f", r2);
    std::printf("\n");
    if (options.evaluate)
      std::printf("leave-pose-out: %d poses, mean landmark error %.4f m, mean IoU %.3f\n", result.evaluation.leaveOutPoses,
                  result.evaluation.leaveOutMeanError, result.evaluation.leaveOutMeanIou);
    std::printf("time: read %.3f s", readSeconds);
    for (const StepTiming& s : result.timings) std::printf(", %s %.3f s", s.step.c_str(), s.seconds);
    std::printf("; command %.3f s (%d thread(s))\nwrote %s%s%s\n", commandSeconds, options.jobs, args.out.c_str(),
                args.report.empty() ? "" : " and the report in ", args.report.c_str());
  }
  return 0;
}

}  // namespace

Runner addLearnCommand(CLI::App& app) {
  auto args = std::make_shared<LearnArgs>();
  CLI::App* sub = app.add_subcommand("learn", "learn a Generalized Success Model from an experience store");
  sub->add_option("--store", args->store, "experience store: SQLite file, or a .csv (or gzip-compressed .csv.gz) file with the same columns")->required();
  sub->add_option("--grasp", args->grasp, "grasp to learn (side, top, ...)")->required();
  sub->add_option("--arm", args->arm, "arm: right or left")->capture_default_str();
  sub->add_option("--out", args->out, "model file to write (*.gsm.json, atomically; '-' for stdout)")->required();
  sub->add_option("--report", args->report, "directory for report.md and its pictures (created)");
  sub->add_option("--energy", args->energy, "fraction of the PDM energy the kept modes must hold, in (0, 1]")->capture_default_str();
  sub->add_option("--jobs", args->jobs, "threads for the per-pose SVMs, in [0, 1024] (0: all cores)")->capture_default_str();
  sub->add_option("--seed", args->seed, "seed of the cross-validation folds and the hold-out split, in [0, 2^64)")
      ->check(seedCheck())
      ->capture_default_str();
  sub->add_option("--robot", args->robot, "robot name recorded in the model")->capture_default_str();
  sub->add_flag("--orientation-free", args->orientationFree, "features dx_obj only (the default for the top grasp)");
  sub->add_flag("--with-yaw", args->withYaw, "features dx_obj and dpsi_obj even for the top grasp");
  sub->add_flag("--no-evaluation", args->noEvaluation, "skip the hold-out SVMs and the leave-pose-out test");
  sub->add_option("--json", args->json, "write a summary as JSON ('-' for stdout)");
  return [args] { return runLearn(*args); };
}

const CommandRegistration learnRegistration{"learn", addLearnCommand};

}  // namespace arplace::cli

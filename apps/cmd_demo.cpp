// `arplace demo [--out DIR] [--scenes DIR] [--json FILE]`: the chapter-7 case study "clean the
// table" (dissertation 7.1-7.7) replayed as a timeline of beliefs on one incremental session
// (pipeline/session.hpp): each step's scene file (scenes/case_study/NN_*.scene.yaml) is applied to
// the session as updates, the session recomputes what they touched, and the demo writes one
// picture per step and DIR/report.md with the tables of Figs. 7.15, 7.17 and 7.18 (ours beside the
// dissertation's). docs/demo.md explains the scenario and the report.
#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/catalog_yaml.hpp"
#include "arplace/io/scene_yaml.hpp"
#include "arplace/pipeline/session.hpp"
#include "arplace/render/png.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace arplace::cli {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  std::string out = "demo_out";
  std::string scenes = "scenes/case_study";
  std::string json;
};

// What a step's picture shows.
enum class Show { Unoccupied, ObjectUtility, PairUtility, PlanFirstPlace };

struct DemoStep {
  const char* file;       // scene file in the scenes directory
  const char* title;
  const char* section;    // of the dissertation
  Show show;
  const char* object;     // for ObjectUtility
  const char* story;      // what happens (for the report)
  const char* dissertation;  // the dissertation's figures for this step
};

const DemoStep kSteps[] = {
    {"01_enter_kitchen.scene.yaml", "The robot enters the kitchen", "7.2, Fig. 7.2 left", Show::Unoccupied, "",
     "The robot stands at the kitchen door at <4.5, 3.9, 3/2 pi> (sigma 0.04 m). Its laser has found the furniture; "
     "the kitchen table is new to it, so its pose is uncertain (sigma 0.06 m). No target object is known: the "
     "picture is the probability that each place is free for the robot's base (1 - p_O, Fig. 7.7 centre).",
     "-"},
    {"02_first_object.scene.yaml", "The first object: a cup or a glass", "7.2-7.3, Figs. 7.3-7.8", Show::ObjectUtility,
     "obj1",
     "Turning towards the table the robot sees obj1 at <2.93, 1.50, undef.> with sigma 0.12 m. No handle is "
     "visible: cup 0.45, glass 0.55. The ARPlace covers both grasps (side for a cup, top for a glass), both arms "
     "and all four table edges, times the free-space probability, and the utility adds the travel time "
     "(w_S = 30 s, w_T = 0.1).",
     "p* = 66.2 % at <2.30, 1.50>, travel 66.3 s, u* = 13.23 s (7.3.3)"},
    {"03_estimates_sharpen.scene.yaml", "The estimates sharpen", "7.4, Fig. 7.9", Show::ObjectUtility, "obj1",
     "On its way, at <4.2, 3.2, 5/4 pi>, new data arrive: the table's sigma drops to 0.02 m, obj1's to 0.05 m; still "
     "no handle, so a glass becomes likelier (0.3 / 0.7). Only obj1's ARPlace, the obstacle grid (the table moved "
     "less), the travel time and the utilities are recomputed.",
     "p* 66.2 % -> 89.6 %, place <2.30, 1.50> -> <2.30, 1.55>, u* 13.23 s -> 20.77 s"},
    {"04_second_object.scene.yaml", "The second object", "7.5, Figs. 7.10-7.15", Show::ObjectUtility, "obj2",
     "Moving on, the robot sees obj2 at <3.0, 1.9, undef.>, sigma 0.08 m, cup 0.25 / glass 0.75. Now there are two "
     "ways to go: one object at a time (plans A-D) or both from one place (E, eq. 5.4). The plans are compared by "
     "overall utility (Fig. 7.15).",
     "obj1: <2.30, 1.55>, p 0.900, 56.57 s, u 21.3 s; obj2: <2.35, 2.05>, p 0.861, 51.36 s, u 20.7 s; both: <2.35, "
     "1.80> RL, p 0.609, 53.9 s, u 12.9 s; best plan E (33.6 s)"},
    {"05_plan_choice.scene.yaml", "The plan choice", "7.5.2-7.6, Figs. 7.15, 7.17 'before'", Show::PairUtility, "",
     "The robot follows the best plan and drives towards its first place; closer to the table its estimates sharpen "
     "again (obj1 sigma 0.03 m, glass 0.85; obj2 sigma 0.03 m). The picture is the utility of grasping both objects "
     "from one place.",
     "obj1 <2.35, 1.60> 0.918; obj2 <2.35, 2.00> 0.982; both <2.35, 1.80> 0.833 x 0.836, u 16.9 s (Fig. 7.17)"},
    {"06_chair_appears.scene.yaml", "A chair appears on the chosen place", "7.6, Figs. 7.16-7.18", Show::PairUtility, "",
     "A chair hidden behind the kitchen table appears exactly where the robot was heading. The obstacle grid, the "
     "passability, the travel time, the combined grids and the utilities are recomputed, but no object pose is "
     "resampled. Grasping both from one place is now poor and the plan changes.",
     "obj1' <2.35, 1.15> 0.668 (L); obj2' <3.10, 2.65> 0.816 (R); both' <2.40, 2.15> 0.137 x 0.125, u -3.1 s; best "
     "plan D (21.8 s) (Figs. 7.17, 7.18)"},
    {"07_handle_reveals_cup.scene.yaml", "The handle reveals a cup", "7.7, Fig. 7.19", Show::ObjectUtility, "obj1",
     "obj2 is in the gripper (no longer on the table). At obj1's place, turning towards the table, the robot sees "
     "obj1's handle pointing south: obj1 is a cup (belief <1.0, 0.0>), its yaw is known, and it must be grasped "
     "from the side.",
     "place <2.35, 1.15> -> <2.25, 1.15>, p 82.8 % -> 69.1 %; the right arm must be used"},
};
constexpr int kStepCount = static_cast<int>(sizeof(kSteps) / sizeof(kSteps[0]));

std::string fmt(const char* format, double v) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "nan");
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}
std::string place(double x, double y) { return "<" + fmt("%.2f", x) + ", " + fmt("%.2f", y) + ">"; }
std::string armLetter(Arm a) { return a == Arm::Right ? "R" : "L"; }

// What a step left behind, for the report.
struct StepRecord {
  const DemoStep* step = nullptr;
  std::string picture;
  SessionResult result;
  Scene scene;
};

nlohmann::json choiceJson(const PlaceChoice& c) {
  if (!c.found) return nullptr;
  return {{"x", c.x}, {"y", c.y}, {"yaw", c.yaw}, {"p", c.p},
          {"seconds", std::isfinite(c.seconds) ? nlohmann::json(c.seconds) : nlohmann::json(nullptr)},
          {"utility", std::isfinite(c.utility) ? nlohmann::json(c.utility) : nlohmann::json(nullptr)}};
}

nlohmann::json countersJson(const SessionCounters& c) {
  return {{"object_arplaces", c.objectArplaces}, {"occupancy", c.occupancy},       {"static_map", c.staticMap},
          {"repeller", c.repeller},
          {"combined", c.combined},              {"two_object", c.twoObject},      {"pair_combined", c.pairCombined},
          {"blocked", c.blocked},                {"travel_time", c.travelTime},    {"utility", c.utility},
          {"plan_inputs", c.planInputs},         {"plans", c.plans}};
}

std::string countersText(const SessionCounters& c) {
  std::ostringstream s;
  const std::pair<const char*, int> items[] = {
      {"object ARPlaces", c.objectArplaces}, {"obstacle grid", c.occupancy}, {"map occupancy", c.staticMap},
      {"repeller", c.repeller},
      {"combined grids", c.combined},        {"two-object place", c.twoObject}, {"two-object combined", c.pairCombined},
      {"passability", c.blocked},            {"travel time", c.travelTime}, {"utilities", c.utility},
      {"plan inputs", c.planInputs},         {"plans", c.plans}};
  bool first = true;
  for (const auto& [name, n] : items) {
    if (n == 0) continue;
    s << (first ? "" : ", ") << name << " " << n;
    first = false;
  }
  return first ? "nothing" : s.str();
}

const PlanEvaluation* bestPlan(const SessionResult& r) {
  if (!r.plans || !r.plans->best) return nullptr;
  return &r.plans->plan(*r.plans->best);
}

void writeObjectRows(std::ostringstream& md, const SessionResult& r) {
  md << "| place | cell | p | arm, grasp, edge | p before obstacles (max) | travel [s] | utility [s] |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const SessionObjectPlace& o : r.objects) {
    if (!o.byUtility.found) {
      md << "| " << o.object << " | none | 0 | | " << fmt("%.3f", o.basicMax) << " | | |\n";
      continue;
    }
    md << "| " << o.object << " | " << place(o.byUtility.x, o.byUtility.y) << " | " << fmt("%.3f", o.byUtility.p)
       << " | " << toString(o.source.arm) << ", " << o.source.grasp << " (" << o.source.type << "), edge "
       << o.source.edge << " | " << fmt("%.3f", o.basicMax) << " | " << fmt("%.1f", o.byUtility.seconds) << " | "
       << fmt("%.1f", o.byUtility.utility) << " |\n";
  }
  if (r.pair) {
    const SessionPairPlace& p = *r.pair;
    if (p.byUtility.found)
      md << "| " << p.first << " + " << p.second << " | " << place(p.byUtility.x, p.byUtility.y) << " | "
         << fmt("%.3f", p.byUtility.p) << " = " << fmt("%.3f", p.pFirst) << " x " << fmt("%.3f", p.pSecond)
         << " before obstacles | scheme " << toString(p.scheme) << " | | " << fmt("%.1f", p.byUtility.seconds) << " | "
         << fmt("%.1f", p.byUtility.utility) << " |\n";
    else
      md << "| " << p.first << " + " << p.second << " | none | 0 | | | | |\n";
  }
}

void writePlanRows(std::ostringstream& md, const SessionResult& r, const char* const (*dissertation)[5]) {
  md << "| plan | steps | p(obj1) | p(obj2) | arms | t(plan) [s] | u(plan) [s] |";
  if (dissertation) md << " dissertation p(obj1) | p(obj2) | t [s] | u [s] |";
  md << "\n| --- | --- | --- | --- | --- | --- | --- |" << (dissertation ? " --- | --- | --- | --- |" : "") << "\n";
  const TwoObjectPlans& plans = *r.plans;
  for (int k = 0; k < kPlanCount; ++k) {
    const PlanEvaluation& e = plans.plans[static_cast<std::size_t>(k)];
    const bool chosen = plans.best && static_cast<int>(*plans.best) == k;
    // describePlan separates the steps with '|', which would split a markdown cell.
    std::string steps = describePlan(e.kind, plans.objects[0], plans.objects[1]);
    for (std::size_t at = steps.find(" | "); at != std::string::npos; at = steps.find(" | ", at))
      steps.replace(at, 3, " -> ");
    md << "| " << (chosen ? "**" : "") << toString(e.kind) << ")" << (chosen ? "**" : "") << " | " << steps << " | ";
    if (e.feasible)
      md << fmt("%.3f", e.p[0]) << " | " << fmt("%.3f", e.p[1]) << " | " << armLetter(e.arm[0]) << armLetter(e.arm[1])
         << " | " << fmt("%.1f", e.seconds) << " | " << (chosen ? "**" : "") << fmt("%.1f", e.utility)
         << (chosen ? "**" : "") << " |";
    else
      md << "- | - | - | - | infeasible: " << e.note << " |";
    if (dissertation)
      for (int c = 1; c < 5; ++c) md << " " << dissertation[k][c] << " |";
    md << "\n";
  }
  md << "\nBest by utility: **" << (plans.best ? std::string(toString(*plans.best)) : "none")
     << "**; by the transformational rule of 5.6.3.3 (both at once when p12 >= " << fmt("%.2f", plans.threshold)
     << ", here p12 = " << fmt("%.3f", plans.twoObjectP) << "): **"
     << (plans.byThreshold ? std::string(toString(*plans.byThreshold)) : "none") << "**.\n";
}

const char* const kFig715[5][5] = {{"A", "0.900", "0.861", "247.0", "28.1"},
                                   {"B", "0.900", "0.861", "246.6", "28.2"},
                                   {"C", "0.847", "0.861", "181.0", "33.2"},
                                   {"D", "0.847", "0.861", "192.6", "32.0"},
                                   {"E", "0.847", "0.718", "133.8", "33.6"}};
const char* const kFig718[5][5] = {{"A", "0.668", "0.816", "292.6", "15.3"},
                                   {"B", "0.668", "0.816", "249.0", "19.6"},
                                   {"C", "0.668", "0.816", "239.0", "20.6"},
                                   {"D", "0.668", "0.816", "227.4", "21.8"},
                                   {"E", "0.137", "0.125", "150.1", "-7.1"}};

// One row of Fig. 7.17 from a step's result.
void fig717Rows(std::ostringstream& md, const SessionResult& r, const std::string& mark,
                const char* const dissertation[3][5]) {
  for (int k = 0; k < 3; ++k) {
    std::string name, cell, p1 = "-", p2 = "-", t, u;
    if (k < 2 && static_cast<std::size_t>(k) < r.objects.size()) {
      const SessionObjectPlace& o = r.objects[static_cast<std::size_t>(k)];
      name = o.object + mark;
      if (o.byUtility.found) {
        cell = place(o.byUtility.x, o.byUtility.y);
        (k == 0 ? p1 : p2) = fmt("%.3f", o.byUtility.p) + " (" + armLetter(o.source.arm) + ")";
        t = fmt("%.1f", o.byUtility.seconds);
        u = fmt("%.1f", o.byUtility.utility);
      }
    } else if (k == 2 && r.pair) {
      const SessionPairPlace& p = *r.pair;
      name = "both" + mark;
      if (p.byUtility.found) {
        cell = place(p.byUtility.x, p.byUtility.y);
        const bool rl = p.scheme == GraspScheme::RL;
        p1 = fmt("%.3f", p.pFirst) + (rl ? " (R)" : " (L)");
        p2 = fmt("%.3f", p.pSecond) + (rl ? " (L)" : " (R)");
        t = fmt("%.1f", p.byUtility.seconds);
        u = fmt("%.1f", p.byUtility.utility);
      }
    }
    md << "| " << name << " | " << cell << " | " << p1 << " | " << p2 << " | " << t << " | " << u << " |";
    for (int c = 0; c < 5; ++c) md << " " << dissertation[k][c] << " |";
    md << "\n";
  }
}

const char* const kFig717Before[3][5] = {{"<2.35, 1.60>", "0.918 (R)", "-", "41.9", "23.3"},
                                         {"<2.35, 2.00>", "-", "0.982 (R)", "37.4", "25.7"},
                                         {"<2.35, 1.80>", "0.833 (R)", "0.836 (L)", "39.4", "16.9"}};
const char* const kFig717After[3][5] = {{"<2.35, 1.15>", "0.668 (L)", "-", "52.3", "14.8"},
                                        {"<3.10, 2.65>", "-", "0.816 (R)", "13.5", "23.1"},
                                        {"<2.40, 2.15>", "0.137 (R)", "0.125 (L)", "35.7", "-3.1"}};

std::string modelNotes(const ModelCatalog& catalog) {
  std::ostringstream s;
  bool synthetic = false;
  for (const auto& [grasp, arms] : catalog.models)
    for (const auto& [arm, model] : arms) {
      s << "- `" << grasp << "` grasp, " << toString(arm) << " arm: "
        << (model.note.empty() ? "learned model (no note)" : model.note) << "\n";
      if (model.note.find("SYNTHETIC") != std::string::npos) synthetic = true;
    }
  std::string head = synthetic ? "**The shipped models are SYNTHETIC stand-ins, not learned from experience** (they "
                                 "are analytic B21r-like success regions; docs/model-format.md). Numbers below will "
                                 "change when learned models replace them in `models/`; the demo reads "
                                 "`models/catalog.yaml` at run time and hard-codes no model number.\n\n"
                               : "The models in `models/` were read from `models/catalog.yaml` at run time.\n\n";
  return head + s.str();
}

// What the demo carries from one step to the next and into the report.
struct DemoState {
  fs::path out;                     // --out
  fs::path scenes;                  // --scenes
  std::string scenesText;           // --scenes as given, for the report
  std::optional<Session> session;   // made from the first step's scene
  ModelCatalog catalog;             // read through the first step's `models`
  std::vector<StepRecord> records;  // one per step
  nlohmann::json json = {{"steps", nlohmann::json::array()}};
  double totalMs = 0.0;             // the whole timeline, pictures included
  bool quiet = false;               // --json -: nothing else on stdout
};

DemoState startDemo(const DemoArgs& args) {
  DemoState s;
  s.out = args.out;
  s.scenes = args.scenes;
  s.scenesText = args.scenes;
  s.quiet = checkOutputOptions({{"--json", args.json}}, {{"--out", args.out}});
  createOutputDirectory(s.out, "--out");
  return s;
}

// Reads the step's scene and hands it to the session (the first one starts it), which recomputes
// what the differences to the previous belief touched.
const SessionResult& applyStep(DemoState& s, const fs::path& file) {
  const Scene scene = io::loadScene(file);
  if (!s.session) {
    s.catalog = io::loadCatalog(io::modelsDirectory(scene, file));
    SessionOptions options;
    options.completeTravel = true;  // the utility pictures show every cell
    s.session.emplace(scene, s.catalog, options);
  } else {
    s.session->applyScene(scene);
  }
  return s.session->result();
}

// The step's picture (docs/design.md §7) into DIR/stepNN.png; returns its file name.
std::string drawStep(const DemoState& s, int i, const fs::path& file, const SessionResult& r) {
  const DemoStep& step = kSteps[i];
  const Session& session = *s.session;
  render::Overlay overlay;
  overlay.scene = &session.scene();
  overlay.robotRadius = s.catalog.robotRadius;
  char name[64];
  std::snprintf(name, sizeof name, "step%02d.png", i + 1);
  const std::string prefix = std::string("Step ") + std::to_string(i + 1) + ": ";
  switch (step.show) {
    case Show::Unoccupied: {
      Grid free = session.occupancy();
      for (float& v : free.data()) v = 1.0f - v;
      overlay.title = prefix + "free space 1 - p_O (robot grown by " + fmt("%.2f", s.catalog.robotRadius) + " m)";
      render::writeGridPng(free, s.out / name, render::ColorScale::Probability, overlay);
      break;
    }
    case Show::ObjectUtility: {
      const SessionObjectPlace* o = nullptr;
      for (const SessionObjectPlace& x : r.objects)
        if (x.object == step.object) o = &x;
      if (o == nullptr) throw InvalidInput(file.string(), "objects", std::string("the demo needs '") + step.object + "'");
      if (o->byUtility.found) overlay.best = Vector2(o->byUtility.x, o->byUtility.y);
      overlay.title = prefix + "utility of grasping " + o->object + " [s], u* = " + fmt("%.1f", o->byUtility.utility);
      render::writeGridPng(session.utility(o->object), s.out / name, render::ColorScale::Utility, overlay);
      break;
    }
    case Show::PairUtility:
    case Show::PlanFirstPlace: {
      if (!r.pair) throw InvalidInput(file.string(), "objects", "the demo needs two objects here");
      if (r.pair->byUtility.found) overlay.best = Vector2(r.pair->byUtility.x, r.pair->byUtility.y);
      const PlanEvaluation* plan = bestPlan(r);
      overlay.title = prefix + "utility of grasping both from one place [s]; best plan " +
                      (plan ? std::string(toString(plan->kind)) : std::string("none"));
      render::writeGridPng(session.pairUtility(), s.out / name, render::ColorScale::Utility, overlay);
      break;
    }
  }
  return name;
}

// The step's entry of demo.json.
nlohmann::json stepJson(int i, const StepRecord& rec) {
  const SessionResult& r = rec.result;
  nlohmann::json js = {{"step", i + 1},
                       {"file", rec.step->file},
                       {"title", rec.step->title},
                       {"picture", rec.picture},
                       {"refresh_ms", r.refreshMs},
                       {"recomputed", countersJson(r.recomputed)},
                       {"objects", nlohmann::json::array()}};
  for (const SessionObjectPlace& o : r.objects)
    js["objects"].push_back({{"name", o.object}, {"best", choiceJson(o.byUtility)},
                             {"arm", o.byUtility.found ? nlohmann::json(toString(o.source.arm)) : nlohmann::json(nullptr)},
                             {"p_max", o.pMax}});
  if (r.pair)
    js["pair"] = {{"objects", {r.pair->first, r.pair->second}},
                  {"best", choiceJson(r.pair->byUtility)},
                  {"scheme", std::string(toString(r.pair->scheme))},
                  {"p_first", r.pair->pFirst},
                  {"p_second", r.pair->pSecond}};
  if (r.plans) {
    nlohmann::json plans = nlohmann::json::array();
    for (const PlanEvaluation& e : r.plans->plans)
      plans.push_back({{"plan", std::string(toString(e.kind))}, {"feasible", e.feasible},
                       {"p", {e.p[0], e.p[1]}},
                       {"seconds", e.feasible ? nlohmann::json(e.seconds) : nlohmann::json(nullptr)},
                       {"utility", e.feasible ? nlohmann::json(e.utility) : nlohmann::json(nullptr)}});
    js["plans"] = plans;
    js["best_plan"] = r.plans->best ? nlohmann::json(std::string(toString(*r.plans->best))) : nlohmann::json(nullptr);
    js["best_plan_by_threshold"] =
        r.plans->byThreshold ? nlohmann::json(std::string(toString(*r.plans->byThreshold))) : nlohmann::json(nullptr);
  }
  return js;
}

// One line per step on stdout.
void printStep(int i, const StepRecord& rec) {
  const SessionResult& r = rec.result;
  std::printf("step %d: %-40s recomputed %s in %.1f ms", i + 1, rec.step->title, countersText(r.recomputed).c_str(),
              r.refreshMs);
  if (const PlanEvaluation* plan = bestPlan(r)) std::printf("; best plan %s", std::string(toString(plan->kind)).c_str());
  std::printf("\n");
}

// The timeline: every step applied, drawn, recorded and printed, in order.
void runTimeline(DemoState& s) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kStepCount; ++i) {
    const DemoStep& step = kSteps[i];
    const fs::path file = s.scenes / step.file;
    const SessionResult& r = applyStep(s, file);
    StepRecord rec;
    rec.step = &step;
    rec.result = r;
    rec.scene = s.session->scene();
    rec.picture = drawStep(s, i, file, r);
    s.json["steps"].push_back(stepJson(i, rec));
    if (!s.quiet) printStep(i, rec);
    s.records.push_back(std::move(rec));
  }
  s.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The report's opening: the task, how to read the pictures, the utility, the models.
void writeIntroduction(std::ostringstream& md, const DemoState& s) {
  md << "# The \"clean the table\" case study (dissertation chapter 7), replayed\n\n"
        "This report was written by `arplace demo` (docs/demo.md). A B21r robot is asked to clean the kitchen "
        "table: find the objects on it and put them into the dishwasher. It does not wait until it knows "
        "everything: it keeps one *session* (its belief: its own pose, the furniture, the objects with their "
        "pose estimates and type beliefs, the task's weights) and, whenever new data arrive, the session "
        "recomputes only the parts of the ARPlace pipeline the data touched and proposes the current best "
        "place and plan (least-commitment planning). The seven steps below follow sections 7.2-7.7 of "
        "Fedrizzi (2011); every step is a scene file in `"
     << s.scenesText
     << "/` that `arplace query` reads too.\n\n"
        "How to read the pictures (docs/design.md §7): top-down view of the kitchen, metres on the axes. Probability "
        "pictures go from red (0) through white to green (1); utility pictures from red (lowest) through white "
        "to blue (highest) [s], black where the utility is -infinity (no chance of success, or unreachable). "
        "Black lines are the 0.2 / 0.5 / 0.8 isobars; tables and obstacles are drawn to scale, the robot as a "
        "circle of its radius with its uncertainty, objects with theirs; the black square is the proposed place.\n\n"
        "Utility (eq. 6.1) is measured in seconds: u = p * w_S - w_T * t with w_S = 30 s (the time a failed "
        "grasp costs) and w_T = 0.1 (the task is not urgent); t is the travel time of the B21r's motion model "
        "(6.2.3.1). A plan's utility is the sum of its grasps' probabilities times w_S minus w_T times its "
        "whole time (drives + 20 s per manipulation, 7.5.2).\n\n"
        "## Models\n\n"
     << modelNotes(s.catalog)
     << "\nOur numbers therefore differ from the dissertation's (its models were learned from 44,352 simulated "
        "experiments with the real arm); what should match is the behaviour: which edge and arm are proposed, "
        "how sharper estimates raise p, and how the chair changes the plan.\n\n";
  md << "Total: " << kStepCount << " steps in " << fmt("%.0f", s.totalMs) << " ms including pictures.\n\n";
}

// One section per step: the story, what was recomputed, the picture, the places, the plans.
void writeStepSections(std::ostringstream& md, const std::vector<StepRecord>& records) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    const StepRecord& rec = records[i];
    const SessionResult& r = rec.result;
    md << "## Step " << (i + 1) << ": " << rec.step->title << " (" << rec.step->section << ")\n\n"
       << rec.step->story << "\n\n"
       << "Scene: `" << rec.step->file << "`. Robot at " << place(rec.scene.robot.pose.x, rec.scene.robot.pose.y)
       << ", yaw " << fmt("%.2f", rec.scene.robot.pose.yaw) << " rad. The session recomputed: "
       << countersText(r.recomputed) << " (" << fmt("%.1f", r.refreshMs) << " ms).\n\n"
       << "![step " << (i + 1) << "](" << rec.picture << ")\n\n";
    if (!r.objects.empty()) {
      md << "Best places by utility (ours):\n\n";
      writeObjectRows(md, r);
      md << "\n";
    }
    md << "Dissertation: " << rec.step->dissertation << "\n\n";
    if (r.plans && i != 3 && i != 5) {  // steps 4 and 6 have their plans in the Fig. 7.15 / 7.18 tables
      md << "Plans:\n\n";
      writePlanRows(md, r, nullptr);
      md << "\n";
    }
  }
}

// Figs. 7.15, 7.17 and 7.18 with our numbers beside the dissertation's.
void writeFigureTables(std::ostringstream& md, const std::vector<StepRecord>& records) {
  md << "## Fig. 7.15: plans when the second object is found (step 4)\n\n";
  if (records.size() > 3 && records[3].result.plans)
    writePlanRows(md, records[3].result, kFig715);
  md << "\nThe dissertation chooses E) (both objects from one place), 33.6 s.\n\n";

  md << "## Fig. 7.17: best places before (step 5) and after (step 6, ') the chair appears\n\n"
        "| place | cell | p(obj1) | p(obj2) | t [s] | u [s] | dissertation cell | p(obj1) | p(obj2) | t [s] | u [s] |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  if (records.size() > 5) {
    fig717Rows(md, records[4].result, "", kFig717Before);
    fig717Rows(md, records[5].result, "'", kFig717After);
  }
  md << "\nFor the two-object place the probabilities are each object's factor p_obj^arm of eq. 5.4 before "
        "obstacles (their product times 1 - p_O is the place's p).\n\n";

  md << "## Fig. 7.18: plans after the chair appears (step 6)\n\n";
  if (records.size() > 5 && records[5].result.plans) writePlanRows(md, records[5].result, kFig718);
  md << "\nThe dissertation chooses D) (grasp obj2 with the right arm, then obj1 with the left), 21.8 s.\n\n";
}

// The plan flip of 7.6, stated plainly.
void writePlanFlip(std::ostringstream& md, const std::vector<StepRecord>& records) {
  const PlanEvaluation* before = records.size() > 4 ? bestPlan(records[4].result) : nullptr;
  const PlanEvaluation* after = records.size() > 5 ? bestPlan(records[5].result) : nullptr;
  md << "## What the chair changed\n\nBest plan before the chair: **"
     << (before ? std::string(toString(before->kind)) : "none") << "**, after: **"
     << (after ? std::string(toString(after->kind)) : "none") << "** (dissertation: E, then D).\n\n";
}

// Fig. 7.19: obj1's place before and after its handle is seen.
void writeHandle(std::ostringstream& md, const std::vector<StepRecord>& records) {
  md << "## Step 7: the handle\n\n";
  if (records.size() > 6 && !records[5].result.objects.empty() && !records[6].result.objects.empty()) {
    const SessionObjectPlace& b = records[5].result.objects[0];
    const SessionObjectPlace& a = records[6].result.objects[0];
    md << "| | cell | p | arm | dissertation cell | p |\n| --- | --- | --- | --- | --- | --- |\n"
       << "| before the handle (glass 0.85) | " << place(b.byUtility.x, b.byUtility.y) << " | "
       << fmt("%.3f", b.byUtility.p) << " | " << toString(b.source.arm) << " | <2.35, 1.15> | 0.828 |\n"
       << "| after the handle (cup 1.0) | " << place(a.byUtility.x, a.byUtility.y) << " | " << fmt("%.3f", a.byUtility.p)
       << " | " << toString(a.source.arm) << " | <2.25, 1.15> | 0.691 |\n\n";
  }
}

std::string reportMarkdown(const DemoState& s) {
  std::ostringstream md;
  writeIntroduction(md, s);
  writeStepSections(md, s.records);
  writeFigureTables(md, s.records);
  writePlanFlip(md, s.records);
  writeHandle(md, s.records);
  md << "## Files\n\n- `report.md` (this file), `demo.json` (the same numbers, machine-readable)\n";
  for (const StepRecord& rec : s.records) md << "- `" << rec.picture << "`: " << rec.step->title << "\n";
  return md.str();
}

// DIR/report.md, DIR/demo.json and the copy of demo.json that --json asks for.
void writeOutputs(const DemoState& s, const DemoArgs& args) {
  io::writeFileAtomically(s.out / "report.md", reportMarkdown(s));
  const std::string text = s.json.dump(2) + "\n";
  io::writeFileAtomically(s.out / "demo.json", text);
  if (!args.json.empty()) io::writeFileAtomically(args.json, text);
  if (!s.quiet) std::printf("report: %s\n", (s.out / "report.md").string().c_str());
}

int runDemo(const DemoArgs& args) {
  DemoState state = startDemo(args);
  runTimeline(state);
  writeOutputs(state, args);
  return 0;
}

}  // namespace

Runner addDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub = app.add_subcommand(
      "demo", "the chapter-7 \"clean the table\" case study as a timeline of updates: pictures + report.md");
  sub->add_option("--out", args->out, "output directory (default demo_out)");
  sub->add_option("--scenes", args->scenes, "directory of the timeline's scene files (default scenes/case_study)");
  sub->add_option("--json", args->json, "also write the step results as JSON ('-' for stdout)");
  return [args] { return runDemo(*args); };
}

const CommandRegistration demoRegistration{"demo", addDemoCommand};

}  // namespace arplace::cli

#include "arplace/utility/plans.hpp"

#include "arplace/base/error.hpp"
#include "arplace/place/obstacles.hpp"
#include "arplace/utility/passability.hpp"
#include "arplace/utility/travel_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

namespace arplace {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The pipeline's refinement order: x (1 - p_O) (applyObstacles), then x p_R, on the cells of
// `window` (outside it p is 0 and stays 0).
void refine(Grid& g, const Grid* occupancy, const Grid* repeller, const CellWindow& window) {
  if (occupancy != nullptr) applyObstacles(g, *occupancy, window);
  if (repeller != nullptr) multiplyInto(g, *repeller, window);
}

// NaN yaw and no arm where the final p is 0 (the cell offers no grasp), on the cells of `window`.
void clearEmpty(GraspPlaceGrid& g, const CellWindow& window) {
  const float* const p = g.probability.data().data();
  float* const yaw = g.requiredYaw.data().data();
  forEachCellIn(g.probability.geometry(), window, [&](std::size_t i) {
    if (!(p[i] > 0.0f)) {
      yaw[i] = kNaN;
      g.arm[i] = -1;
    }
  });
}

// Makes `g` a grid of no grasp on `geo` (p 0, yaw NaN, no arm): when its grids have that geometry
// already, by clearing the window they were last written in.
void clearGraspGrid(GraspPlaceGrid& g, const GridGeometry& geo) {
  const CellWindow written = g.support ? *g.support : CellWindow::all(geo);
  refill(g.probability, geo, 0.0f, written);
  refill(g.requiredYaw, geo, kNaN, written);
  refill(g.arm, geo, std::int8_t{-1}, written);
  g.support.reset();
}

// The largest p of a grasp grid (0 when none is > 0), visiting its support when it is known.
double maxProbability(const GraspPlaceGrid& g) {
  return maxIn(g.probability, g.support ? *g.support : CellWindow::all(g.probability.geometry()));
}

bool sameDirection(double a, double b) { return std::abs(normalizeAngle(a - b)) < 1e-6; }

const ArmDirectionGrid* findArmGrid(const ObjectArplace& a, Arm arm, double yaw) {
  for (const ArmDirectionGrid& g : a.armGrids)
    if (g.arm == arm && sameDirection(g.yaw, yaw)) return &g;
  return nullptr;
}

// The same lattice with forward/backward and left/right swapped: a path reversed in time.
MotionModel reversed(const MotionModel& m) {
  MotionModel r;
  r.forwardSpeed = m.backwardSpeed;
  r.backwardSpeed = m.forwardSpeed;
  r.turnLeftSpeed = m.turnRightSpeed;
  r.turnRightSpeed = m.turnLeftSpeed;
  return r;
}

void checkTask(const TaskWeights& t) {
  const auto check = [](double v, const char* field) {
    if (!std::isfinite(v) || v < 0.0)
      throw InvalidInput("plans", field, "must be finite and >= 0, got " + std::to_string(v));
  };
  check(t.wSuccess, "task.w_success");
  check(t.wTime, "task.w_time");
  check(t.wEnergy, "task.w_energy");
  check(t.manipulationSeconds, "task.manipulation_s");
  if (!std::isfinite(t.twoObjectThreshold) || t.twoObjectThreshold < 0.0 || t.twoObjectThreshold > 1.0)
    throw InvalidInput("plans", "task.two_object_threshold",
                       "must be in [0, 1], got " + std::to_string(t.twoObjectThreshold));
}

bool samePose(const Pose2& a, const Pose2& b) { return a.x == b.x && a.y == b.y && a.yaw == b.yaw; }

bool sameMotion(const MotionModel& a, const MotionModel& b) {
  return a.forwardSpeed == b.forwardSpeed && a.backwardSpeed == b.backwardSpeed && a.turnLeftSpeed == b.turnLeftSpeed &&
         a.turnRightSpeed == b.turnRightSpeed;
}

}  // namespace

// The cache's bookkeeping (a friend of PlanFieldCache).
struct PlanFieldAccess {
  using Search = std::shared_ptr<TravelTimeSearch>;

  // Empties the cache unless it was filled for this mask, motion model and put-down pose.
  static void prepare(PlanFieldCache& c, const PlanWorld& w) {
    const std::span<const float> mask = w.blocked.data();
    const bool same = c.filled_ && c.geometry_ == w.blocked.geometry() && sameMotion(c.motion_, w.motion) &&
                      samePose(c.putDown_, w.putDown) &&
                      std::equal(mask.begin(), mask.end(), c.blocked_.begin(), c.blocked_.end());
    if (same) return;
    c.clear();
    c.filled_ = true;
    c.geometry_ = w.blocked.geometry();
    c.blocked_.assign(mask.begin(), mask.end());
    c.motion_ = w.motion;
    c.putDown_ = w.putDown;
  }

  // The search from `start` if the cache holds one (however far it went), else null.
  static Search lookup(PlanFieldCache& c, const Pose2& start) {
    for (const PlanFieldCache::Entry& e : c.fromPlaces_)
      if (samePose(e.start, start)) return e.search;
    return nullptr;
  }

  // Keeps `f` as the search from `start` (the oldest goes when full).
  static void store(PlanFieldCache& c, const Pose2& start, Search f) {
    if (c.capacity_ == 0) return;
    if (c.fromPlaces_.size() >= c.capacity_) {
      c.recycle(std::move(c.fromPlaces_.front().search));
      c.fromPlaces_.erase(c.fromPlaces_.begin());
    }
    c.fromPlaces_.push_back({start, std::move(f)});
  }

  // A search to run: a spare one (its buffers already allocated) or a new one.
  static Search acquire(PlanFieldCache& c) {
    if (c.spare_.empty()) return std::make_shared<TravelTimeSearch>();
    Search f = std::move(c.spare_.back());
    c.spare_.pop_back();
    return f;
  }

  static void count(PlanFieldCache& c, bool hit) { ++(hit ? c.hits_ : c.misses_); }

  template <class Make>
  static Search putDown(PlanFieldCache& c, bool backwards, Make&& make) {
    Search& slot = backwards ? c.toPutDown_ : c.fromPutDown_;
    count(c, slot != nullptr);
    if (!slot) slot = make();
    return slot;
  }
};

void PlanFieldCache::recycle(std::shared_ptr<TravelTimeSearch>&& f) {
  if (f && f.use_count() == 1 && spare_.size() < capacity_ + 2) spare_.push_back(std::move(f));
  f.reset();
}

void PlanFieldCache::clear() {
  filled_ = false;
  blocked_.clear();
  recycle(std::move(toPutDown_));
  recycle(std::move(fromPutDown_));
  for (Entry& e : fromPlaces_) recycle(std::move(e.search));
  fromPlaces_.clear();
}

std::size_t PlanFieldCache::size() const {
  return fromPlaces_.size() + (toPutDown_ ? 1 : 0) + (fromPutDown_ ? 1 : 0);
}

namespace {

struct Evaluator {
  explicit Evaluator(const PlanWorld& w) : world(w) {}

  const PlanWorld& world;
  PlanFieldCache* cache = nullptr;
  int runs = 0;
  // Searches this evaluation used, each counted once with the states it had settled before, and
  // the ones it started or took from the cache, kept alive until it ends (so that `used` can be
  // read then).
  std::vector<std::pair<const TravelTimeSearch*, std::size_t>> used;
  std::vector<std::shared_ptr<TravelTimeSearch>> held;
  TravelTimeSearch* fromRobot = nullptr;
  TravelTimeSearch* toPutDown = nullptr;    // reversed model, started at the put-down pose
  TravelTimeSearch* fromPutDown = nullptr;  // = toPutDown when the model is its own reversal
  bool putDownBlocked = false;
  Index2 putDownCell = Index2(-1, -1);

  const TravelTimeSearch* givenRobot = nullptr;  // the caller's robot search: not counted
  // Remembers `s` (and the states it had settled) the first time this evaluation uses it.
  void use(const TravelTimeSearch& s) {
    if (&s == givenRobot) return;
    for (const auto& u : used)
      if (u.first == &s) return;
    used.emplace_back(&s, s.settledStates());
  }
  // States settled by the searches this evaluation used, since it first used them.
  std::size_t settled() const {
    std::size_t n = 0;
    for (const auto& [s, before] : used) n += s->settledStates() - before;
    return n;
  }

  std::shared_ptr<TravelTimeSearch> newSearch(const Pose2& start, const MotionModel& model) {
    std::shared_ptr<TravelTimeSearch> f =
        cache != nullptr ? PlanFieldAccess::acquire(*cache) : std::make_shared<TravelTimeSearch>();
    f->start(world.blocked, start, model);
    ++runs;
    use(*f);
    held.push_back(f);
    return f;
  }

  // The search from a grasp place (from the cache when it holds one from that pose).
  std::shared_ptr<TravelTimeSearch> searchFromPlace(const Pose2& start) {
    if (cache != nullptr) {
      std::shared_ptr<TravelTimeSearch> f = PlanFieldAccess::lookup(*cache, start);
      PlanFieldAccess::count(*cache, f != nullptr);
      if (f) {
        use(*f);
        held.push_back(f);
        return f;
      }
    }
    std::shared_ptr<TravelTimeSearch> f = newSearch(start, world.motion);
    if (cache != nullptr) PlanFieldAccess::store(*cache, start, f);
    return f;
  }

  // The utility-best cell of `g` seen from the start of `search` (eq. 6.1 with the task weights),
  // searched only as far as the choice needs (travel_search.hpp). With a finite `giveUpBelow` the
  // caller needs the choice only if its plan can reach that utility, the plan's utility being at
  // most `planOffset` + the chosen cell's utility; when no cell can lift it there, the result is
  // not found and `hopeless` is set.
  PlaceChoice choose(const Grid& probability, const Grid& requiredYaw, const std::optional<CellWindow>& support,
                     TravelTimeSearch& search, double giveUpBelow = -kInf, double planOffset = 0.0,
                     bool* hopeless = nullptr) {
    use(search);
    ChoiceOptions o;
    o.giveUpBelow = giveUpBelow;
    o.offset = planOffset;
    o.hopeless = hopeless;
    o.support = support ? &*support : nullptr;
    return search.bestByUtility(probability, requiredYaw, world.task, world.energy, o);
  }
  PlaceChoice choose(const GraspPlaceGrid& g, TravelTimeSearch& search, double giveUpBelow = -kInf,
                     double planOffset = 0.0, bool* hopeless = nullptr) {
    return choose(g.probability, g.requiredYaw, g.support, search, giveUpBelow, planOffset, hopeless);
  }

  TravelCost costFrom(TravelTimeSearch& search, int ix, int iy, double yaw) {
    use(search);
    return search.costTo(ix, iy, yaw);
  }

  // The leg from a grasp place to the put-down pose.
  TravelCost legToPutDown(int ix, int iy, double yaw) {
    const bool originBlocked = world.blocked.at(ix, iy) > 0.5f;
    if (!putDownBlocked && !originBlocked) return costFrom(*toPutDown, ix, iy, yaw);
    // The reversal is exact only between passable cells: search forwards from the place.
    const Vector2 c = world.blocked.geometry().cellCentre(ix, iy);
    const std::shared_ptr<TravelTimeSearch> f = searchFromPlace(Pose2{c.x(), c.y(), yaw});
    return costFrom(*f, putDownCell.x(), putDownCell.y(), world.putDown.yaw);
  }

  double legJoules(const PlanStep& s) const {
    return world.energy.joulesPerMetre * s.driveMetres + world.energy.joulesPerRadian * s.driveRadians;
  }

  PlanStep graspStep(const PlaceChoice& c, TravelTimeSearch& from, int object, Arm arm) {
    PlanStep s;
    s.kind = PlanStepKind::Grasp;
    s.objects = {object};
    s.arms = {arm};
    s.p = {c.p};
    s.place = Pose2{c.x, c.y, c.yaw};
    s.ix = c.ix;
    s.iy = c.iy;
    s.utility = c.utility;
    const TravelCost cost = costFrom(from, c.ix, c.iy, c.yaw);
    s.driveSeconds = cost.seconds;
    s.driveMetres = cost.metres;
    s.driveRadians = cost.radians;
    s.manipulationSeconds = world.task.manipulationSeconds;
    return s;
  }

  PlanStep putStep(const PlanStep& from, std::vector<int> objects) {
    PlanStep s;
    s.kind = objects.size() == 2 ? PlanStepKind::PutBoth : PlanStepKind::Put;
    s.objects = std::move(objects);
    s.place = world.putDown;
    s.utility = std::numeric_limits<double>::quiet_NaN();
    const TravelCost cost = legToPutDown(from.ix, from.iy, from.place.yaw);
    s.driveSeconds = cost.seconds;
    s.driveMetres = cost.metres;
    s.driveRadians = cost.radians;
    s.manipulationSeconds = world.task.manipulationSeconds;
    return s;
  }

  // Sums the steps into the plan's figures (the plan's p and arm are set by the caller).
  void finish(PlanEvaluation& e) const {
    e.driveSeconds = 0.0;
    e.manipulationSeconds = 0.0;
    double joules = 0.0;
    for (const PlanStep& s : e.steps) {
      e.driveSeconds += s.driveSeconds;
      e.manipulationSeconds += s.manipulationSeconds;
      joules += legJoules(s) + world.energy.graspJoules * static_cast<double>(s.objects.size());
    }
    e.seconds = e.driveSeconds + e.manipulationSeconds;
    e.joules = joules;
    if (!(e.driveSeconds < kInf)) {
      e.feasible = false;
      e.note = "a leg of the plan cannot be driven (travel time infinite)";
      e.utility = -kInf;
      return;
    }
    e.feasible = true;
    e.utility = planUtility(e.p[0], e.p[1], e.seconds, e.joules, world.task, world.energy);
  }

  static Arm armAt(const GraspPlaceGrid& g, const PlaceChoice& c) {
    const std::int8_t a = g.arm[g.probability.geometry().linearIndex(c.ix, c.iy)];
    return a == 1 ? Arm::Left : Arm::Right;
  }

  // Why a grid offers no place: nothing with p > 0, or nothing of it reachable.
  static std::string noPlace(const Grid& probability, const std::string& what) {
    const bool any = !probability.data().empty() && argmax(probability).value > 0.0f;
    return any ? "no reachable place " + what : "no place " + what + " (p = 0 everywhere)";
  }

  static PlanEvaluation infeasible(PlanKind kind, std::string note) {
    PlanEvaluation e;
    e.kind = kind;
    e.note = std::move(note);
    return e;
  }

  // A or B: `a` first (index ia), put it, then `b`, put it.
  PlanEvaluation oneAtATime(PlanKind kind, const PlanObject& a, int ia, const PlanObject& b, int ib) {
    const PlaceChoice c1 = choose(a.anyArm, *fromRobot);
    if (!c1.found) return infeasible(kind, noPlace(a.anyArm.probability, "to grasp " + a.name));
    const PlaceChoice c2 = choose(b.anyArm, *fromPutDown);
    if (!c2.found) return infeasible(kind, "no place to grasp " + b.name + " reachable from the put-down pose");
    PlanEvaluation e;
    e.kind = kind;
    e.steps.push_back(graspStep(c1, *fromRobot, ia, armAt(a.anyArm, c1)));
    e.steps.push_back(putStep(e.steps.back(), {ia}));
    e.steps.push_back(graspStep(c2, *fromPutDown, ib, armAt(b.anyArm, c2)));
    e.steps.push_back(putStep(e.steps.back(), {ib}));
    e.p[static_cast<std::size_t>(ia)] = c1.p;
    e.p[static_cast<std::size_t>(ib)] = c2.p;
    e.arm[static_cast<std::size_t>(ia)] = e.steps[0].arms[0];
    e.arm[static_cast<std::size_t>(ib)] = e.steps[2].arms[0];
    finish(e);
    return e;
  }

  // An upper bound of u(C or D) once the first place c1 is known: the second grasp at most as
  // likely as the best cell of its grid, the two remaining legs at least as long as driving from c1
  // straight to the put-down pose (a concatenated path is a path), energy at least the handling.
  double oneAfterOtherBound(const PlaceChoice& c1, const GraspPlaceGrid& gb) {
    const double p2 = maxProbability(gb);
    const double t1 = costFrom(*fromRobot, c1.ix, c1.iy, c1.yaw).seconds;
    const bool exact = !putDownBlocked && !(world.blocked.at(c1.ix, c1.iy) > 0.5f);
    const double rest = exact ? costFrom(*toPutDown, c1.ix, c1.iy, c1.yaw).seconds : 0.0;
    const double joules = 4.0 * world.energy.graspJoules;
    return planUtility(c1.p, p2, t1 + rest + 3.0 * world.task.manipulationSeconds, joules, world.task, world.energy);
  }

  // C or D with the first grasp by `firstArm` from `c1` (the utility-best cell of that arm's grid).
  // With a finite `rival` (the utility of the other arm assignment) the result is needed only when
  // it can reach it: otherwise the plan is returned infeasible with the note "dominated", which
  // oneAfterOtherBest never returns.
  PlanEvaluation oneAfterOther(PlanKind kind, const PlanObject& a, int ia, const PlanObject& b, int ib, Arm firstArm,
                               const PlaceChoice& c1, double rival = -kInf) {
    const Arm secondArm = firstArm == Arm::Right ? Arm::Left : Arm::Right;
    const GraspPlaceGrid& gb = b.byArm(secondArm);
    const std::string arms = std::string(toString(firstArm)) + " arm for " + a.name + ", " +
                             std::string(toString(secondArm)) + " arm for " + b.name;
    if (!c1.found) return infeasible(kind, noPlace(a.byArm(firstArm).probability, "to grasp " + a.name + " (" + arms + ")"));
    PlaceChoice c2;
    // u(plan) <= p1 w_S - w_T (t1 + 3 manipulations) + u(c2): the remaining legs and energy only lower it.
    const double t1 = costFrom(*fromRobot, c1.ix, c1.iy, c1.yaw).seconds;
    const double planOffset = c1.p * world.task.wSuccess - world.task.wTime * (t1 + 3.0 * world.task.manipulationSeconds);
    const std::shared_ptr<TravelTimeSearch> field1 = searchFromPlace(Pose2{c1.x, c1.y, c1.yaw});
    bool hopeless = false;
    c2 = choose(gb, *field1, rival, planOffset, &hopeless);
    if (hopeless) return infeasible(kind, "dominated");
    TravelTimeSearch& from1 = *field1;
    if (!c2.found)
      return infeasible(kind, noPlace(gb.probability, "to grasp " + b.name + " after " + a.name + " (" + arms + ")"));
    PlanEvaluation e;
    e.kind = kind;
    e.steps.push_back(graspStep(c1, *fromRobot, ia, firstArm));
    e.steps.push_back(graspStep(c2, from1, ib, secondArm));
    e.steps.push_back(putStep(e.steps.back(), ia < ib ? std::vector<int>{ia, ib} : std::vector<int>{ib, ia}));
    e.p[static_cast<std::size_t>(ia)] = c1.p;
    e.p[static_cast<std::size_t>(ib)] = c2.p;
    e.arm[static_cast<std::size_t>(ia)] = firstArm;
    e.arm[static_cast<std::size_t>(ib)] = secondArm;
    finish(e);
    return e;
  }

  // C or D: the better of the two arm assignments (ties: first grasp with the right arm).
  PlanEvaluation oneAfterOtherBest(PlanKind kind, const PlanObject& a, int ia, const PlanObject& b, int ib) {
    bool haveRight = false, haveLeft = false;
    for (const Arm arm : world.task.arms) (arm == Arm::Right ? haveRight : haveLeft) = true;
    if (!haveRight || !haveLeft) return infeasible(kind, "needs both arms in the task");
    const PlaceChoice c1r = choose(a.byArm(Arm::Right), *fromRobot);
    const PlaceChoice c1l = choose(a.byArm(Arm::Left), *fromRobot);
    // Branch and bound: the assignment with the higher bound first; the other is skipped (it
    // cannot win) when its bound is below what the first achieved. The result equals evaluating
    // both.
    const double bound[2] = {c1r.found ? oneAfterOtherBound(c1r, b.byArm(Arm::Left)) : -kInf,
                             c1l.found ? oneAfterOtherBound(c1l, b.byArm(Arm::Right)) : -kInf};
    const bool leftFirst = bound[1] > bound[0];
    PlanEvaluation r, l;
    const auto evaluate = [&](Arm arm, double rival) {
      (arm == Arm::Right ? r : l) = oneAfterOther(kind, a, ia, b, ib, arm, arm == Arm::Right ? c1r : c1l, rival);
    };
    evaluate(leftFirst ? Arm::Left : Arm::Right, -kInf);
    const PlanEvaluation& done = leftFirst ? l : r;
    const double otherBound = bound[leftFirst ? 0 : 1];
    const Arm other = leftFirst ? Arm::Right : Arm::Left;
    const bool skip = done.feasible && otherBound < done.utility - 1e-6;
    if (skip) return done;
    // The other assignment's search stops as soon as it cannot reach the first one's utility.
    evaluate(other, done.feasible ? done.utility : -kInf);
    if (done.feasible && !(other == Arm::Right ? r : l).feasible) return done;
    if (!r.feasible && !l.feasible) {
      r.note += "; " + l.note;
      return r;
    }
    if (!l.feasible) return r;
    if (!r.feasible) return l;
    return l.utility > r.utility ? l : r;
  }

  PlanEvaluation both(const BothPlaceGrid& g, double& p12) {
    p12 = 0.0;
    const PlaceChoice c = choose(g.probability, g.requiredYaw, g.support, *fromRobot);
    if (!c.found) return infeasible(PlanKind::E, noPlace(g.probability, "to grasp both objects at once"));
    const std::size_t i = g.probability.geometry().linearIndex(c.ix, c.iy);
    p12 = c.p;
    PlanStep s = graspStep(c, *fromRobot, 0, Arm::Right);
    s.kind = PlanStepKind::GraspBoth;
    s.objects = {0, 1};
    s.arms = g.scheme[i] == GraspScheme::LR ? std::vector<Arm>{Arm::Left, Arm::Right}
                                             : std::vector<Arm>{Arm::Right, Arm::Left};
    s.p = {g.pFirst.data()[i], g.pSecond.data()[i]};
    PlanEvaluation e;
    e.kind = PlanKind::E;
    e.steps.push_back(s);
    e.steps.push_back(putStep(e.steps.back(), {0, 1}));
    e.p = {s.p[0], s.p[1]};
    e.arm = {s.arms[0], s.arms[1]};
    finish(e);
    return e;
  }
};

void requireGeometry(const Grid& g, const GridGeometry& geometry, const char* what) {
  ARPLACE_REQUIRE(g.geometry() == geometry, what);
}

void requirePlanObject(const PlanObject& o, const GridGeometry& geometry) {
  const auto check = [&](const GraspPlaceGrid& g) {
    requireGeometry(g.probability, geometry, "plan object grids must match the world grid");
    requireGeometry(g.requiredYaw, geometry, "plan object yaw grids must match the world grid");
    ARPLACE_REQUIRE(g.arm.size() == geometry.cellCount(), "plan object arms must have one entry per cell");
  };
  check(o.anyArm);
  check(o.arms[0]);
  check(o.arms[1]);
}

}  // namespace

std::string_view toString(PlanKind kind) {
  switch (kind) {
    case PlanKind::A: return "A";
    case PlanKind::B: return "B";
    case PlanKind::C: return "C";
    case PlanKind::D: return "D";
    case PlanKind::E: return "E";
  }
  return "?";
}

std::string describePlan(PlanKind kind, const std::string& first, const std::string& second) {
  switch (kind) {
    case PlanKind::A: return "grasp " + first + " | put " + first + " | grasp " + second + " | put " + second;
    case PlanKind::B: return "grasp " + second + " | put " + second + " | grasp " + first + " | put " + first;
    case PlanKind::C: return "grasp " + first + " | grasp " + second + " with the other arm | put both";
    case PlanKind::D: return "grasp " + second + " | grasp " + first + " with the other arm | put both";
    case PlanKind::E: return "grasp " + first + " and " + second + " from one place | put both";
  }
  return "?";
}

std::string_view toString(PlanStepKind kind) {
  switch (kind) {
    case PlanStepKind::Grasp: return "grasp";
    case PlanStepKind::GraspBoth: return "grasp_both";
    case PlanStepKind::Put: return "put";
    case PlanStepKind::PutBoth: return "put_both";
  }
  return "?";
}

PlanObject makePlanObject(const std::string& name, const ObjectArplace& arplace, const Grid* occupancy,
                          const Grid* repeller) {
  PlanObject o;
  makePlanObjectInto(name, arplace, occupancy, repeller, o);
  return o;
}

void makePlanObjectInto(const std::string& name, const ObjectArplace& arplace, const Grid* occupancy,
                        const Grid* repeller, PlanObject& out) {
  const GridGeometry& geo = arplace.probability.geometry();
  ARPLACE_REQUIRE(!arplace.armGrids.empty() || arplace.sources.empty(),
                  "the ARPlace lacks its arm grids (QueryOptions::keepArmGrids)");
  ARPLACE_REQUIRE(arplace.label.size() == geo.cellCount(), "ARPlace labels must have one entry per cell");
  if (occupancy != nullptr) requireGeometry(*occupancy, geo, "occupancy grid must match the ARPlace's cells");
  if (repeller != nullptr) requireGeometry(*repeller, geo, "repeller grid must match the ARPlace's cells");
  for (const ArmDirectionGrid& d : arplace.armGrids)
    requireGeometry(d.probability, geo, "arm grids must match the ARPlace's cells");
  // Every grid below is 0 outside the ARPlace's support (ObjectArplace::support), so the work is
  // done on its window.
  const CellWindow window = supportWindow(arplace.probability, arplace.window());
  out.name = name;
  // Any arm: the object's own ARPlace and the source of each cell.
  GraspPlaceGrid& any = out.anyArm;
  clearGraspGrid(any, geo);
  {
    const float* const q = arplace.probability.data().data();
    float* const p = any.probability.data().data();
    float* const yaw = any.requiredYaw.data().data();
    forEachCellIn(geo, window, [&](std::size_t i) {
      p[i] = q[i];
      const int label = arplace.label[i];
      if (label < 0) return;
      ARPLACE_REQUIRE(static_cast<std::size_t>(label) < arplace.sources.size(), "ARPlace label out of range");
      const ArplaceSource& source = arplace.sources[static_cast<std::size_t>(label)];
      yaw[i] = static_cast<float>(source.yaw);
      any.arm[i] = static_cast<std::int8_t>(source.arm);
    });
  }
  refine(any.probability, occupancy, repeller, window);
  clearEmpty(any, window);
  any.support = window;
  // One arm: the max over its facing directions (the first direction on ties).
  for (const Arm arm : {Arm::Right, Arm::Left}) {
    GraspPlaceGrid& g = out.arms[static_cast<std::size_t>(arm)];
    clearGraspGrid(g, geo);
    float* const p = g.probability.data().data();
    float* const yaw = g.requiredYaw.data().data();
    for (const ArmDirectionGrid& d : arplace.armGrids) {
      if (d.arm != arm) continue;
      const float* const q = d.probability.data().data();
      forEachCellIn(geo, window, [&](std::size_t i) {
        if (q[i] > p[i]) {
          p[i] = q[i];
          yaw[i] = static_cast<float>(d.yaw);
          g.arm[i] = static_cast<std::int8_t>(arm);
        }
      });
    }
    refine(g.probability, occupancy, repeller, window);
    clearEmpty(g, window);
    g.support = window;
  }
}

BothPlaceGrid makeBothPlaceGrid(const TwoObjectArplace& two, const ObjectArplace& first, const ObjectArplace& second,
                                const Grid* occupancy, const Grid* repeller) {
  BothPlaceGrid b;
  makeBothPlaceGridInto(two, first, second, occupancy, repeller, b);
  return b;
}

void makeBothPlaceGridInto(const TwoObjectArplace& two, const ObjectArplace& first, const ObjectArplace& second,
                           const Grid* occupancy, const Grid* repeller, BothPlaceGrid& b) {
  const GridGeometry& geo = two.probability.geometry();
  requireGeometry(first.probability, geo, "first ARPlace must match the two-object grid");
  requireGeometry(second.probability, geo, "second ARPlace must match the two-object grid");
  ARPLACE_REQUIRE(two.scheme.size() == geo.cellCount() && two.yaw.size() == geo.cellCount(),
                  "two-object ARPlace must have one scheme and yaw per cell");
  if (occupancy != nullptr) requireGeometry(*occupancy, geo, "occupancy grid must match the two-object grid");
  if (repeller != nullptr) requireGeometry(*repeller, geo, "repeller grid must match the two-object grid");
  // The scheme is None wherever p12 = 0 (two_objects.hpp), and p12 > 0 only where both ARPlaces
  // are: the work is done on p12's window.
  const CellWindow window = supportWindow(two.probability, first.window().intersect(second.window()));
  const CellWindow written = b.support ? *b.support : CellWindow::all(geo);
  refill(b.probability, geo, 0.0f, written);
  refill(b.requiredYaw, geo, kNaN, written);
  refill(b.pFirst, geo, 0.0f, written);
  refill(b.pSecond, geo, 0.0f, written);
  refill(b.scheme, geo, GraspScheme::None, written);
  const float* const p12 = two.probability.data().data();
  float* const p = b.probability.data().data();
  float* const yaw = b.requiredYaw.data().data();
  float* const f1 = b.pFirst.data().data();
  float* const f2 = b.pSecond.data().data();
  forEachCellIn(geo, window, [&](std::size_t i) {
    p[i] = p12[i];
    const GraspScheme s = two.scheme[i];
    b.scheme[i] = s;
    if (s == GraspScheme::None) return;
    yaw[i] = static_cast<float>(two.yaw[i]);
    const Arm arm1 = s == GraspScheme::RL ? Arm::Right : Arm::Left;
    const Arm arm2 = s == GraspScheme::RL ? Arm::Left : Arm::Right;
    if (const ArmDirectionGrid* g = findArmGrid(first, arm1, two.yaw[i])) f1[i] = g->probability.data()[i];
    if (const ArmDirectionGrid* g = findArmGrid(second, arm2, two.yaw[i])) f2[i] = g->probability.data()[i];
  });
  refine(b.probability, occupancy, repeller, window);
  refine(b.pFirst, occupancy, repeller, window);
  refine(b.pSecond, occupancy, repeller, window);
  forEachCellIn(geo, window, [&](std::size_t i) {
    if (!(p[i] > 0.0f)) yaw[i] = kNaN;
  });
  b.support = window;
}

PlanWorld makePlanWorld(const Scene& scene, const GridGeometry& geometry, double robotRadius,
                        const MotionModel& motion, const EnergyModel& energy) {
  if (!scene.putDown)
    throw InvalidInput(scene.source, "put_down", "plans need a put-down pose (put_down: [x, y, yaw]), the scene has none");
  PlanWorld w;
  w.blocked = blockedCells(scene, geometry, robotRadius);
  w.robot = scene.robot.pose;
  w.putDown = *scene.putDown;
  w.task = scene.task;
  w.motion = motion;
  w.energy = energy;
  return w;
}

double planUtility(double pFirst, double pSecond, double seconds, double joules, const TaskWeights& task,
                   const EnergyModel& energy) {
  ARPLACE_REQUIRE(std::isfinite(task.wSuccess) && task.wSuccess >= 0.0, "w_success must be finite and >= 0");
  ARPLACE_REQUIRE(std::isfinite(task.wTime) && task.wTime >= 0.0, "w_time must be finite and >= 0");
  ARPLACE_REQUIRE(std::isfinite(task.wEnergy) && task.wEnergy >= 0.0, "w_energy must be finite and >= 0");
  ARPLACE_REQUIRE(task.wEnergy == 0.0 || (std::isfinite(energy.chargeWatts) && energy.chargeWatts > 0.0),
                  "charge power must be > 0 when w_energy > 0");
  if (!std::isfinite(seconds)) return -kInf;
  double u = (pFirst + pSecond) * task.wSuccess;
  if (task.wTime != 0.0) u -= task.wTime * seconds;
  if (task.wEnergy != 0.0) {
    if (!std::isfinite(joules)) return -kInf;
    u -= task.wEnergy * joules / energy.chargeWatts;
  }
  return u;
}

std::optional<PlanKind> selectByThreshold(const std::array<PlanEvaluation, kPlanCount>& plans, double twoObjectP,
                                          double threshold) {
  const PlanEvaluation& e = plans[static_cast<std::size_t>(PlanKind::E)];
  if (e.feasible && twoObjectP >= threshold) return PlanKind::E;
  std::optional<PlanKind> best;
  for (const PlanKind k : {PlanKind::A, PlanKind::B, PlanKind::C, PlanKind::D}) {
    const PlanEvaluation& p = plans[static_cast<std::size_t>(k)];
    if (p.feasible && (!best || p.utility > plans[static_cast<std::size_t>(*best)].utility)) best = k;
  }
  if (!best && e.feasible) return PlanKind::E;  // no one-at-a-time plan is left
  return best;
}

TwoObjectPlans evaluatePlans(const PlanWorld& world, const PlanObject& first, const PlanObject& second,
                             const BothPlaceGrid& both, TravelTimeSearch* fromRobot, PlanFieldCache* cache) {
  const auto start = std::chrono::steady_clock::now();
  const GridGeometry& geo = world.blocked.geometry();
  requirePlanObject(first, geo);
  requirePlanObject(second, geo);
  requireGeometry(both.probability, geo, "two-object grid must match the world grid");
  requireGeometry(both.requiredYaw, geo, "two-object yaw grid must match the world grid");
  requireGeometry(both.pFirst, geo, "two-object factor grid must match the world grid");
  requireGeometry(both.pSecond, geo, "two-object factor grid must match the world grid");
  ARPLACE_REQUIRE(both.scheme.size() == geo.cellCount(), "two-object schemes must have one entry per cell");
  validateMotionModel(world.motion, "plans");
  validateEnergyModel(world.energy, "plans");
  checkTask(world.task);
  if (!world.putDown.isFinite() || !geo.cellOf(world.putDown.translation()))
    throw InvalidInput("plans", "put_down",
                       "the put-down pose (" + std::to_string(world.putDown.x) + ", " + std::to_string(world.putDown.y) +
                           ") must be finite and inside the grid");
  if (fromRobot != nullptr) {
    ARPLACE_REQUIRE(fromRobot->started() && fromRobot->field().geometry() == geo,
                    "the robot's travel-time search must be started on the world grid");
  }

  Evaluator ev(world);
  ev.cache = cache;
  if (cache != nullptr) PlanFieldAccess::prepare(*cache, world);
  std::shared_ptr<TravelTimeSearch> robotSearch;
  ev.givenRobot = fromRobot;
  if (fromRobot == nullptr) {
    robotSearch = ev.newSearch(world.robot, world.motion);
    fromRobot = robotSearch.get();
  }
  ev.fromRobot = fromRobot;
  // Driving from the put-down pose (A, B) and to it (every plan): one search when the model is its
  // own reversal (equal forward and backward speeds and equal turn speeds, as the B21r's).
  const MotionModel back = reversed(world.motion);
  const auto putDownSearch = [&](bool backwards) {
    const auto make = [&] { return ev.newSearch(world.putDown, backwards ? back : world.motion); };
    std::shared_ptr<TravelTimeSearch> f = cache != nullptr ? PlanFieldAccess::putDown(*cache, backwards, make) : make();
    ev.use(*f);
    ev.held.push_back(f);
    return f;
  };
  // (Evaluator::held keeps them alive.)
  ev.toPutDown = putDownSearch(true).get();
  const bool symmetric = sameMotion(back, world.motion);
  ev.fromPutDown = symmetric ? ev.toPutDown : putDownSearch(false).get();
  ev.putDownCell = *geo.cellOf(world.putDown.translation());
  ev.putDownBlocked = world.blocked.at(ev.putDownCell(0), ev.putDownCell(1)) > 0.5f;

  TwoObjectPlans out;
  out.objects = {first.name, second.name};
  out.threshold = world.task.twoObjectThreshold;
  auto& plans = out.plans;
  plans[0] = ev.oneAtATime(PlanKind::A, first, 0, second, 1);
  plans[1] = ev.oneAtATime(PlanKind::B, second, 1, first, 0);
  plans[2] = ev.oneAfterOtherBest(PlanKind::C, first, 0, second, 1);
  plans[3] = ev.oneAfterOtherBest(PlanKind::D, second, 1, first, 0);
  plans[4] = ev.both(both, out.twoObjectP);
  if (ev.putDownBlocked)
    for (PlanEvaluation& p : plans)
      if (!p.feasible) p.note += " (the put-down pose lies inside a table or obstacle grown by the robot's radius)";
  for (const PlanEvaluation& p : plans)
    if (p.feasible && (!out.best || p.utility > plans[static_cast<std::size_t>(*out.best)].utility)) out.best = p.kind;
  out.byThreshold = selectByThreshold(plans, out.twoObjectP, out.threshold);
  out.dijkstraRuns = ev.runs;
  out.statesSettled = ev.settled();
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace arplace

#pragma once
/// @file travel_time.hpp
/// The robot's estimated travel time to every cell of a grid in one run (dissertation 6.2.3 and
/// 6.2.3.1): Dijkstra's algorithm over the lattice of cells x 8 headings with the B21r's motion
/// model (synchro drive: move forward or backward to the neighbouring cell along the heading, turn
/// 45 degrees in place to the left or right).
///
/// Lattice. Heading k (0..7) has yaw k * pi/4 (0 = +x, 2 = +y, 4 = -x, 6 = -y); the neighbour
/// along heading k is (ix, iy) + d_k with d_0 = (1, 0), d_1 = (1, 1), d_2 = (0, 1), ... A straight
/// move is one cell long (resolution r), a diagonal one r*sqrt(2). A diagonal move is forbidden
/// when both cells beside it (the two orthogonal neighbours it passes between) are blocked, so the
/// robot does not slip through a pinch point of grown obstacles. Blocked cells (passability.hpp)
/// are never entered.
///
/// Start. The robot's position is snapped to the cell that contains it (its centre is at most
/// r/sqrt(2) away, i.e. at most 0.35 s of driving at 5 cm and 0.1 m/s is ignored); its yaw is NOT
/// snapped: every heading k starts with the exact time of turning in place from the robot's yaw to
/// heading k (the faster of the two directions). The start cell is passable even when the mask
/// blocks it (the robot is there), but no move enters a blocked cell.
///
/// Goal. A robot that grasps must end facing the table edge (docs/design.md §2), so the time to a cell
/// for a required yaw psi is min over k of T(cell, k) + turn(heading k -> psi), the exact final
/// turn in place. What remains of the discretisation: paths run along the 8 lattice directions
/// only (a straight line at 22.5 degrees is up to 8 % longer on the lattice), and the robot moves
/// between cell centres. At the start cell itself the robot may also just turn from its yaw.
///
/// Unreachable states and cells have time +infinity.

#include "arplace/geometry/pose.hpp"
#include "arplace/grid/grid.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

namespace arplace {

/// Speeds of the drive (dissertation 6.2.3.1; defaults are the B21r's measured values).
struct MotionModel {
  double forwardSpeed = 0.1;                 ///< v_for [m/s]
  double backwardSpeed = 0.1;                ///< v_back [m/s]
  double turnLeftSpeed = 6.0 * kPi / 180.0;  ///< v_left, counter-clockwise [rad/s]
  double turnRightSpeed = 6.0 * kPi / 180.0; ///< v_right, clockwise [rad/s]
};

/// Checks that every speed is in [1e-3, 1e9] (m/s forward and backward, rad/s turning).
/// @throws InvalidInput naming `source` and the field, e.g. "motion.forward_speed"
void validateMotionModel(const MotionModel& model, std::string_view source = "");

inline constexpr int kHeadingCount = 8;

/// Yaw of heading k (k * pi/4 normalised to (-pi, pi]) [rad]. @throws PreconditionError outside 0..7
double headingYaw(int heading);
/// Cell step (dx, dy) of heading k. @throws PreconditionError outside 0..7
Index2 headingStep(int heading);
/// The heading nearest to `yaw` [rad]; exactly half-way (22.5 deg + k * 45 deg) goes to the heading
/// of larger |k| in (-4, 4] (std::lround). @throws PreconditionError for a non-finite yaw
int nearestHeading(double yaw);

/// A turn in place.
struct Turn {
  double seconds = 0.0;  ///< [s]
  double radians = 0.0;  ///< angle turned, >= 0 [rad]
};
/// The faster way of turning in place from yaw `from` to yaw `to` [rad]: left by the
/// counter-clockwise angle or right by the clockwise one.
Turn fastestTurn(double from, double to, const MotionModel& model);

/// Cost of driving to a state: time, and the distance and rotation along the fastest path (for the
/// energy model of utility.hpp). +infinity everywhere when unreachable.
struct TravelCost {
  double seconds = std::numeric_limits<double>::infinity();  ///< [s]
  double metres = std::numeric_limits<double>::infinity();   ///< driven, forward + backward [m]
  double radians = std::numeric_limits<double>::infinity();  ///< turned in place [rad]
  bool reachable() const { return seconds < std::numeric_limits<double>::infinity(); }
};

/// The final turns in place from each of the 8 headings to one yaw (fastestTurn), computed once for
/// many TravelTimeField::costTo calls with that yaw.
struct FinalTurns {
  double yaw = 0.0;                           ///< [rad]
  std::array<Turn, kHeadingCount> fromHeading;  ///< fastestTurn(headingYaw(k), yaw)
};

class TravelTimeField;

/// The FinalTurns of the last few yaws asked of one field: a grid's cells need few distinct yaws
/// (one per table edge), often interleaved, and each FinalTurns costs 8 angle normalisations.
/// Not thread-safe; keep one per loop.
class FinalTurnsCache {
 public:
  explicit FinalTurnsCache(const TravelTimeField& field) : field_(&field) {}
  /// field.finalTurns(yaw), computed once per yaw while it stays among the last 8 yaws.
  /// @throws PreconditionError for a non-finite yaw
  const FinalTurns& operator()(double yaw);

 private:
  const TravelTimeField* field_;
  std::array<FinalTurns, 8> turns_{};
  int size_ = 0;
  int next_ = 0;  // the slot replaced next when all are used
};

/// Per-cell travel costs for the required yaw of each cell.
struct TravelCostGrids {
  Grid seconds;  ///< [s], +inf unreachable
  Grid metres;   ///< [m], +inf unreachable
  Grid radians;  ///< [rad], +inf unreachable
};

/// The result of one Dijkstra run: the cost of every (cell, heading) state from the start.
/// Value type; produced by TravelTimePlanner.
class TravelTimeField {
 public:
  TravelTimeField() = default;

  const GridGeometry& geometry() const { return geometry_; }
  const MotionModel& model() const { return model_; }
  /// The cell the start was snapped to.
  Index2 startCell() const { return startCell_; }
  /// The robot's start yaw (not snapped) [rad].
  double startYaw() const { return startYaw_; }

  /// Time to reach cell (ix, iy) facing heading k [s]; +inf if unreachable.
  /// @throws PreconditionError outside the grid or for k outside 0..7
  double seconds(int ix, int iy, int heading) const;
  /// Time, distance and rotation to reach (ix, iy) facing heading k.
  TravelCost cost(int ix, int iy, int heading) const;

  /// Cost of reaching (ix, iy) and ending with yaw `yaw` [rad] (exact final turn, see file doc).
  /// @throws PreconditionError outside the grid or for a non-finite yaw
  TravelCost costTo(int ix, int iy, double yaw) const;
  /// costTo(...).seconds.
  double timeTo(int ix, int iy, double yaw) const { return costTo(ix, iy, yaw).seconds; }
  /// costTo(ix, iy, turns.yaw) with the turns precomputed (finalTurns(yaw)): the same result.
  TravelCost costTo(int ix, int iy, const FinalTurns& turns) const;
  /// The final turns to `yaw` with this field's motion model. @throws PreconditionError for a non-finite yaw
  FinalTurns finalTurns(double yaw) const;
  /// Cost to the cell containing world point `p` [m]; unreachable (infinite) outside the grid.
  TravelCost costTo(const Vector2& p, double yaw) const;
  /// Cheapest over all final yaws (orientation-free goal) of cell (ix, iy).
  TravelCost costAnyYaw(int ix, int iy) const;

  /// Times of heading k for every cell [s] (float, +inf unreachable), Fig. 6.6.
  Grid headingGrid(int heading) const;
  /// The time up to which every state is exact [s]: +inf for a complete field. A field of
  /// TravelTimePlanner::computeUpTo is exact for the states (and the costTo of the cells) up to
  /// this time; every other state is later than it, and holds an upper bound or +inf.
  double exactUpTo() const { return exactUpTo_; }
  bool complete() const { return exactUpTo_ == std::numeric_limits<double>::infinity(); }
  /// The time of the last state settled [s] (0 before any): for a complete field, the latest time
  /// of any reachable state. A search stopped at a limit L is complete exactly when every
  /// reachable state takes at most L, so a complete field with latestSettled() <= L is what a
  /// search stopped at L gives, and any other field is not.
  double latestSettled() const { return latestSettled_; }

  /// Times with the same final yaw in every cell [s] (+inf unreachable).
  Grid timeGrid(double yaw) const;
  /// Costs with the final yaw `requiredYaw` of each cell [rad]; a NaN yaw means any final yaw
  /// (costAnyYaw). @throws PreconditionError if the geometries differ
  TravelCostGrids costGrids(const Grid& requiredYaw) const;
  /// Same, writing into `out` (re-using its buffers).
  void costGridsInto(const Grid& requiredYaw, TravelCostGrids& out) const;

 private:
  friend class TravelTimePlanner;
  GridGeometry geometry_;
  MotionModel model_;
  Index2 startCell_ = Index2(-1, -1);
  double startYaw_ = 0.0;
  double exactUpTo_ = std::numeric_limits<double>::infinity();
  double latestSettled_ = 0.0;
  // Per state (linearIndex(ix, iy) * 8 + k); the three costs of a state side by side (one cache
  // line holds half a cell's headings).
  struct StateCost {
    double seconds;
    float metres;
    float radians;
  };
  std::vector<StateCost> states_;
  // The states a search has given a finite time (each once, when first reached): every other state
  // is +inf, so the next search into this field resets only these (a bounded search costs what it
  // visits, not the grid). `tracked_` is false until a search has filled the field.
  std::vector<std::int32_t> reached_;
  bool tracked_ = false;
};

/// Dijkstra over cells x headings. Every edge of the lattice has one of six costs, so instead of a
/// binary heap the search keeps one FIFO queue per edge cost (each is sorted automatically, because
/// states are settled in non-decreasing time) and pops the smallest front: exact Dijkstra with O(1)
/// queue operations, O(S) for S = 8 * cells states (4 successors each). Entries made stale by a
/// faster path are skipped when popped (lazy deletion), and the mask has a frame of blocked cells,
/// so a move needs no bounds check. The queues (buffers as large as the search's front) and
/// the mask copy are kept between runs: once warmed up on a grid of at most the same size, a run
/// does not allocate (the output field's buffers are re-used too). A run into a field of the same
/// geometry resets only the states the previous run reached, so a run that stops early
/// (computeUpTo) costs what it visits plus copying the mask, not 8 states per cell of the grid.
class TravelTimePlanner {
 public:
  /// Computes the travel time from `start` (world pose) to every state of the grid of `blocked`
  /// (1 = blocked, 0 = free; passability.hpp) into `out`, re-using its buffers.
  /// @throws InvalidInput for a non-finite start or a start outside the grid (field "start"), or a
  ///         bad motion model (validateMotionModel)
  void compute(const Grid& blocked, const Pose2& start, const MotionModel& model, TravelTimeField& out);

  /// Convenience: a new field.
  TravelTimeField compute(const Grid& blocked, const Pose2& start, const MotionModel& model = {});

  /// compute(), stopped once every state that takes at most `limitSeconds` is settled: `out` is
  /// exact up to that time (TravelTimeField::exactUpTo); the later states hold upper bounds
  /// (later than the limit) or +inf. For a caller that needs only the nearer part of the field,
  /// e.g. the best utility when u = p w_S - w_T t cannot be beaten by a cell reached later.
  /// Equal to compute() for limitSeconds = +inf. @throws as compute(), and InvalidInput for a NaN limit
  void computeUpTo(const Grid& blocked, const Pose2& start, const MotionModel& model, double limitSeconds,
                   TravelTimeField& out);
  /// computeUpTo() from another start on the mask of this planner's last run (which is not copied
  /// again): the same field as computeUpTo with that mask, bit for bit.
  /// @throws PreconditionError before any run; as computeUpTo otherwise
  void restartUpTo(const Pose2& start, const MotionModel& model, double limitSeconds, TravelTimeField& out);
  /// Continues the last computeUpTo() (or compute()) of this planner into the same `out`, up to a
  /// later limit: the result equals computeUpTo() with that limit, bit for bit.
  /// @throws PreconditionError if `out` is not the field of this planner's last run
  void resume(double limitSeconds, TravelTimeField& out);

  /// States popped from the heap in the last run (settled states).
  std::size_t settledStates() const { return settled_; }
  /// Whether cell (ix, iy) is blocked in the mask of the last run (cells outside the grid are):
  /// no state of a blocked cell is ever reached, except the start cell's.
  bool blocked(int ix, int iy) const;

 private:
  void search(double limitSeconds, TravelTimeField& out);
  static void checkRun(const GridGeometry& g, const Pose2& start, const MotionModel& model, double limitSeconds);
  // Seeds `out` from `start` on the current mask and searches up to the limit.
  void begin(const Pose2& start, const MotionModel& model, double limitSeconds, TravelTimeField& out);

  struct QueueEntry {
    double seconds;
    std::int32_t state;
    std::int32_t paddedCell;  // the state's cell in blocked_ (saves dividing by the width)
  };
  // One FIFO queue per edge cost (turn left, turn right, forward/backward straight/diagonal) and
  // one for the start's seeds; see compute().
  static constexpr int kTurnLeftQueue = 0;
  static constexpr int kTurnRightQueue = 1;
  static constexpr int kForwardStraightQueue = 2;
  static constexpr int kForwardDiagonalQueue = 3;
  static constexpr int kBackwardStraightQueue = 4;
  static constexpr int kBackwardDiagonalQueue = 5;
  static constexpr int kSeedQueue = 6;
  static constexpr int kQueueCount = 7;
  // A FIFO queue whose memory is the most entries queued at once (the search's front), not every
  // entry ever queued: when the buffer is full the queued entries slide to its front, and it grows
  // only when they fill more than half of it.
  class Fifo {
   public:
    bool empty() const { return head_ == tail_; }
    const QueueEntry& front() const { return buffer_[head_]; }
    void pop() { ++head_; }
    void push(const QueueEntry& e) {
      if (tail_ == buffer_.size()) makeRoom();
      buffer_[tail_++] = e;
    }
    void clear() { head_ = tail_ = 0; }

   private:
    void makeRoom();
    std::vector<QueueEntry> buffer_;
    std::size_t head_ = 0, tail_ = 0;
  };
  std::array<Fifo, kQueueCount> queues_;
  std::vector<std::uint8_t> blocked_;   // per cell, with a frame of blocked cells around the grid
  std::size_t settled_ = 0;
  // The search of the last run (for resume()).
  const TravelTimeField* field_ = nullptr;
  GridGeometry geometry_;       // of the last run's mask
  int width_ = 0, height_ = 0;  // of the last run's grid (0 before any: every cell is blocked())
  MotionModel model_;
};

/// One-shot convenience: TravelTimePlanner().compute(blocked, start, model).
TravelTimeField computeTravelTime(const Grid& blocked, const Pose2& start, const MotionModel& model = {});

}  // namespace arplace

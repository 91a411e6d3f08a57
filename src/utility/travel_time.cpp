#include "arplace/utility/travel_time.hpp"

#include "arplace/base/error.hpp"
#include "arplace/base/text.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace arplace {
namespace {

constexpr double kEighth = kPi / 4.0;
constexpr std::array<int, kHeadingCount> kStepX{1, 1, 0, -1, -1, -1, 0, 1};
constexpr std::array<int, kHeadingCount> kStepY{0, 1, 1, 1, 0, -1, -1, -1};

void requireHeading(int heading) {
  ARPLACE_REQUIRE(heading >= 0 && heading < kHeadingCount, "heading must be in 0..7");
}

// Speeds [m/s or rad/s] within which every travel time of a valid grid is finite and exact enough:
// 1e-3 m/s over the longest path of a 4,000,000-cell grid is about 1e10 s.
constexpr double kMinSpeed = 1e-3, kMaxSpeed = 1e9;  // 1e9: a practically instant turn

void checkSpeed(double v, std::string_view source, const char* field) {
  if (!(v >= kMinSpeed && v <= kMaxSpeed))
    throw InvalidInput(source, field,
                       "must be a speed in [" + shortestDecimal(kMinSpeed) + ", " + shortestDecimal(kMaxSpeed) +
                           "], got " + shortestDecimal(v));
}

}  // namespace

void validateMotionModel(const MotionModel& model, std::string_view source) {
  checkSpeed(model.forwardSpeed, source, "motion.forward_speed");
  checkSpeed(model.backwardSpeed, source, "motion.backward_speed");
  checkSpeed(model.turnLeftSpeed, source, "motion.turn_left_speed");
  checkSpeed(model.turnRightSpeed, source, "motion.turn_right_speed");
}

double headingYaw(int heading) {
  requireHeading(heading);
  return normalizeAngle(heading * kEighth);
}

Index2 headingStep(int heading) {
  requireHeading(heading);
  return {kStepX[heading], kStepY[heading]};
}

int nearestHeading(double yaw) {
  ARPLACE_REQUIRE(std::isfinite(yaw), "yaw must be finite");
  const long k = std::lround(normalizeAngle(yaw) / kEighth);  // -4..4
  return static_cast<int>(((k % kHeadingCount) + kHeadingCount) % kHeadingCount);
}

Turn fastestTurn(double from, double to, const MotionModel& model) {
  double left = normalizeAngle(to - from);  // (-pi, pi]
  if (left < 0.0) left += 2.0 * kPi;        // counter-clockwise angle in [0, 2 pi)
  if (left == 0.0) return {0.0, 0.0};
  const double right = 2.0 * kPi - left;
  const double tLeft = left / model.turnLeftSpeed;
  const double tRight = right / model.turnRightSpeed;
  return tLeft <= tRight ? Turn{tLeft, left} : Turn{tRight, right};
}

// ---------------------------------------------------------------------------------------------
// TravelTimeField

double TravelTimeField::seconds(int ix, int iy, int heading) const {
  ARPLACE_REQUIRE(ix >= 0 && ix < geometry_.width && iy >= 0 && iy < geometry_.height, "cell outside the grid");
  requireHeading(heading);
  return states_[geometry_.linearIndex(ix, iy) * kHeadingCount + heading].seconds;
}

TravelCost TravelTimeField::cost(int ix, int iy, int heading) const {
  const double t = seconds(ix, iy, heading);
  const StateCost& s = states_[geometry_.linearIndex(ix, iy) * kHeadingCount + heading];
  if (!(t < kInf)) return {};
  return {t, s.metres, s.radians};
}

TravelCost TravelTimeField::costTo(int ix, int iy, double yaw) const {
  ARPLACE_REQUIRE(std::isfinite(yaw), "final yaw must be finite");
  return costTo(ix, iy, finalTurns(yaw));
}

FinalTurns TravelTimeField::finalTurns(double yaw) const {
  ARPLACE_REQUIRE(std::isfinite(yaw), "final yaw must be finite");
  FinalTurns out;
  out.yaw = yaw;
  for (int k = 0; k < kHeadingCount; ++k) out.fromHeading[k] = fastestTurn(headingYaw(k), yaw, model_);
  return out;
}

const FinalTurns& FinalTurnsCache::operator()(double yaw) {
  for (int i = 0; i < size_; ++i)
    if (turns_[static_cast<std::size_t>(i)].yaw == yaw) return turns_[static_cast<std::size_t>(i)];
  constexpr int kSlots = static_cast<int>(std::tuple_size_v<decltype(turns_)>);
  int slot = next_;
  if (size_ < kSlots)
    slot = size_++;
  else
    next_ = (next_ + 1) % kSlots;
  FinalTurns& out = turns_[static_cast<std::size_t>(slot)];
  out = field_->finalTurns(yaw);
  return out;
}

TravelCost TravelTimeField::costTo(int ix, int iy, const FinalTurns& turns) const {
  ARPLACE_REQUIRE(ix >= 0 && ix < geometry_.width && iy >= 0 && iy < geometry_.height, "cell outside the grid");
  const StateCost* const s = &states_[geometry_.linearIndex(ix, iy) * kHeadingCount];
  // The first heading of least total time (strictly smaller replaces), without branches.
  double bestSeconds = s[0].seconds + turns.fromHeading[0].seconds;
  int bestK = 0;
  for (int k = 1; k < kHeadingCount; ++k) {
    const double total = s[k].seconds + turns.fromHeading[k].seconds;
    const bool better = total < bestSeconds;
    bestSeconds = better ? total : bestSeconds;
    bestK = better ? k : bestK;
  }
  TravelCost best;
  if (bestSeconds < kInf)
    best = {bestSeconds, s[bestK].metres, s[bestK].radians + turns.fromHeading[bestK].radians};
  if (ix == startCell_.x() && iy == startCell_.y()) {
    // Just turning in place from the start yaw, unless a path through the headings is faster.
    const Turn turn = fastestTurn(startYaw_, turns.yaw, model_);
    if (!(bestSeconds < turn.seconds)) best = {turn.seconds, 0.0, turn.radians};
  }
  return best;
}

TravelCost TravelTimeField::costTo(const Vector2& p, double yaw) const {
  const std::optional<Index2> cell = geometry_.cellOf(p);
  if (!cell) return {};
  return costTo(cell->x(), cell->y(), yaw);
}

TravelCost TravelTimeField::costAnyYaw(int ix, int iy) const {
  ARPLACE_REQUIRE(ix >= 0 && ix < geometry_.width && iy >= 0 && iy < geometry_.height, "cell outside the grid");
  if (ix == startCell_.x() && iy == startCell_.y()) return {0.0, 0.0, 0.0};
  const StateCost* const s = &states_[geometry_.linearIndex(ix, iy) * kHeadingCount];
  double bestSeconds = s[0].seconds;
  int bestK = 0;
  for (int k = 1; k < kHeadingCount; ++k) {
    const bool better = s[k].seconds < bestSeconds;
    bestSeconds = better ? s[k].seconds : bestSeconds;
    bestK = better ? k : bestK;
  }
  if (!(bestSeconds < kInf)) return {};
  return {bestSeconds, s[bestK].metres, s[bestK].radians};
}

Grid TravelTimeField::headingGrid(int heading) const {
  requireHeading(heading);
  Grid out(geometry_, 0.0f);
  std::span<float> data = out.data();
  for (std::size_t c = 0; c < data.size(); ++c) data[c] = static_cast<float>(states_[c * kHeadingCount + heading].seconds);
  return out;
}

Grid TravelTimeField::timeGrid(double yaw) const {
  Grid out(geometry_, 0.0f);
  for (int iy = 0; iy < geometry_.height; ++iy)
    for (int ix = 0; ix < geometry_.width; ++ix) out.at(ix, iy) = static_cast<float>(timeTo(ix, iy, yaw));
  return out;
}

TravelCostGrids TravelTimeField::costGrids(const Grid& requiredYaw) const {
  TravelCostGrids out;
  costGridsInto(requiredYaw, out);
  return out;
}

void TravelTimeField::costGridsInto(const Grid& requiredYaw, TravelCostGrids& out) const {
  ARPLACE_REQUIRE(requiredYaw.geometry() == geometry_, "required-yaw grid must have the travel-time geometry");
  out.seconds.reset(geometry_);
  out.metres.reset(geometry_);
  out.radians.reset(geometry_);
  FinalTurnsCache turns(*this);
  for (int iy = 0; iy < geometry_.height; ++iy) {
    for (int ix = 0; ix < geometry_.width; ++ix) {
      const float yaw = requiredYaw.at(ix, iy);
      ARPLACE_REQUIRE(!std::isinf(yaw), "required yaw must be finite or NaN");
      const TravelCost c = std::isnan(yaw) ? costAnyYaw(ix, iy) : costTo(ix, iy, turns(yaw));
      out.seconds.at(ix, iy) = static_cast<float>(c.seconds);
      out.metres.at(ix, iy) = static_cast<float>(c.metres);
      out.radians.at(ix, iy) = static_cast<float>(c.radians);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// TravelTimePlanner

TravelTimeField TravelTimePlanner::compute(const Grid& blocked, const Pose2& start, const MotionModel& model) {
  TravelTimeField out;
  compute(blocked, start, model, out);
  return out;
}

void TravelTimePlanner::compute(const Grid& blocked, const Pose2& start, const MotionModel& model,
                                TravelTimeField& out) {
  computeUpTo(blocked, start, model, kInf, out);
}

void TravelTimePlanner::computeUpTo(const Grid& blocked, const Pose2& start, const MotionModel& model,
                                    double limitSeconds, TravelTimeField& out) {
  const GridGeometry& g = blocked.geometry();
  ARPLACE_REQUIRE(g.cellCount() * kHeadingCount < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()),
                  "grid too large for the travel-time lattice");
  checkRun(g, start, model, limitSeconds);
  // The mask with a frame of blocked cells: a move off the grid is a move into a blocked cell.
  const int w = g.width;
  const int h = g.height;
  const std::size_t pw = static_cast<std::size_t>(w) + 2;
  blocked_.assign(pw * static_cast<std::size_t>(h + 2), 1);
  const std::span<const float> mask = blocked.data();
  for (int iy = 0; iy < h; ++iy) {
    const float* const row = mask.data() + static_cast<std::size_t>(iy) * static_cast<std::size_t>(w);
    std::uint8_t* const framed = blocked_.data() + static_cast<std::size_t>(iy + 1) * pw + 1;
    for (int ix = 0; ix < w; ++ix) framed[ix] = row[ix] != 0.0f ? 1 : 0;
  }
  geometry_ = g;
  width_ = w;
  height_ = h;
  begin(start, model, limitSeconds, out);
}

void TravelTimePlanner::restartUpTo(const Pose2& start, const MotionModel& model, double limitSeconds,
                                    TravelTimeField& out) {
  ARPLACE_REQUIRE(width_ > 0, "restartUpTo() needs an earlier run's mask");
  checkRun(geometry_, start, model, limitSeconds);
  begin(start, model, limitSeconds, out);
}

void TravelTimePlanner::checkRun(const GridGeometry& g, const Pose2& start, const MotionModel& model,
                                 double limitSeconds) {
  if (std::isnan(limitSeconds)) throw InvalidInput("", "limit", "the time limit must not be NaN");
  validateMotionModel(model);
  if (!start.isFinite()) throw InvalidInput("", "start", "robot pose must be finite");
  if (!g.cellOf(start.translation()))
    throw InvalidInput("", "start",
                       "robot position (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                           ") is outside the grid");
}

void TravelTimePlanner::begin(const Pose2& start, const MotionModel& model, double limitSeconds, TravelTimeField& out) {
  const GridGeometry& g = geometry_;
  const Index2 startCell = *g.cellOf(start.translation());
  const std::size_t states = g.cellCount() * kHeadingCount;
  const int pw = width_ + 2;
  out.geometry_ = g;
  out.model_ = model;
  out.startCell_ = startCell;
  out.startYaw_ = normalizeAngle(start.yaw);
  constexpr float kInfF = std::numeric_limits<float>::infinity();
  constexpr TravelTimeField::StateCost kUnreached{kInf, kInfF, kInfF};
  if (out.tracked_ && out.states_.size() == states) {
    for (const std::int32_t s : out.reached_) out.states_[static_cast<std::size_t>(s)] = kUnreached;
  } else {
    out.states_.assign(states, kUnreached);
  }
  out.reached_.clear();
  out.tracked_ = true;
  out.latestSettled_ = 0.0;
  for (Fifo& q : queues_) q.clear();
  settled_ = 0;
  field_ = &out;
  model_ = model;

  TravelTimeField::StateCost* const st = out.states_.data();

  // Seeds: the exact in-place turn from the robot's yaw to every heading, in increasing time.
  const std::size_t startLinear = g.linearIndex(startCell.x(), startCell.y());
  const std::int32_t startPadded = (startCell.y() + 1) * pw + startCell.x() + 1;
  std::array<QueueEntry, kHeadingCount> seeds;
  for (int k = 0; k < kHeadingCount; ++k) {
    const std::int32_t s = static_cast<std::int32_t>(startLinear * kHeadingCount + k);
    const Turn turn = fastestTurn(out.startYaw_, headingYaw(k), model);
    st[s] = {turn.seconds, 0.0f, static_cast<float>(turn.radians)};
    out.reached_.push_back(s);
    seeds[static_cast<std::size_t>(k)] = {turn.seconds, s, startPadded};
  }
  std::sort(seeds.begin(), seeds.end(), [](const QueueEntry& x, const QueueEntry& y) {
    return x.seconds < y.seconds || (x.seconds == y.seconds && x.state < y.state);
  });
  for (const QueueEntry& e : seeds) queues_[kSeedQueue].push(e);
  search(limitSeconds, out);
}

void TravelTimePlanner::resume(double limitSeconds, TravelTimeField& out) {
  if (std::isnan(limitSeconds)) throw InvalidInput("", "limit", "the time limit must not be NaN");
  ARPLACE_REQUIRE(field_ == &out, "resume() continues the last run of this planner into the same field");
  if (limitSeconds <= out.exactUpTo_) return;
  search(limitSeconds, out);
}

void TravelTimePlanner::search(double limitSeconds, TravelTimeField& out) {
  const MotionModel& model = model_;
  const int w = width_;
  const int pw = w + 2;
  TravelTimeField::StateCost* const st = out.states_.data();
  const double r = out.geometry_.resolution;
  const double turnLeft = kEighth / model.turnLeftSpeed;
  const double turnRight = kEighth / model.turnRightSpeed;
  const float turnRadians = static_cast<float>(kEighth);
  std::array<double, kHeadingCount> length{};
  std::array<double, kHeadingCount> forward{};
  std::array<double, kHeadingCount> backward{};
  std::array<std::int32_t, kHeadingCount> offset{};        // state cell step on the grid
  std::array<std::int32_t, kHeadingCount> paddedOffset{};  // the same step on the framed mask
  for (int k = 0; k < kHeadingCount; ++k) {
    length[k] = (k % 2 == 0) ? r : r * std::sqrt(2.0);
    forward[k] = length[k] / model.forwardSpeed;
    backward[k] = length[k] / model.backwardSpeed;
    offset[k] = kStepY[k] * w + kStepX[k];
    paddedOffset[k] = kStepY[k] * pw + kStepX[k];
  }
  const std::uint8_t* const block = blocked_.data();

  // May the robot move from framed cell pc by the framed step `step` (sx, sy)? A diagonal move
  // must not pass between two blocked cells.
  const auto canMove = [&](std::int32_t pc, int sx, int sy, std::int32_t step) {
    if (block[pc + step] != 0) return false;
    if (sx != 0 && sy != 0 && block[pc + sx] != 0 && block[pc + sy * pw] != 0) return false;
    return true;
  };

  // Every edge has one of six costs (turn left, turn right, forward or backward along a straight
  // or a diagonal heading). States are settled in non-decreasing time, so the entries appended to
  // the FIFO queue of one edge cost (settled time + that cost) are sorted too: the smallest queued
  // time is always at the front of one of the queues. This is Dijkstra's algorithm with O(1)
  // queue operations; stale entries (a state reached again faster) are skipped when popped.
  std::vector<std::int32_t>& reached = out.reached_;
  const auto relax = [&](int queue, std::int32_t s, std::int32_t pc, double d, float m, float rad) {
    TravelTimeField::StateCost& t = st[s];
    if (!(d < t.seconds)) return;
    if (t.seconds == kInf) reached.push_back(s);
    t = {d, m, rad};
    queues_[queue].push({d, s, pc});
  };

  while (true) {
    int best = -1;
    double bestSeconds = kInf;
    for (int q = 0; q < kQueueCount; ++q) {
      const Fifo& queue = queues_[q];
      if (!queue.empty() && queue.front().seconds < bestSeconds) {
        bestSeconds = queue.front().seconds;
        best = q;
      }
    }
    if (best < 0) {
      out.exactUpTo_ = kInf;  // every reachable state is settled
      return;
    }
    const QueueEntry e = queues_[best].front();
    // Stale: the state was reached faster after this entry was queued (relax() only queues
    // strictly smaller times, so each state is popped current exactly once). Skipping it here
    // settles the states in the same order as dropping stale fronts before choosing would; and
    // skipping it before the limit is checked makes a run stop at the limit only while a state is
    // left to settle (an exhausted search is complete at any limit, TravelTimeField::complete).
    const TravelTimeField::StateCost cur = st[e.state];
    if (e.seconds > cur.seconds) {
      queues_[best].pop();
      continue;
    }
    if (bestSeconds > limitSeconds) {
      out.exactUpTo_ = limitSeconds;  // every queued time, hence every unsettled state, is later
      return;
    }
    queues_[best].pop();
    ++settled_;
    out.latestSettled_ = cur.seconds;
    const std::int32_t s = e.state;
    const std::int32_t pc = e.paddedCell;
    const double d = cur.seconds;
    const int k = s % kHeadingCount;
    const std::int32_t c = s / kHeadingCount;
    const std::int32_t cellBase = s - k;

    const int kl = (k + 1) % kHeadingCount;
    const int kr = (k + kHeadingCount - 1) % kHeadingCount;
    relax(kTurnLeftQueue, cellBase + kl, pc, d + turnLeft, cur.metres, cur.radians + turnRadians);
    relax(kTurnRightQueue, cellBase + kr, pc, d + turnRight, cur.metres, cur.radians + turnRadians);

    const int sx = kStepX[k];
    const int sy = kStepY[k];
    const float len = static_cast<float>(length[k]);
    const bool diagonal = (k % 2) != 0;
    if (canMove(pc, sx, sy, paddedOffset[k]))
      relax(diagonal ? kForwardDiagonalQueue : kForwardStraightQueue, (c + offset[k]) * kHeadingCount + k,
            pc + paddedOffset[k], d + forward[k], cur.metres + len, cur.radians);
    if (canMove(pc, -sx, -sy, -paddedOffset[k]))
      relax(diagonal ? kBackwardDiagonalQueue : kBackwardStraightQueue, (c - offset[k]) * kHeadingCount + k,
            pc - paddedOffset[k], d + backward[k], cur.metres + len, cur.radians);
  }
}

bool TravelTimePlanner::blocked(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return true;
  const std::size_t pw = static_cast<std::size_t>(width_) + 2;
  return blocked_[static_cast<std::size_t>(iy + 1) * pw + static_cast<std::size_t>(ix + 1)] != 0;
}

void TravelTimePlanner::Fifo::makeRoom() {
  const std::size_t size = tail_ - head_;
  if (2 * size > buffer_.size() || buffer_.empty()) {
    std::vector<QueueEntry> bigger(std::max<std::size_t>(64, 2 * buffer_.size()));
    std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(head_), buffer_.begin() + static_cast<std::ptrdiff_t>(tail_),
              bigger.begin());
    buffer_ = std::move(bigger);
  } else {
    std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(head_), buffer_.begin() + static_cast<std::ptrdiff_t>(tail_),
              buffer_.begin());
  }
  head_ = 0;
  tail_ = size;
}

TravelTimeField computeTravelTime(const Grid& blocked, const Pose2& start, const MotionModel& model) {
  TravelTimePlanner planner;
  return planner.compute(blocked, start, model);
}

}  // namespace arplace

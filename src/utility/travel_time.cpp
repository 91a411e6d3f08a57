#include "arplace/utility/travel_time.hpp"

#include "arplace/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace arplace {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEighth = kPi / 4.0;
constexpr std::array<int, kHeadingCount> kStepX{1, 1, 0, -1, -1, -1, 0, 1};
constexpr std::array<int, kHeadingCount> kStepY{0, 1, 1, 1, 0, -1, -1, -1};

void requireHeading(int heading) {
  ARPLACE_REQUIRE(heading >= 0 && heading < kHeadingCount, "heading must be in 0..7");
}

void checkSpeed(double v, std::string_view source, const char* field) {
  if (!std::isfinite(v) || v <= 0.0)
    throw InvalidInput(source, field, "must be a finite speed > 0, got " + std::to_string(v));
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
  return seconds_[geometry_.linearIndex(ix, iy) * kHeadingCount + heading];
}

TravelCost TravelTimeField::cost(int ix, int iy, int heading) const {
  const double t = seconds(ix, iy, heading);
  const std::size_t s = geometry_.linearIndex(ix, iy) * kHeadingCount + heading;
  if (!(t < kInf)) return {};
  return {t, metres_[s], radians_[s]};
}

TravelCost TravelTimeField::costTo(int ix, int iy, double yaw) const {
  ARPLACE_REQUIRE(ix >= 0 && ix < geometry_.width && iy >= 0 && iy < geometry_.height, "cell outside the grid");
  ARPLACE_REQUIRE(std::isfinite(yaw), "final yaw must be finite");
  const std::size_t base = geometry_.linearIndex(ix, iy) * kHeadingCount;
  TravelCost best;
  if (ix == startCell_.x() && iy == startCell_.y()) {
    const Turn turn = fastestTurn(startYaw_, yaw, model_);
    best = {turn.seconds, 0.0, turn.radians};
  }
  for (int k = 0; k < kHeadingCount; ++k) {
    const double t = seconds_[base + k];
    if (!(t < best.seconds)) continue;
    const Turn turn = fastestTurn(headingYaw(k), yaw, model_);
    const double total = t + turn.seconds;
    if (total < best.seconds) best = {total, metres_[base + k], radians_[base + k] + turn.radians};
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
  const std::size_t base = geometry_.linearIndex(ix, iy) * kHeadingCount;
  TravelCost best;
  for (int k = 0; k < kHeadingCount; ++k) {
    if (seconds_[base + k] < best.seconds) best = {seconds_[base + k], metres_[base + k], radians_[base + k]};
  }
  return best;
}

Grid TravelTimeField::headingGrid(int heading) const {
  requireHeading(heading);
  Grid out(geometry_, 0.0f);
  std::span<float> data = out.data();
  for (std::size_t c = 0; c < data.size(); ++c) data[c] = static_cast<float>(seconds_[c * kHeadingCount + heading]);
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
  for (int iy = 0; iy < geometry_.height; ++iy) {
    for (int ix = 0; ix < geometry_.width; ++ix) {
      const float yaw = requiredYaw.at(ix, iy);
      ARPLACE_REQUIRE(!std::isinf(yaw), "required yaw must be finite or NaN");
      const TravelCost c = std::isnan(yaw) ? costAnyYaw(ix, iy) : costTo(ix, iy, yaw);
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
  validateMotionModel(model);
  if (!start.isFinite()) throw InvalidInput("", "start", "robot pose must be finite");
  const GridGeometry& g = blocked.geometry();
  const std::optional<Index2> startCell = g.cellOf(start.translation());
  if (!startCell)
    throw InvalidInput("", "start",
                       "robot position (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                           ") is outside the grid");
  const int w = g.width;
  const int h = g.height;
  const std::size_t cells = g.cellCount();
  const std::size_t states = cells * kHeadingCount;
  ARPLACE_REQUIRE(states < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()),
                  "grid too large for the travel-time lattice");

  out.geometry_ = g;
  out.model_ = model;
  out.startCell_ = *startCell;
  out.startYaw_ = normalizeAngle(start.yaw);
  out.seconds_.assign(states, kInf);
  out.metres_.assign(states, std::numeric_limits<float>::infinity());
  out.radians_.assign(states, std::numeric_limits<float>::infinity());

  blocked_.resize(cells);
  const std::span<const float> mask = blocked.data();
  for (std::size_t c = 0; c < cells; ++c) blocked_[c] = mask[c] != 0.0f ? 1 : 0;
  for (std::vector<QueueEntry>& q : queues_) q.clear();
  settled_ = 0;

  double* const dist = out.seconds_.data();
  float* const metres = out.metres_.data();
  float* const radians = out.radians_.data();

  // Seeds: the exact in-place turn from the robot's yaw to every heading, in increasing time.
  const std::size_t startLinear = g.linearIndex(startCell->x(), startCell->y());
  std::vector<QueueEntry>& seeds = queues_[kSeedQueue];
  for (int k = 0; k < kHeadingCount; ++k) {
    const std::int32_t s = static_cast<std::int32_t>(startLinear * kHeadingCount + k);
    const Turn turn = fastestTurn(out.startYaw_, headingYaw(k), model);
    dist[s] = turn.seconds;
    metres[s] = 0.0f;
    radians[s] = static_cast<float>(turn.radians);
    seeds.push_back({turn.seconds, s});
  }
  std::sort(seeds.begin(), seeds.end(), [](const QueueEntry& x, const QueueEntry& y) {
    return x.seconds < y.seconds || (x.seconds == y.seconds && x.state < y.state);
  });

  const double r = g.resolution;
  const double turnLeft = kEighth / model.turnLeftSpeed;
  const double turnRight = kEighth / model.turnRightSpeed;
  const float turnRadians = static_cast<float>(kEighth);
  std::array<double, kHeadingCount> length{};
  std::array<double, kHeadingCount> forward{};
  std::array<double, kHeadingCount> backward{};
  std::array<std::ptrdiff_t, kHeadingCount> offset{};
  for (int k = 0; k < kHeadingCount; ++k) {
    length[k] = (k % 2 == 0) ? r : r * std::sqrt(2.0);
    forward[k] = length[k] / model.forwardSpeed;
    backward[k] = length[k] / model.backwardSpeed;
    offset[k] = static_cast<std::ptrdiff_t>(kStepY[k]) * w + kStepX[k];
  }
  const std::uint8_t* const block = blocked_.data();

  // May the robot move from cell c = (ix, iy) by step (sx, sy)?
  const auto canMove = [&](int ix, int iy, int sx, int sy, std::ptrdiff_t c, std::ptrdiff_t step) {
    const int nx = ix + sx;
    const int ny = iy + sy;
    if (nx < 0 || nx >= w || ny < 0 || ny >= h) return false;
    if (block[c + step] != 0) return false;
    if (sx != 0 && sy != 0 && block[c + sx] != 0 && block[c + static_cast<std::ptrdiff_t>(sy) * w] != 0) return false;
    return true;
  };

  // Every edge has one of six costs (turn left, turn right, forward or backward along a straight
  // or a diagonal heading). States are settled in non-decreasing time, so the entries appended to
  // the FIFO queue of one edge cost (settled time + that cost) are sorted too: the smallest queued
  // time is always at the front of one of the queues. This is Dijkstra's algorithm with O(1)
  // queue operations; stale entries (a state reached again faster) are skipped when popped.
  std::array<std::size_t, kQueueCount> head{};
  std::array<double, kQueueCount> cost{};
  cost[kTurnLeftQueue] = turnLeft;
  cost[kTurnRightQueue] = turnRight;
  cost[kForwardStraightQueue] = forward[0];
  cost[kForwardDiagonalQueue] = forward[1];
  cost[kBackwardStraightQueue] = backward[0];
  cost[kBackwardDiagonalQueue] = backward[1];
  const auto relax = [&](int queue, std::int32_t s, double d, float m, float rad) {
    if (!(d < dist[s])) return;
    dist[s] = d;
    metres[s] = m;
    radians[s] = rad;
    queues_[queue].push_back({d, s});
  };

  while (true) {
    int best = -1;
    double bestSeconds = kInf;
    for (int q = 0; q < kQueueCount; ++q) {
      const std::vector<QueueEntry>& queue = queues_[q];
      // Drop stale fronts.
      while (head[q] < queue.size() && queue[head[q]].seconds > dist[queue[head[q]].state]) ++head[q];
      if (head[q] < queue.size() && queue[head[q]].seconds < bestSeconds) {
        bestSeconds = queue[head[q]].seconds;
        best = q;
      }
    }
    if (best < 0) break;
    // The front is current (its time equals dist): relax() only queues strictly smaller times, so
    // each state is popped current exactly once.
    const std::int32_t s = queues_[best][head[best]++].state;
    ++settled_;
    const double d = dist[s];
    const float m = metres[s];
    const float rad = radians[s];
    const int k = s % kHeadingCount;
    const std::ptrdiff_t c = s / kHeadingCount;
    const int ix = static_cast<int>(c % w);
    const int iy = static_cast<int>(c / w);
    const std::int32_t cellBase = s - k;

    const int kl = (k + 1) % kHeadingCount;
    const int kr = (k + kHeadingCount - 1) % kHeadingCount;
    relax(kTurnLeftQueue, cellBase + kl, d + turnLeft, m, rad + turnRadians);
    relax(kTurnRightQueue, cellBase + kr, d + turnRight, m, rad + turnRadians);

    const int sx = kStepX[k];
    const int sy = kStepY[k];
    const float len = static_cast<float>(length[k]);
    const bool diagonal = (k % 2) != 0;
    if (canMove(ix, iy, sx, sy, c, offset[k])) {
      const std::int32_t t = static_cast<std::int32_t>((c + offset[k]) * kHeadingCount + k);
      relax(diagonal ? kForwardDiagonalQueue : kForwardStraightQueue, t, d + forward[k], m + len, rad);
    }
    if (canMove(ix, iy, -sx, -sy, c, -offset[k])) {
      const std::int32_t t = static_cast<std::int32_t>((c - offset[k]) * kHeadingCount + k);
      relax(diagonal ? kBackwardDiagonalQueue : kBackwardStraightQueue, t, d + backward[k], m + len, rad);
    }
  }
}

TravelTimeField computeTravelTime(const Grid& blocked, const Pose2& start, const MotionModel& model) {
  TravelTimePlanner planner;
  return planner.compute(blocked, start, model);
}

}  // namespace arplace

#include "arplace/sim/capability_map.hpp"

#include "arplace/base/parallel.hpp"
#include "arplace/base/random.hpp"
#include "arplace/sim/objects.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace arplace {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

KDL::Frame toKdl(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d r = t.rotation();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

Eigen::Isometry3d fromKdl(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.linear()(i, j) = f.M(i, j);
    t.translation()[i] = f.p[i];
  }
  return t;
}

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c);
}

void checkArm(const ArmDescription& arm, const std::string& where) {
  if (arm.joints.empty()) throw InvalidInput(where, "joints", "the arm has no joints");
  if (!arm.mount.matrix().allFinite()) throw InvalidInput(where, "mount", "not finite");
  for (std::size_t i = 0; i < arm.joints.size(); ++i) {
    const DhJoint& j = arm.joints[i];
    const std::string field = "joints[" + std::to_string(i) + "]";
    for (double v : {j.home, j.d, j.a, j.alpha, j.minAngle, j.maxAngle})
      if (!std::isfinite(v)) throw InvalidInput(where, field, "not a finite number");
    if (j.minAngle > j.maxAngle)
      throw InvalidInput(where, field + ".min", "greater than max (" + number(j.minAngle) + " > " + number(j.maxAngle) + ")");
  }
  if (!std::isfinite(arm.gripper.toolOffset)) throw InvalidInput(where, "gripper.tool_offset", "not a finite number");
}

/// Reach bounds of an arm in the base frame: every tool position lies within `toolRadius` of
/// `centre`; with a wrist point (last joint a = 0, sin(alpha) = 0), the origin of the last joint's
/// frame lies `wristOffset` behind the tool along the approach and within `wristRadius` of `centre`.
struct ReachBounds {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double toolRadius = 0.0;
  bool hasWrist = false;
  double wristOffset = 0.0;
  double wristRadius = 0.0;
};

ReachBounds reachBounds(const ArmDescription& arm) {
  ReachBounds b;
  const std::size_t n = arm.joints.size();
  const Eigen::Vector3d o0 = arm.mount.translation();
  const Eigen::Vector3d z0 = arm.mount.linear().col(2);
  std::size_t first = 0;
  b.centre = o0;
  if (std::abs(arm.joints[0].a) < 1e-12) {  // frame 1's origin does not move with joint 0
    b.centre = o0 + arm.joints[0].d * z0;
    first = 1;
  }
  double middle = 0.0;
  for (std::size_t i = first; i + 1 < n; ++i) middle += std::abs(arm.joints[i].a) + std::abs(arm.joints[i].d);
  const DhJoint& last = arm.joints[n - 1];
  b.toolRadius = middle + std::abs(last.a) + std::abs(last.d) + std::abs(arm.gripper.toolOffset);
  if (n >= 2 && std::abs(last.a) < 1e-12 && std::abs(std::sin(last.alpha)) < 1e-12) {
    b.hasWrist = true;
    b.wristOffset = arm.gripper.toolOffset + last.d * std::cos(last.alpha);
    b.wristRadius = middle;
  }
  return b;
}

void fnv(std::uint64_t& h, const std::string& text) {
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  h ^= 0xff;
  h *= 0x100000001b3ull;
}

/// Nearest roll index of a tool orientation measured in `direction`'s roll-0 frame.
int nearestRoll(const CapabilityMapHeader& h, const Eigen::Vector3d& direction, const Eigen::Matrix3d& tool) {
  if (h.rollFree || h.rolls == 1) return 0;
  const Eigen::Matrix3d r0 = toolOrientation(direction, 0.0);
  const Eigen::Vector3d y = tool.col(1);
  const double roll = std::atan2(-y.dot(r0.col(0)), y.dot(r0.col(1)));
  const double step = kTwoPi / h.rolls;
  long k = std::lround(roll / step);
  k %= h.rolls;
  if (k < 0) k += h.rolls;
  return static_cast<int>(k);
}

/// The `count` directions nearest to `approach` (by angle), nearest first.
std::vector<int> nearestDirections(const std::vector<Eigen::Vector3d>& directions, const Eigen::Vector3d& approach,
                                   int count) {
  std::vector<int> order(directions.size());
  std::iota(order.begin(), order.end(), 0);
  const auto k = static_cast<std::size_t>(std::clamp(count, 1, static_cast<int>(directions.size())));
  std::partial_sort(order.begin(), order.begin() + static_cast<long>(k), order.end(), [&](int a, int b) {
    const double da = directions[static_cast<std::size_t>(a)].dot(approach);
    const double db = directions[static_cast<std::size_t>(b)].dot(approach);
    return da > db || (da == db && a < b);
  });
  order.resize(k);
  return order;
}

/// The (up to) 8 voxels whose centres surround `p`, with trilinear weights (outside ones left out).
struct Corner {
  long voxel;
  double weight;
};

std::vector<Corner> surroundingVoxels(const CapabilityMap& map, const Eigen::Vector3d& p) {
  const CapabilityMapHeader& h = map.header();
  std::vector<Corner> corners;
  if (!p.allFinite()) return corners;
  int base[3];
  double frac[3];
  for (int i = 0; i < 3; ++i) {
    const double c = (p[i] - h.origin[i]) / h.voxelSize - 0.5;
    if (c < -1.0 || c > h.dims[static_cast<std::size_t>(i)]) return corners;
    const double f = std::floor(c);
    base[i] = static_cast<int>(f);
    frac[i] = c - f;
  }
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const long v = map.voxelIndex(base[0] + dx, base[1] + dy, base[2] + dz);
        if (v < 0) continue;
        const double w = (dx ? frac[0] : 1.0 - frac[0]) * (dy ? frac[1] : 1.0 - frac[1]) * (dz ? frac[2] : 1.0 - frac[2]);
        corners.push_back({v, w});
      }
  return corners;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<Eigen::Vector3d> saffKuijlaarsDirections(int count) {
  ARPLACE_REQUIRE(count >= 1, "at least one direction");
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(count));
  if (count == 1) {
    out.emplace_back(0.0, 0.0, -1.0);
    return out;
  }
  double phi = 0.0;
  const double n = count;
  for (int k = 1; k <= count; ++k) {
    const double z = -1.0 + 2.0 * (k - 1) / (n - 1.0);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    if (k == 1 || k == count) {
      phi = 0.0;
    } else {
      phi = std::fmod(phi + 3.6 / std::sqrt(n * (1.0 - z * z)), kTwoPi);
    }
    out.emplace_back(s * std::cos(phi), s * std::sin(phi), z);
  }
  return out;
}

Eigen::Matrix3d toolOrientation(const Eigen::Vector3d& approach, double roll) {
  ARPLACE_REQUIRE(approach.allFinite() && approach.norm() > 1e-12, "a finite, non-zero approach direction");
  ARPLACE_REQUIRE(std::isfinite(roll), "a finite roll");
  const Eigen::Vector3d z = approach.normalized();
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(z);
  if (std::abs(z.z()) > 0.99) y = z.cross(Eigen::Vector3d::UnitX());
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d r0;
  r0.col(0) = x;
  r0.col(1) = y;
  r0.col(2) = z;
  return r0 * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

std::string armKinematicsHash(const ArmDescription& arm) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const Eigen::Matrix4d m = arm.mount.matrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) fnv(h, number(m(i, j)));
  fnv(h, std::to_string(arm.joints.size()));
  for (const DhJoint& j : arm.joints)
    for (double v : {j.home, j.d, j.a, j.alpha, j.minAngle, j.maxAngle}) fnv(h, number(v));
  fnv(h, number(arm.gripper.toolOffset));
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

bool armIsRollFree(const ArmDescription& arm) {
  if (arm.joints.empty()) return false;
  const DhJoint& last = arm.joints.back();
  return std::abs(last.a) < 1e-12 && std::abs(std::sin(last.alpha)) < 1e-12 && last.maxAngle - last.minAngle >= kTwoPi;
}

// ---------------------------------------------------------------------------------------------
// ArmKinematics

struct ArmKinematics::Impl {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik;
  Eigen::VectorXd lower, upper;
  std::size_t attempts = 0;
  unsigned int n = 0;
};

ArmKinematics::ArmKinematics(const ArmDescription& arm, int maxIterations) : impl_(std::make_unique<Impl>()) {
  checkArm(arm, "arm '" + arm.name + "'");
  ARPLACE_REQUIRE(maxIterations >= 1, "at least one IK iteration");
  Impl& m = *impl_;
  m.chain.addSegment(KDL::Segment("mount", KDL::Joint(KDL::Joint::None), toKdl(arm.mount)));
  const auto n = static_cast<Eigen::Index>(arm.joints.size());
  m.lower.resize(n);
  m.upper.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const DhJoint& j = arm.joints[static_cast<std::size_t>(i)];
    // KDL::Frame::DH(a, alpha, d, theta) = Rz(theta) Tz(d) Tx(a) Rx(alpha), the convention of robot.hpp;
    // the revolute joint turns about z before it, so theta = home + q.
    m.chain.addSegment(KDL::Segment("joint" + std::to_string(i), KDL::Joint(KDL::Joint::RotZ),
                                    KDL::Frame::DH(j.a, j.alpha, j.d, j.home)));
    m.lower[i] = j.minAngle;
    m.upper[i] = j.maxAngle;
  }
  m.chain.addSegment(KDL::Segment("tool", KDL::Joint(KDL::Joint::None),
                                  KDL::Frame(KDL::Vector(0.0, 0.0, arm.gripper.toolOffset))));
  m.n = m.chain.getNrOfJoints();
  m.fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(m.chain);
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1.0, 1.0, 1.0, 0.1, 0.1, 0.1;  // 1 rad of orientation weighs like 10 cm
  m.ik = std::make_unique<KDL::ChainIkSolverPos_LMA>(m.chain, weights, 1e-5, maxIterations, 1e-15);
}

ArmKinematics::~ArmKinematics() = default;
ArmKinematics::ArmKinematics(ArmKinematics&&) noexcept = default;
ArmKinematics& ArmKinematics::operator=(ArmKinematics&&) noexcept = default;

int ArmKinematics::jointCount() const { return static_cast<int>(impl_->n); }
std::size_t ArmKinematics::attempts() const { return impl_->attempts; }
const Eigen::VectorXd& ArmKinematics::lowerLimits() const { return impl_->lower; }
const Eigen::VectorXd& ArmKinematics::upperLimits() const { return impl_->upper; }

Eigen::Isometry3d ArmKinematics::forward(const Eigen::VectorXd& q) const {
  ARPLACE_REQUIRE(q.size() == static_cast<Eigen::Index>(impl_->n), "one angle per joint");
  KDL::JntArray jq(impl_->n);
  for (unsigned int i = 0; i < impl_->n; ++i) jq(i) = q[i];
  KDL::Frame f;
  impl_->fk->JntToCart(jq, f);
  return fromKdl(f);
}

std::optional<Eigen::VectorXd> ArmKinematics::wrapIntoLimits(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out = q;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    double v = q[i];
    if (!std::isfinite(v)) return std::nullopt;
    if (v > impl_->upper[i]) v -= kTwoPi * std::ceil((v - impl_->upper[i]) / kTwoPi);
    if (v < impl_->lower[i]) v += kTwoPi * std::ceil((impl_->lower[i] - v) / kTwoPi);
    if (v > impl_->upper[i] + 1e-12 || v < impl_->lower[i] - 1e-12) return std::nullopt;
    out[i] = v;
  }
  return out;
}

std::optional<Eigen::VectorXd> ArmKinematics::solveFrom(const Eigen::Isometry3d& target, const Eigen::VectorXd& initial,
                                                        double positionTolerance, double orientationTolerance) {
  Impl& m = *impl_;
  ARPLACE_REQUIRE(initial.size() == static_cast<Eigen::Index>(m.n), "one initial angle per joint");
  KDL::JntArray q0(m.n), q(m.n);
  for (unsigned int i = 0; i < m.n; ++i) q0(i) = initial[i];
  ++m.attempts;
  m.ik->CartToJnt(q0, toKdl(target), q);  // the result is judged below, whatever the return code
  Eigen::VectorXd solution(m.n);
  for (unsigned int i = 0; i < m.n; ++i) solution[i] = q(i);
  const std::optional<Eigen::VectorXd> wrapped = wrapIntoLimits(solution);
  if (!wrapped) return std::nullopt;
  const Eigen::Isometry3d reached = forward(*wrapped);
  if ((reached.translation() - target.translation()).norm() >= positionTolerance) return std::nullopt;
  if (rotationAngle(reached.rotation(), target.rotation()) >= orientationTolerance) return std::nullopt;
  return wrapped;
}

std::optional<Eigen::VectorXd> ArmKinematics::solve(const Eigen::Isometry3d& target, std::uint64_t seed, int restarts,
                                                    const Eigen::VectorXd* warmStart, double positionTolerance,
                                                    double orientationTolerance) {
  if (warmStart != nullptr) {
    if (auto q = solveFrom(target, *warmStart, positionTolerance, orientationTolerance)) return q;
  }
  Random random(seed);
  Eigen::VectorXd initial(impl_->n);
  for (int r = 0; r < restarts; ++r) {
    for (unsigned int i = 0; i < impl_->n; ++i)
      initial[i] = impl_->lower[i] + (impl_->upper[i] - impl_->lower[i]) * random.uniform();
    if (auto q = solveFrom(target, initial, positionTolerance, orientationTolerance)) return q;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Building

namespace {

void checkBuildOptions(const CapabilityMapOptions& options, const std::string& where) {
  if (!std::isfinite(options.voxelSize) || options.voxelSize <= 0.0 || options.voxelSize > 1.0)
    throw InvalidInput(where, "voxel", "must be in (0, 1] m, got " + number(options.voxelSize));
  if (options.directions < 1 || options.directions > kCapabilityMapMaxDirections)
    throw InvalidInput(where, "directions", "must be in [1, " + std::to_string(kCapabilityMapMaxDirections) +
                                                "], got " + std::to_string(options.directions));
  if (options.rolls < 1 || options.rolls > kCapabilityMapMaxRolls)
    throw InvalidInput(where, "rolls", "must be in [1, " + std::to_string(kCapabilityMapMaxRolls) + "], got " +
                                           std::to_string(options.rolls));
  if (options.jobs < 1) throw InvalidInput(where, "jobs", "must be at least 1, got " + std::to_string(options.jobs));
  if (options.restarts < 0) throw InvalidInput(where, "restarts", "must not be negative");
  if (options.maxIterations < 1) throw InvalidInput(where, "max_iterations", "must be at least 1");
  if (!(options.positionTolerance > 0.0) || !std::isfinite(options.positionTolerance))
    throw InvalidInput(where, "position_tolerance", "must be positive, got " + number(options.positionTolerance));
  if (!(options.orientationTolerance > 0.0) || !std::isfinite(options.orientationTolerance))
    throw InvalidInput(where, "orientation_tolerance", "must be positive, got " + number(options.orientationTolerance));
}

// The header of the map to build: the options' sampling, and a grid centred on the options' bounds
// or on the cube around the arm's reach sphere.
CapabilityMapHeader buildHeader(const ArmDescription& arm, const std::string& robotName,
                                const CapabilityMapOptions& options, const ReachBounds& reach,
                                const std::string& where) {
  CapabilityMapHeader h;
  h.robot = robotName;
  h.arm = arm.name;
  h.side = arm.side;
  h.kinematicsHash = armKinematicsHash(arm);
  h.voxelSize = options.voxelSize;
  h.directions = options.directions;
  h.rollFree = armIsRollFree(arm);
  h.rolls = h.rollFree ? 1 : options.rolls;
  h.seed = options.seed;
  h.restarts = options.restarts;
  h.maxIterations = options.maxIterations;
  h.positionTolerance = options.positionTolerance;
  h.orientationTolerance = options.orientationTolerance;
  Eigen::Vector3d lo, hi;
  if (options.bounds) {
    lo = (*options.bounds)[0];
    hi = (*options.bounds)[1];
    if (!lo.allFinite() || !hi.allFinite() || (hi - lo).minCoeff() <= 0.0)
      throw InvalidInput(where, "bounds", "must be finite with min < max on every axis");
  } else {
    lo = reach.centre - Eigen::Vector3d::Constant(reach.toolRadius);
    hi = reach.centre + Eigen::Vector3d::Constant(reach.toolRadius);
  }
  for (int i = 0; i < 3; ++i) {
    const double cells = std::ceil((hi[i] - lo[i]) / h.voxelSize - 1e-9);
    if (cells > kCapabilityMapMaxDim) throw InvalidInput(where, "voxel", "too small for the bounds (" + number(cells) + " voxels)");
    h.dims[static_cast<std::size_t>(i)] = std::max(1, static_cast<int>(cells));
    // centre the grid on the bounds
    h.origin[i] = 0.5 * (lo[i] + hi[i]) - 0.5 * h.dims[static_cast<std::size_t>(i)] * h.voxelSize;
  }
  if (h.sampleCount() > kCapabilityMapMaxSamples) throw InvalidInput(where, "voxel", "too many samples");
  const std::string problem = validateCapabilityMapHeader(h);
  if (!problem.empty()) throw InvalidInput(where, "", problem);
  return h;
}

// The voxels in serpentine order, so that consecutive voxels are neighbours (warm starts stay close).
std::vector<long> serpentineOrder(const CapabilityMapHeader& h) {
  std::vector<long> order;
  order.reserve(h.voxelCount());
  const CapabilityMap shape(h, std::vector<std::uint8_t>(h.sampleCount(), 0));
  for (int iz = 0; iz < h.dims[2]; ++iz)
    for (int jy = 0; jy < h.dims[1]; ++jy) {
      const int iy = (iz % 2 == 0) ? jy : h.dims[1] - 1 - jy;
      const bool forward = ((iz * h.dims[1] + jy) % 2) == 0;
      for (int jx = 0; jx < h.dims[0]; ++jx)
        order.push_back(shape.voxelIndex(forward ? jx : h.dims[0] - 1 - jx, iy, iz));
    }
  return order;
}

Eigen::Vector3d centreOf(const CapabilityMapHeader& h, long voxel) {
  const long nx = h.dims[0], ny = h.dims[1];
  return Eigen::Vector3d(h.origin.x() + (static_cast<double>(voxel % nx) + 0.5) * h.voxelSize,
                         h.origin.y() + (static_cast<double>((voxel / nx) % ny) + 0.5) * h.voxelSize,
                         h.origin.z() + (static_cast<double>(voxel / (nx * ny)) + 0.5) * h.voxelSize);
}

// What a build has to do and has found: the header, the reach bounds, the directions, the voxel
// order and the sample flags being set.
struct MapBuild {
  const CapabilityMapHeader& header;
  const ReachBounds& reach;
  const std::vector<Eigen::Vector3d> directions;
  const std::vector<long> order;
  std::vector<std::uint8_t> bits;
};

// The samples of one worker's units that were pruned, given to the IK, and found reachable.
struct UnitCounts {
  std::size_t pruned = 0, ikSamples = 0, reachable = 0;
};

// One work unit, (direction, roll) = (unit / rolls, unit % rolls): every voxel in serpentine order,
// warm-starting the IK from the previous reachable voxel's solution.
void buildUnit(MapBuild& build, std::size_t unit, ArmKinematics& kin, UnitCounts& counts) {
  const CapabilityMapHeader& h = build.header;
  const ReachBounds& reach = build.reach;
  const int d = static_cast<int>(unit / static_cast<std::size_t>(h.rolls));
  const int r = static_cast<int>(unit % static_cast<std::size_t>(h.rolls));
  const Eigen::Vector3d& approach = build.directions[static_cast<std::size_t>(d)];
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = toolOrientation(approach, r * (kTwoPi / h.rolls));
  Random unitStream(deriveSeed(h.seed, "capmap/" + std::to_string(d) + "/" + std::to_string(r)));
  std::optional<Eigen::VectorXd> warm;
  for (long voxel : build.order) {
    const Eigen::Vector3d p = centreOf(h, voxel);
    const std::uint64_t sampleSeed = unitStream.next();  // drawn for every voxel: order-independent streams
    bool prune = (p - reach.centre).norm() > reach.toolRadius + 1e-9;
    if (!prune && reach.hasWrist)
      prune = (p - reach.wristOffset * approach - reach.centre).norm() > reach.wristRadius + 1e-9;
    if (prune) {
      ++counts.pruned;
      continue;
    }
    ++counts.ikSamples;
    target.translation() = p;
    std::optional<Eigen::VectorXd> q = kin.solve(target, sampleSeed, h.restarts, warm ? &*warm : nullptr,
                                                 h.positionTolerance, h.orientationTolerance);
    if (q) {
      const std::size_t s = (static_cast<std::size_t>(voxel) * static_cast<std::size_t>(h.directions) +
                             static_cast<std::size_t>(d)) * static_cast<std::size_t>(h.rolls) +
                            static_cast<std::size_t>(r);
      build.bits[s] = 1;
      ++counts.reachable;
      warm = std::move(q);
    }
  }
}

}  // namespace

CapabilityMap buildCapabilityMap(const ArmDescription& arm, const std::string& robotName,
                                 const CapabilityMapOptions& options, CapabilityMapBuildStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  const std::string where = "capability map options";
  checkArm(arm, "arm '" + arm.name + "'");
  checkBuildOptions(options, where);
  const ReachBounds reach = reachBounds(arm);
  CapabilityMapHeader h = buildHeader(arm, robotName, options, reach, where);
  MapBuild build{h, reach, saffKuijlaarsDirections(h.directions), serpentineOrder(h),
                 std::vector<std::uint8_t>(h.sampleCount(), 0)};

  // One solver and one set of counts per worker; the units write disjoint samples.
  const std::size_t units = static_cast<std::size_t>(h.directions) * static_cast<std::size_t>(h.rolls);
  const int workers = parallelWorkers(units, options.jobs);
  std::vector<ArmKinematics> solvers;
  for (int w = 0; w < workers; ++w) solvers.emplace_back(arm, h.maxIterations);
  std::vector<UnitCounts> counts(static_cast<std::size_t>(workers));
  ParallelProgress progress;
  if (options.progress) progress = [&](std::size_t done) { options.progress(done, units); };
  parallelFor(
      units, options.jobs,
      [&](std::size_t unit, int w) {
        const auto k = static_cast<std::size_t>(w);
        buildUnit(build, unit, solvers[k], counts[k]);
      },
      progress);

  if (stats != nullptr) {
    *stats = CapabilityMapBuildStats{};
    stats->samples = h.sampleCount();
    for (std::size_t w = 0; w < counts.size(); ++w) {
      stats->pruned += counts[w].pruned;
      stats->ikSamples += counts[w].ikSamples;
      stats->reachable += counts[w].reachable;
      stats->ikAttempts += solvers[w].attempts();
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return CapabilityMap(std::move(h), std::move(build.bits));
}

void requireCompatible(const CapabilityMap& map, const RobotDescription& robot, const ArmDescription& arm,
                       const std::string& source) {
  const CapabilityMapHeader& h = map.header();
  if (h.robot != robot.name)
    throw ModelError(source, "robot", "the map is for robot '" + h.robot + "', not '" + robot.name + "'");
  if (h.arm != arm.name || h.side != arm.side)
    throw ModelError(source, "arm", "the map is for arm '" + h.arm + "', not '" + arm.name + "'");
  const std::string hash = armKinematicsHash(arm);
  if (h.kinematicsHash != hash)
    throw ModelError(source, "kinematics_hash", "the map was built for other kinematics (" + h.kinematicsHash +
                                                    ", the robot file's arm has " + hash + "): rebuild it");
}

// ---------------------------------------------------------------------------------------------
// Lookups

CapabilityLookup lookupCapability(const CapabilityMap& map, const Eigen::Isometry3d& toolInBase) {
  CapabilityLookup out;
  const CapabilityMapHeader& h = map.header();
  const Eigen::Vector3d p = toolInBase.translation();
  const Eigen::Vector3d approach = toolInBase.linear().col(2);
  if (!p.allFinite() || !approach.allFinite() || approach.norm() < 1e-12) return out;
  out.voxel = map.voxelAt(p);
  if (out.voxel < 0) return out;
  out.inside = true;
  out.positionError = (p - map.voxelCentre(out.voxel)).norm();
  const std::vector<Eigen::Vector3d> directions = saffKuijlaarsDirections(h.directions);
  const Eigen::Vector3d a = approach.normalized();
  out.direction = nearestDirections(directions, a, 1).front();
  const Eigen::Vector3d& nd = directions[static_cast<std::size_t>(out.direction)];
  out.directionError = std::acos(std::clamp(nd.dot(a), -1.0, 1.0));
  out.roll = nearestRoll(h, nd, toolInBase.linear());
  out.reachable = map.reachable(out.voxel, out.direction, out.roll);
  return out;
}

namespace {

/// Fraction of the given directions (nearest roll, or any roll) reachable at a voxel.
double directionalFraction(const CapabilityMap& map, long voxel, const std::vector<int>& dirs,
                           const std::vector<Eigen::Vector3d>& directions, const Eigen::Matrix3d& tool, bool anyRoll) {
  const CapabilityMapHeader& h = map.header();
  int hits = 0;
  for (int d : dirs) {
    bool ok = false;
    if (anyRoll) {
      for (int r = 0; r < h.rolls && !ok; ++r) ok = map.reachable(voxel, d, r);
    } else {
      ok = map.reachable(voxel, d, nearestRoll(h, directions[static_cast<std::size_t>(d)], tool));
    }
    hits += ok ? 1 : 0;
  }
  return static_cast<double>(hits) / static_cast<double>(dirs.size());
}

bool conservative(const CapabilityMap& map, const Eigen::Isometry3d& toolInBase, int neighbourDirections, bool anyRoll,
                  const std::vector<Eigen::Vector3d>& directions) {
  const Eigen::Vector3d approach = toolInBase.linear().col(2);
  if (!approach.allFinite() || approach.norm() < 1e-12) return false;
  const std::vector<Corner> corners = surroundingVoxels(map, toolInBase.translation());
  if (corners.empty()) return false;
  const std::vector<int> dirs = nearestDirections(directions, approach.normalized(), neighbourDirections);
  for (const Corner& c : corners)
    if (directionalFraction(map, c.voxel, dirs, directions, toolInBase.linear(), anyRoll) > 0.0) return true;
  return false;
}

}  // namespace

bool reachableConservative(const CapabilityMap& map, const Eigen::Isometry3d& toolInBase, int neighbourDirections,
                           bool anyRoll) {
  return conservative(map, toolInBase, neighbourDirections, anyRoll, saffKuijlaarsDirections(map.header().directions));
}

Eigen::Isometry3d graspInBase(const Eigen::Isometry3d& grasp, const BasePose2& base) {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(base.x, base.y, 0.0);
  b.linear() = Eigen::AngleAxisd(base.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return b.inverse() * grasp;
}

std::vector<ReachabilityScore> reachabilityScores(const CapabilityMap& map, const Eigen::Isometry3d& grasp,
                                                  const std::vector<BasePose2>& bases) {
  const std::vector<Eigen::Vector3d> directions = saffKuijlaarsDirections(map.header().directions);
  std::vector<ReachabilityScore> out;
  out.reserve(bases.size());
  for (const BasePose2& base : bases) {
    ReachabilityScore s;
    s.base = base;
    const Eigen::Isometry3d tool = graspInBase(grasp, base);
    const Eigen::Vector3d approach = tool.linear().col(2);
    if (tool.matrix().allFinite() && approach.norm() > 1e-12) {
      s.reachable = conservative(map, tool, 3, false, directions);
      const std::vector<int> dirs = nearestDirections(directions, approach.normalized(), 3);
      for (const Corner& c : surroundingVoxels(map, tool.translation())) {
        s.score += c.weight * directionalFraction(map, c.voxel, dirs, directions, tool.linear(), false);
        s.index += c.weight * map.reachabilityIndex(c.voxel);
      }
    }
    out.push_back(s);
  }
  return out;
}

long bestReachability(const std::vector<ReachabilityScore>& scores) {
  long best = -1;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    if (scores[i].score <= 0.0) continue;
    if (best < 0) {
      best = static_cast<long>(i);
      continue;
    }
    const ReachabilityScore& b = scores[static_cast<std::size_t>(best)];
    if (scores[i].score > b.score || (scores[i].score == b.score && scores[i].index > b.index)) best = static_cast<long>(i);
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// Prefilter

GraspPoseFunction objectGraspPose(double tableHeight) {
  ARPLACE_REQUIRE(std::isfinite(tableHeight) && tableHeight > 0.0, "a positive table height");
  return [tableHeight](const EpisodeRequest& request) -> std::optional<Eigen::Isometry3d> {
    const std::string name = request.object.empty() ? defaultObjectFor(request.grasp) : request.object;
    const ObjectModel object = objectModel(name, "object");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(request.objDx, 0.0, tableHeight + object.supportHeight);
    pose.linear() = Eigen::AngleAxisd(request.objDpsi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return pose * graspToolPose(object.grasp);
  };
}

CapabilityMapPrefilter::CapabilityMapPrefilter(std::vector<CapabilityMap> maps, GraspPoseFunction graspPose,
                                               int neighbourDirections)
    : maps_(std::move(maps)), graspPose_(std::move(graspPose)), neighbourDirections_(neighbourDirections) {
  ARPLACE_REQUIRE(static_cast<bool>(graspPose_), "a grasp pose function");
  ARPLACE_REQUIRE(neighbourDirections_ >= 1, "at least one neighbour direction");
  for (std::size_t i = 0; i < maps_.size(); ++i)
    for (std::size_t j = i + 1; j < maps_.size(); ++j)
      ARPLACE_REQUIRE(maps_[i].header().side != maps_[j].header().side, "at most one capability map per arm");
}

const CapabilityMap* CapabilityMapPrefilter::map(Arm side) const {
  for (const CapabilityMap& m : maps_)
    if (m.header().side == side) return &m;
  return nullptr;
}

std::optional<EpisodeResult> CapabilityMapPrefilter::label(const EpisodeRequest& request) const {
  const CapabilityMap* m = map(request.arm);
  if (m == nullptr) return std::nullopt;
  const std::optional<Eigen::Isometry3d> grasp = graspPose_(request);
  if (!grasp) return std::nullopt;
  const Eigen::Isometry3d tool = graspInBase(*grasp, BasePose2{request.robDx, request.robDy, request.robDpsi});
  if (reachableConservative(*m, tool, neighbourDirections_)) return std::nullopt;
  if (!m->header().rollFree) {
    const Eigen::Isometry3d flipped = tool * Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ());
    if (reachableConservative(*m, flipped, neighbourDirections_)) return std::nullopt;
  }
  EpisodeResult result;
  result.outcome = Outcome::Unreachable;
  result.reason = "unreachable_ik";
  result.durationS = 0.0;
  return result;
}

CapabilityAnswer queryCapability(const CapabilityMap& map, const Eigen::Vector3d& position,
                                 const Eigen::Vector3d& approach, double roll, const BasePose2& base) {
  if (!position.allFinite()) throw InvalidInput("", "position", "not finite");
  if (!approach.allFinite()) throw InvalidInput("", "approach", "not finite");
  if (approach.norm() < 1e-9) throw InvalidInput("", "approach", "must not be the zero vector");
  if (!std::isfinite(roll)) throw InvalidInput("", "roll", "not a finite number");
  if (!std::isfinite(base.x) || !std::isfinite(base.y) || !std::isfinite(base.yaw))
    throw InvalidInput("", "base", "not finite");
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.translation() = position;
  grasp.linear() = toolOrientation(approach, roll);
  const Eigen::Isometry3d inBase = graspInBase(grasp, base);
  CapabilityAnswer a;
  a.toolInBase = inBase.translation();
  a.nearest = lookupCapability(map, inBase);
  a.reachable = reachableConservative(map, inBase);
  a.score = reachabilityScores(map, grasp, {base}).front();
  return a;
}

}  // namespace arplace

#pragma once
/// @file capability_map.hpp
/// The capability map of an arm (Zacharias et al. 2007; dissertation 3.2.2): its workspace in the
/// robot's base frame cut into cubic voxels, and at each voxel centre a set of approach directions
/// spread evenly over the sphere (Saff-Kuijlaars spiral) and gripper rolls, each labelled
/// reachable or not by numerical inverse kinematics with joint limits (Orocos KDL).
///
/// The dissertation uses the map inversely (3.2.2, Fig. 3.7): given the grasp pose of the object,
/// from which base positions is it kinematically reachable? `CapabilityMapPrefilter` labels the
/// episodes whose grasp pose is unreachable as `unreachable_ik` without running them (the "white
/// circles" of Fig. 3.8); `reachabilityScores` rates candidate base poses for the evaluation's
/// INVERSE_REACHABILITY strategy.
///
/// Frames: the base frame (robot.hpp: origin on the floor at the base's centre, x forward, z up).
/// A grasp pose is the tool frame of the gripper (robot.hpp: z along the approach direction, the
/// fingers closing along y) at the point between the fingertips.
///
/// The map data (`CapabilityMap`) is a plain value type defined in this header so that the file
/// adapter (capability_map_file.hpp) needs no kinematics; building and lookups live in the sim
/// library.

#include "arplace/base/error.hpp"
#include "arplace/experience/episode.hpp"
#include "arplace/robot/robot.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace arplace {

/// What a map was built for and how: everything needed to interpret its bits.
struct CapabilityMapHeader {
  std::string robot;                ///< RobotDescription::name
  std::string arm;                  ///< ArmDescription::name ("right", "left")
  Arm side = Arm::Right;
  std::string kinematicsHash;       ///< armKinematicsHash() of the arm it was built for (16 hex digits)
  double voxelSize = 0.05;          ///< edge of a cubic voxel [m]
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< lower corner of voxel (0,0,0), base frame [m]
  std::array<int, 3> dims{0, 0, 0}; ///< voxels along x, y, z
  int directions = 64;              ///< approach directions per voxel (saffKuijlaarsDirections)
  int rolls = 1;                    ///< gripper rolls per direction, evenly in [0, 2 pi)
  bool rollFree = false;            ///< true: the wrist's last joint turns the tool about its own
                                    ///< approach axis through >= 2 pi, so reachability does not depend
                                    ///< on the roll and rolls == 1 (roll 0 stands for all rolls)
  std::uint64_t seed = 1;           ///< seed of the IK restarts
  int restarts = 8;                 ///< random initial configurations tried per sample (after the warm start)
  int maxIterations = 15;           ///< Levenberg-Marquardt iterations per IK attempt
  double positionTolerance = 0.005;     ///< accepted IK position error [m]
  double orientationTolerance = 0.05;   ///< accepted IK orientation error [rad]

  /// Number of voxels.
  std::size_t voxelCount() const {
    return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(dims[2]);
  }
  /// Number of (voxel, direction, roll) samples.
  std::size_t sampleCount() const {
    return voxelCount() * static_cast<std::size_t>(directions) * static_cast<std::size_t>(rolls);
  }
};

/// Limits a header must respect (checked by CapabilityMap and the file loader).
inline constexpr int kCapabilityMapMaxDim = 1000;
inline constexpr int kCapabilityMapMaxDirections = 4096;
inline constexpr int kCapabilityMapMaxRolls = 64;
inline constexpr std::size_t kCapabilityMapMaxSamples = std::size_t{1} << 32;

/// Checks a header's numbers (finite, positive, within the limits above). Returns "" when it is
/// valid, otherwise "field: problem" (with the value) for the first violation.
inline std::string validateCapabilityMapHeader(const CapabilityMapHeader& header);

/// The map: one reachable flag per (voxel, direction, roll) sample. Voxel (ix, iy, iz) has its
/// centre at origin + (i + 0.5) * voxelSize; voxels are numbered ix + dims[0] * (iy + dims[1] * iz);
/// sample s = (voxel * directions + direction) * rolls + roll.
class CapabilityMap {
 public:
  CapabilityMap() = default;
  /// @param reachable one entry (0 or 1) per sample, header.sampleCount() entries
  /// @throws PreconditionError if the header is invalid or the size does not match
  CapabilityMap(CapabilityMapHeader header, std::vector<std::uint8_t> reachable);

  const CapabilityMapHeader& header() const { return header_; }
  /// One byte (0 or 1) per sample in the order documented above.
  const std::vector<std::uint8_t>& samples() const { return reachable_; }

  /// Voxel number of (ix, iy, iz), or -1 when outside the grid.
  long voxelIndex(int ix, int iy, int iz) const;
  /// Voxel containing a base-frame point [m], or -1 when outside the grid.
  long voxelAt(const Eigen::Vector3d& point) const;
  /// Centre of a voxel in the base frame [m]. @throws PreconditionError for a bad index
  Eigen::Vector3d voxelCentre(long voxel) const;
  /// Whether sample (voxel, direction, roll) is reachable. @throws PreconditionError for bad indices
  bool reachable(long voxel, int direction, int roll = 0) const;
  /// Reachability index of a voxel (Zacharias et al. 2007): the fraction of its samples that are
  /// reachable, in [0, 1].
  double reachabilityIndex(long voxel) const;
  /// Fraction of all samples that are reachable.
  double reachableFraction() const;

 private:
  CapabilityMapHeader header_;
  std::vector<std::uint8_t> reachable_;
};

// ---------------------------------------------------------------------------------------------
// Building (needs Orocos KDL; defined in the sim library).

/// `count` unit vectors spread evenly over the sphere by the generalised spiral of Saff and
/// Kuijlaars (1997): z = -1 + 2 (k - 1) / (count - 1), longitude advanced by 3.6 / sqrt(count (1 - z^2)).
/// count == 1 gives (0, 0, -1). @throws PreconditionError if count < 1
std::vector<Eigen::Vector3d> saffKuijlaarsDirections(int count);

/// Tool orientation with approach direction `approach` (tool z, unit or not) and gripper roll [rad]
/// about it. Roll 0: tool y (the fingers' closing direction) is horizontal, tool y = normalise(z_up x
/// approach); for approaches within about 8 degrees of vertical the reference is tool y =
/// normalise(approach x x_base) instead. Positive roll turns tool x and y about the approach.
/// @throws PreconditionError if approach is zero or not finite
Eigen::Matrix3d toolOrientation(const Eigen::Vector3d& approach, double roll);

/// Fingerprint of everything in an arm that changes its kinematics (mount, DH table, joint limits,
/// tool offset): 16 hex digits of FNV-1a over the numbers printed with 17 significant digits.
std::string armKinematicsHash(const ArmDescription& arm);

/// The most random IK starts per sample a user may ask for (`capmap build --restarts`, the Python
/// module's restarts=).
inline constexpr int kMaxIkRestarts = 100;

struct CapabilityMapOptions {
  double voxelSize = 0.05;    ///< [m]
  int directions = 64;        ///< approach directions per voxel
  int rolls = 4;              ///< gripper rolls per direction (1 is used when the wrist is roll-free)
  int jobs = 1;               ///< worker threads (the result does not depend on it)
  std::uint64_t seed = 1;
  /// Random initial configurations per sample after the warm start, and LMA iterations per attempt.
  /// Many short attempts beat few long ones: on the B21r arm 8 x 15 found slightly more reachable
  /// samples than 20 x 300 at a twentieth of the time (docs/capability-map.md).
  int restarts = 8;
  int maxIterations = 15;
  double positionTolerance = 0.005;    ///< [m]
  double orientationTolerance = 0.05;  ///< [rad]
  /// Optional bounds of the grid in the base frame [m] (min, max corners); default: a cube around
  /// the arm's reach sphere.
  std::optional<std::array<Eigen::Vector3d, 2>> bounds;
  /// Called after each finished work unit with (done, total) units, from the worker thread that
  /// finished it, one call at a time (base/parallel.hpp); may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

/// Counts from a build, for reports.
struct CapabilityMapBuildStats {
  std::size_t samples = 0;         ///< all (voxel, direction, roll) samples
  std::size_t pruned = 0;          ///< decided unreachable by the reach bounds without IK
  std::size_t ikSamples = 0;       ///< samples given to the IK
  std::size_t ikAttempts = 0;      ///< LMA runs (warm starts + restarts)
  std::size_t reachable = 0;
  double seconds = 0.0;            ///< wall time [s]
};

/// The arm's joint count, its joint-angle limits relative to home [rad], and inverse kinematics in
/// the base frame by Orocos KDL (ChainIkSolverPos_LMA on the chain mount * DH joints * tool
/// offset, restarts from seeded random configurations, accepted only within the tolerances and
/// the joint limits; angles are moved by 2 pi where that brings them into the limits).
/// Not thread-safe: one solver per thread.
class ArmKinematics {
 public:
  /// @throws InvalidInput if the arm has no joints or non-finite numbers, or limits with min > max
  explicit ArmKinematics(const ArmDescription& arm, int maxIterations = 100);
  ~ArmKinematics();
  ArmKinematics(ArmKinematics&&) noexcept;
  ArmKinematics& operator=(ArmKinematics&&) noexcept;
  ArmKinematics(const ArmKinematics&) = delete;
  ArmKinematics& operator=(const ArmKinematics&) = delete;

  int jointCount() const;
  /// Base frame <- tool frame for joint angles q relative to home (KDL forward kinematics).
  /// @throws PreconditionError if q has the wrong size
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;
  /// One LMA run from `initial`; the solution if it is within the tolerances and the limits.
  std::optional<Eigen::VectorXd> solveFrom(const Eigen::Isometry3d& target, const Eigen::VectorXd& initial,
                                           double positionTolerance = 0.005, double orientationTolerance = 0.05);
  /// solveFrom `warmStart` (if given), then from `restarts` configurations drawn uniformly within the
  /// limits from a stream seeded with `seed`.
  std::optional<Eigen::VectorXd> solve(const Eigen::Isometry3d& target, std::uint64_t seed, int restarts,
                                       const Eigen::VectorXd* warmStart = nullptr,
                                       double positionTolerance = 0.005, double orientationTolerance = 0.05);
  /// Number of LMA runs since construction.
  std::size_t attempts() const;
  /// Joint-angle limits relative to home [rad].
  const Eigen::VectorXd& lowerLimits() const;
  const Eigen::VectorXd& upperLimits() const;
  /// q with each angle moved by multiples of 2 pi into its limits where possible; nullopt if some
  /// angle cannot be.
  std::optional<Eigen::VectorXd> wrapIntoLimits(const Eigen::VectorXd& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Whether the arm's last joint rolls the tool about its own approach axis (last DH a = 0 and
/// sin(alpha) = 0) through a range of at least 2 pi.
bool armIsRollFree(const ArmDescription& arm);

/// Builds the capability map of `arm` (of the robot named `robotName`). Work is split by
/// (direction, roll) over `options.jobs` threads; each unit walks the voxels in a serpentine order,
/// warm-starting the IK from the previous voxel's solution, then `restarts` random starts seeded by
/// (seed, direction, roll): the map depends on the seed only, never on the thread count.
/// Samples whose tool position or wrist point lies beyond the arm's reach are unreachable without IK.
/// @throws InvalidInput for bad options (voxel <= 0, directions or rolls out of range, bad bounds)
CapabilityMap buildCapabilityMap(const ArmDescription& arm, const std::string& robotName,
                                 const CapabilityMapOptions& options = {}, CapabilityMapBuildStats* stats = nullptr);

/// @throws ModelError if the map was built for another robot name, arm, or kinematics hash.
void requireCompatible(const CapabilityMap& map, const RobotDescription& robot, const ArmDescription& arm,
                       const std::string& source = "");

// ---------------------------------------------------------------------------------------------
// Lookups.

/// The nearest sample of a tool pose, and how far the pose is from it.
struct CapabilityLookup {
  bool inside = false;         ///< the position lies in the grid (outside: beyond reach, unreachable)
  bool reachable = false;      ///< the nearest sample's flag (false when outside)
  long voxel = -1;
  int direction = -1;
  int roll = 0;
  double positionError = 0.0;  ///< distance to the voxel centre [m] (<= sqrt(3)/2 voxelSize)
  double directionError = 0.0; ///< angle between the approach and the nearest direction [rad]
};

/// Nearest-sample lookup of a tool pose given in the base frame: the voxel containing the position,
/// the direction nearest to the tool z axis, and the roll nearest to the tool's roll measured in
/// that direction's roll-0 frame (toolOrientation). The approximation: the answer is the one for
/// the voxel centre (up to sqrt(3)/2 voxel away) and the nearest direction (up to about
/// 2 / sqrt(directions) rad away).
CapabilityLookup lookupCapability(const CapabilityMap& map, const Eigen::Isometry3d& toolInBase);

/// Conservative reachability for filtering (the "theoretical kinematic upper bound" of 3.2.2): a
/// tool pose counts as unreachable only if no sample is reachable among the (up to) 8 voxels whose
/// centres surround the position and the `neighbourDirections` directions nearest the approach
/// (with the nearest roll, or every roll when `anyRoll`). Positions outside the grid are unreachable.
bool reachableConservative(const CapabilityMap& map, const Eigen::Isometry3d& toolInBase,
                           int neighbourDirections = 3, bool anyRoll = false);

/// A base pose in the RFS (or world) plane: (x, y, yaw) [m, m, rad].
struct BasePose2 {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

/// Base frame <- grasp frame: the grasp's tool pose (given in the RFS or world, z up from the floor)
/// seen from a base at `base` in the same frame.
Eigen::Isometry3d graspInBase(const Eigen::Isometry3d& grasp, const BasePose2& base);

/// A base pose's reachability for a grasp (evaluation strategy INVERSE_REACHABILITY).
struct ReachabilityScore {
  BasePose2 base;
  bool reachable = false;   ///< reachableConservative
  double score = 0.0;       ///< trilinear interpolation over the 8 surrounding voxels of the
                            ///< fraction of reachable samples among the 3 directions nearest the
                            ///< approach (nearest roll), in [0, 1]
  double index = 0.0;       ///< trilinear interpolation of the voxels' reachability index
                            ///< (dexterity, all directions), in [0, 1]
};

/// Scores each candidate base pose for the grasp pose `grasp` (tool frame in the RFS / world).
std::vector<ReachabilityScore> reachabilityScores(const CapabilityMap& map, const Eigen::Isometry3d& grasp,
                                                  const std::vector<BasePose2>& bases);

/// Index of the best entry (highest score, ties by index, then the first), or -1 when none has a
/// positive score.
long bestReachability(const std::vector<ReachabilityScore>& scores);

/// Everything the map says about one tool pose (`arplace capmap query`, the Python module).
struct CapabilityAnswer {
  Eigen::Vector3d toolInBase = Eigen::Vector3d::Zero();  ///< the tool point in the base frame [m]
  bool reachable = false;     ///< reachableConservative of the pose in the base frame
  CapabilityLookup nearest;   ///< lookupCapability of it
  ReachabilityScore score;    ///< reachabilityScores for the base
};

/// The tool at `position` with its z axis along `approach` and `roll` about it (toolOrientation),
/// in the frame of `base` (graspInBase; the default base is the identity: the position is given in
/// the base frame), looked up in `map`.
/// @throws InvalidInput (source "", field "approach" / "roll" / "position" / "base") for a zero
///         approach or a non-finite number
CapabilityAnswer queryCapability(const CapabilityMap& map, const Eigen::Vector3d& position,
                                 const Eigen::Vector3d& approach, double roll, const BasePose2& base = {});

// ---------------------------------------------------------------------------------------------
// The prefilter.

/// The grasp pose (tool frame, in the RFS of the request: x = dx, y = dy, z up from the floor) an
/// episode asks for, or nullopt when unknown (then the prefilter says nothing). Must be thread-safe.
using GraspPoseFunction = std::function<std::optional<Eigen::Isometry3d>(const EpisodeRequest&)>;

/// The grasp pose of the simulator's objects (sim/objects.hpp), as the MuJoCo episode places them:
/// the object (request.object, or defaultObjectFor(request.grasp) when empty) stands at
/// (objDx, 0) with yaw objDpsi on a table `tableHeight` high (on its support, for the knife), and the
/// tool pose is object frame * graspToolPose(object grasp).
/// The returned function throws InvalidInput for an unknown object or grasp.
GraspPoseFunction objectGraspPose(double tableHeight = 0.727);

/// Labels an episode Unreachable with reason "unreachable_ik" when the capability map of its arm
/// says the grasp pose is not reachable from the commanded base pose (robDx, robDy, robDpsi), by
/// reachableConservative (navigation noise is not considered; the test is an upper bound). The
/// gripper is taken as symmetric: for maps that are not roll-free the grasp turned by pi about its
/// approach is tried too (as the MuJoCo runner does).
/// Thread-safe when the grasp function is. Requests for an arm without a map are not labelled.
class CapabilityMapPrefilter : public Prefilter {
 public:
  /// @param maps at most one map per arm side
  /// @throws PreconditionError for two maps of one side or an empty grasp function
  CapabilityMapPrefilter(std::vector<CapabilityMap> maps, GraspPoseFunction graspPose, int neighbourDirections = 3);
  std::string name() const override { return "capability_map"; }
  std::optional<EpisodeResult> label(const EpisodeRequest& request) const override;
  const CapabilityMap* map(Arm side) const;

 private:
  std::vector<CapabilityMap> maps_;
  GraspPoseFunction graspPose_;
  int neighbourDirections_;
};

// ---------------------------------------------------------------------------------------------
// Inline definitions of the map data (no kinematics involved).

inline CapabilityMap::CapabilityMap(CapabilityMapHeader header, std::vector<std::uint8_t> reachable)
    : header_(std::move(header)), reachable_(std::move(reachable)) {
  const std::string problem = validateCapabilityMapHeader(header_);
  ARPLACE_REQUIRE(problem.empty(), "valid capability map header: " + problem);
  ARPLACE_REQUIRE(reachable_.size() == header_.sampleCount(), "one flag per capability map sample");
}

inline long CapabilityMap::voxelIndex(int ix, int iy, int iz) const {
  const auto& d = header_.dims;
  if (ix < 0 || iy < 0 || iz < 0 || ix >= d[0] || iy >= d[1] || iz >= d[2]) return -1;
  return static_cast<long>(ix) + static_cast<long>(d[0]) * (static_cast<long>(iy) + static_cast<long>(d[1]) * iz);
}

inline bool CapabilityMap::reachable(long voxel, int direction, int roll) const {
  ARPLACE_REQUIRE(voxel >= 0 && static_cast<std::size_t>(voxel) < header_.voxelCount(), "voxel index in range");
  ARPLACE_REQUIRE(direction >= 0 && direction < header_.directions, "direction index in range");
  ARPLACE_REQUIRE(roll >= 0 && roll < header_.rolls, "roll index in range");
  const std::size_t s = (static_cast<std::size_t>(voxel) * static_cast<std::size_t>(header_.directions) +
                         static_cast<std::size_t>(direction)) * static_cast<std::size_t>(header_.rolls) +
                        static_cast<std::size_t>(roll);
  return reachable_[s] != 0;
}

inline std::string validateCapabilityMapHeader(const CapabilityMapHeader& h) {
  auto num = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return std::string(buffer);
  };
  if (h.robot.empty()) return "robot: must not be empty";
  if (h.arm.empty()) return "arm: must not be empty";
  if (!std::isfinite(h.voxelSize) || h.voxelSize <= 0.0) return "voxel_size: must be a positive number, got " + num(h.voxelSize);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(h.origin[i])) return "origin[" + std::to_string(i) + "]: not a finite number";
    if (h.dims[static_cast<std::size_t>(i)] < 1 || h.dims[static_cast<std::size_t>(i)] > kCapabilityMapMaxDim)
      return "dims[" + std::to_string(i) + "]: must be in [1, " + std::to_string(kCapabilityMapMaxDim) + "], got " +
             std::to_string(h.dims[static_cast<std::size_t>(i)]);
  }
  if (h.directions < 1 || h.directions > kCapabilityMapMaxDirections)
    return "directions: must be in [1, " + std::to_string(kCapabilityMapMaxDirections) + "], got " + std::to_string(h.directions);
  if (h.rolls < 1 || h.rolls > kCapabilityMapMaxRolls)
    return "rolls: must be in [1, " + std::to_string(kCapabilityMapMaxRolls) + "], got " + std::to_string(h.rolls);
  if (h.rollFree && h.rolls != 1) return "rolls: must be 1 for a roll-free map, got " + std::to_string(h.rolls);
  if (h.sampleCount() > kCapabilityMapMaxSamples) return "dims: too many samples (" + std::to_string(h.sampleCount()) + ")";
  if (h.restarts < 0) return "restarts: must not be negative, got " + std::to_string(h.restarts);
  if (h.maxIterations < 1) return "max_iterations: must be at least 1, got " + std::to_string(h.maxIterations);
  if (!std::isfinite(h.positionTolerance) || h.positionTolerance <= 0.0)
    return "position_tolerance: must be a positive number, got " + num(h.positionTolerance);
  if (!std::isfinite(h.orientationTolerance) || h.orientationTolerance <= 0.0)
    return "orientation_tolerance: must be a positive number, got " + num(h.orientationTolerance);
  return "";
}

inline long CapabilityMap::voxelAt(const Eigen::Vector3d& point) const {
  if (!point.allFinite()) return -1;
  int index[3];
  for (int i = 0; i < 3; ++i) {
    const double f = std::floor((point[i] - header_.origin[i]) / header_.voxelSize);
    if (f < 0.0 || f >= header_.dims[static_cast<std::size_t>(i)]) return -1;
    index[i] = static_cast<int>(f);
  }
  return voxelIndex(index[0], index[1], index[2]);
}

inline Eigen::Vector3d CapabilityMap::voxelCentre(long voxel) const {
  ARPLACE_REQUIRE(voxel >= 0 && static_cast<std::size_t>(voxel) < header_.voxelCount(), "voxel index in range");
  const long nx = header_.dims[0], ny = header_.dims[1];
  const long ix = voxel % nx, iy = (voxel / nx) % ny, iz = voxel / (nx * ny);
  return header_.origin + header_.voxelSize * Eigen::Vector3d(static_cast<double>(ix) + 0.5,
                                                              static_cast<double>(iy) + 0.5,
                                                              static_cast<double>(iz) + 0.5);
}

inline double CapabilityMap::reachabilityIndex(long voxel) const {
  ARPLACE_REQUIRE(voxel >= 0 && static_cast<std::size_t>(voxel) < header_.voxelCount(), "voxel index in range");
  const std::size_t per = static_cast<std::size_t>(header_.directions) * static_cast<std::size_t>(header_.rolls);
  const std::size_t first = static_cast<std::size_t>(voxel) * per;
  std::size_t count = 0;
  for (std::size_t s = first; s < first + per; ++s) count += reachable_[s] != 0 ? 1 : 0;
  return static_cast<double>(count) / static_cast<double>(per);
}

inline double CapabilityMap::reachableFraction() const {
  if (reachable_.empty()) return 0.0;
  std::size_t count = 0;
  for (std::uint8_t b : reachable_) count += b != 0 ? 1 : 0;
  return static_cast<double>(count) / static_cast<double>(reachable_.size());
}

}  // namespace arplace

#pragma once
/// @file gather.hpp
/// Gathering experience (dissertation 3.2.1, 3.5, DESIGN.md §5-6): a design of object poses and
/// base positions in the relative feature space, expanded into episode requests in a deterministic
/// order, labelled by prefilters or run by episode runners on worker threads, and committed to the
/// experience store in batches. Resumable: requests whose row is in the store are skipped, so a
/// gathering killed at any moment and started again ends with the same store as an uninterrupted
/// one. Shardable: `--shard I/N` processes the I-th of N disjoint parts of the design.

#include "arplace/geometry/polygon.hpp"
#include "arplace/io/experience_store.hpp"
#include "arplace/sim/episode.hpp"
#include "arplace/types.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace arplace {

/// The inclusive range first, first + step, ..., up to last.
struct DesignRange {
  double first = 0.0;
  double last = 0.0;
  double step = 1.0;  ///< > 0
};

/// The values of a range: n = floor((last - first) / step + 1e-6) + 1 values first + i * step
/// (the 1e-6 tolerates the rounding of decimal steps). Lengths (angle = false) are rounded to
/// 1e-9 m so that 0.07 + 3 * 0.1 is 0.37 exactly as a decimal reads; angles (angle = true) are
/// normalised to (-pi, pi] and not rounded (190 deg -> -170 deg).
/// @throws PreconditionError for non-finite numbers, step <= 0, last < first or more than 10^6 values
std::vector<double> rangeValues(const DesignRange& range, bool angle);

/// A full-factorial design in the RFS (3.2.1, Fig. 3.5): object poses obj_dx x obj_dpsi, base
/// positions rob_dx x rob_dy, one base yaw.
struct GatherDesign {
  DesignRange objDx{0.37, 0.37, 0.1};  ///< [m]
  DesignRange objDpsi{0.0, 0.0, 1.0};  ///< [rad]
  DesignRange robDx{-0.63, -0.63, 0.05};  ///< [m]
  DesignRange robDy{0.0, 0.0, 0.05};   ///< [m]
  double robDpsi = 0.0;                ///< commanded base yaw relative to +dx [rad] (0: facing the table)
};

/// An object pose of the design (dy_obj = 0 by construction of the RFS).
struct ObjectPose {
  double dx = 0.0;    ///< [m]
  double dpsi = 0.0;  ///< [rad]
};

/// The human-biased exploration of 3.5 (Fig. 3.18): base positions are tried in rings of equal
/// distance to a region of human manipulation places, ring 0 being the region itself, ring k the
/// design base positions whose distance d to the region lies in ((k-1) w, k w] for ring width w;
/// exploration of an object pose stops after the first non-empty ring without a success.
struct HumanBiasedStrategy {
  Polygon region;             ///< simple CCW polygon (the convex hull of human places) [m, RFS]
  double ring = 0.05;         ///< ring width w [m] (5 cm in the dissertation)
  bool followObject = false;  ///< region given relative to the object: shifted by (dx_obj, 0)
  int samplesPerRing = 0;     ///< 0: every design base position in a ring; n > 0: n of them drawn
                              ///< at random (seeded by the plan's seed, the pose and the ring)
};

enum class GatherStrategy { Grid, HumanBiased };

/// What to gather.
struct GatherPlan {
  std::string grasp = "side";   ///< "side", "top"
  std::string object = "cup";   ///< "cup", "glass", "plate", "knife"
  Arm arm = Arm::Right;
  std::uint64_t seed = 1;       ///< master seed; each request's seed is derived from it and its key
  GatherDesign design;
  GatherStrategy strategy = GatherStrategy::Grid;
  HumanBiasedStrategy humanBiased;  ///< used when strategy == HumanBiased
};

/// Object poses in design order: obj_dx major, obj_dpsi minor.
std::vector<ObjectPose> designPoses(const GatherDesign& design);
/// Base positions (dx_rob, dy_rob) in design order: rob_dx major, rob_dy minor [m].
std::vector<Vector2> designBasePositions(const GatherDesign& design);

/// The seed of a request: deriveSeed(plan seed, "grasp/arm/object/obj_dx/obj_dpsi/rob_dx/rob_dy/
/// rob_dpsi" with the numbers in shortest round-trip form), top bit cleared so that it reads the
/// same as a signed SQLite integer. The object takes part so that episodes of two objects with the
/// same grasp never share a store key.
std::uint64_t requestSeed(std::uint64_t planSeed, const EpisodeRequest& request);

/// The request for one pose and base position, seed included.
EpisodeRequest makeRequest(const GatherPlan& plan, const ObjectPose& pose, const Vector2& base);

/// Every request of the full grid in its deterministic order: poses in designPoses order, for each
/// the base positions in designBasePositions order. Request i belongs to shard i % N.
std::vector<EpisodeRequest> expandDesign(const GatherPlan& plan);

/// Ring index (HumanBiasedStrategy) of a base position for an object pose: 0 inside or on the
/// region, else ceil(d / ring - 1e-9) for its distance d to the region.
int ringIndex(const HumanBiasedStrategy& strategy, const ObjectPose& pose, const Vector2& base);

/// Shard I of N (0 <= I < N).
struct GatherShard {
  int index = 0;
  int count = 1;
};

/// Parses "I/N". @throws InvalidInput(source "--shard", ...) for anything else or I >= N
GatherShard parseShard(const std::string& text);

struct GatherProgress {
  long done = 0;         ///< requests of this shard finished (stored before, labelled or run now)
  long total = 0;        ///< requests of this shard known so far (human-biased: grows ring by ring)
  double elapsedS = 0.0; ///< wall time since the start [s]
  double ratePerS = 0.0; ///< rows committed per second of wall time in this run [1/s]
  double etaS = -1.0;    ///< estimated remaining wall time [s]; < 0 when unknown
};

struct GatherOptions {
  int jobs = 1;            ///< worker threads, each with its own runner (>= 1)
  GatherShard shard;
  int batchSize = 64;      ///< rows per transaction (>= 1)
  /// Stop after this many new rows (0: no limit). The rows are the first `limit` new ones in the
  /// deterministic order, whatever `jobs` is (for tests of resumption and time-boxed runs).
  long limit = 0;
  /// Called on the calling thread at most once per progressIntervalS and once at the end.
  std::function<void(const GatherProgress&)> progress;
  double progressIntervalS = 0.5;
};

/// Counts of a gathering. The outcome and reason counts cover every request of the shard that has
/// a row in the store at the end (stored before or now); the prefilter counts cover every request
/// of the shard considered, stored before or not, by the first prefilter that labels it.
struct GatherSummary {
  long requests = 0;       ///< requests of this shard considered
  long alreadyStored = 0;  ///< of those, rows that were in the store at the start
  long executed = 0;       ///< episodes run now
  long labelled = 0;       ///< prefilter labels written now
  long committed = 0;      ///< new rows written now
  std::map<std::string, long> outcomes;          ///< "success", "failure", "unreachable"
  std::map<std::string, long> reasons;           ///< "failure/slipped", "unreachable/base_collision", ...
  std::map<std::string, long> savedByPrefilter;  ///< prefilter name -> episodes it saved
  int rings = 0;           ///< human-biased: largest ring index explored, else 0
  double wallS = 0.0;      ///< [s]
  bool complete = false;   ///< false when stopped by options.limit before the end
};

/// Gathers `plan` into `store`: skips requests whose key is stored, labels with the first prefilter
/// that labels a request (Outcome::Unreachable, no episode), runs the rest on options.jobs threads
/// (one runner each, made by `makeRunner` on the calling thread), and commits rows in batches of
/// options.batchSize, one transaction each, from the calling thread. Grid: the shard's requests of
/// expandDesign. Human-biased: the shard's object poses (pose index % N == I), ring by ring.
/// Prefilters must be thread-safe (they are called from the calling thread only, in fact).
/// @throws whatever a runner throws (after committing the rows finished before), InvalidInput from
/// the store, PreconditionError for bad options (jobs < 1, batchSize < 1, a bad shard, limit < 0)
GatherSummary gather(const GatherPlan& plan, const EpisodeRunnerFactory& makeRunner,
                     const std::vector<const Prefilter*>& prefilters, io::ExperienceStore& store,
                     const GatherOptions& options = {});

/// The rows of `store` that belong to `plan`'s design (grasp, arm, a design pose and base
/// position, the design's base yaw, and the request's derived seed), in store order.
std::vector<Experience> designRows(const GatherPlan& plan, const io::ExperienceStore& store);

/// The grasp's tool pose for a request in its RFS (x = dx, y = dy, z up from the floor), placed as
/// the MuJoCo runner places it: the object frame at (obj_dx, 0, tableHeight + support height)
/// turned by obj_dpsi about z, times graspToolPose of the object's grasp (sim/objects.hpp). For the
/// capability-map prefilter (its GraspPoseFunction). The runner also tries the pose turned by pi
/// about the approach (the fingers are symmetric); a roll-free map (capability_map.hpp) does not
/// tell the two apart. nullopt for an unknown object or an object whose grasp is not request.grasp.
std::optional<Eigen::Isometry3d> requestGraspPose(const EpisodeRequest& request, double tableHeight);

/// A plain-text summary: one line per count (for stderr and reports).
std::string formatGatherSummary(const GatherSummary& summary);

}  // namespace arplace

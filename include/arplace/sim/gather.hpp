#pragma once
/// @file gather.hpp
/// Gathering experience (dissertation 3.2.1, 3.5, docs/design.md §5-6): a design of object poses and
/// base positions in the relative feature space, expanded into episode requests in a deterministic
/// order, labelled by prefilters or run by episode runners on worker threads, and committed to the
/// experience store in batches. Resumable: requests whose row is in the store are skipped, so a
/// gathering killed at any moment and started again ends with the same store as an uninterrupted
/// one. Shardable: `--shard I/N` processes the I-th of N disjoint parts of the design.

#include "arplace/base/types.hpp"
#include "arplace/experience/design.hpp"
#include "arplace/experience/episode.hpp"
#include "arplace/experience/experience.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace arplace {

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

/// The largest `limit` a user may ask for (`gather --limit`, the Python module's limit=).
inline constexpr long kMaxGatherLimit = 1'000'000'000;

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
/// (the calling thread one of them; one runner each, made by `makeRunner` on the calling thread),
/// and commits rows in batches of options.batchSize, one transaction each, from the calling thread,
/// in an order independent of options.jobs: of each list of requests (the grid shard, a ring wave),
/// the prefilter labels first, then the episodes' rows in request order. Grid: the shard's requests of
/// the DesignGrid (index % N == I), streamed in lists of 16384, so memory does not grow with the
/// design; a run stopped by options.limit counts the requests up to the end of the list that reached
/// it. Human-biased: the shard's object poses (pose index % N == I) in groups of consecutive poses
/// holding at most 2^20 base positions together (all of them for designs up to that size), each
/// group ring by ring. Memory beyond that: the rows of the store for the plan's grasp and arm, which
/// are read at the start to skip what is stored.
/// Prefilters must be thread-safe (they are called from the calling thread only, in fact).
/// @throws whatever a runner throws (after committing the rows finished before), InvalidInput from
/// the store, PreconditionError for bad options (jobs < 1, batchSize < 1, a bad shard, limit < 0)
GatherSummary gather(const GatherPlan& plan, const EpisodeRunnerFactory& makeRunner,
                     const std::vector<const Prefilter*>& prefilters, ExperienceStorage& store,
                     const GatherOptions& options = {});

/// The rows of `store` that belong to `plan`'s design (grasp, arm, a design pose and base
/// position, the design's base yaw, and the request's derived seed), in store order.
std::vector<Experience> designRows(const GatherPlan& plan, const ExperienceStorage& store);

/// The grasp's tool pose for a request in its RFS (x = dx, y = dy, z up from the floor), placed as
/// the MuJoCo runner places it: the object frame at (obj_dx, 0, tableHeight + support height)
/// turned by obj_dpsi about z, times graspToolPose of the object's grasp (sim/objects.hpp). For the
/// capability-map prefilter (its GraspPoseFunction). The runner also tries the pose turned by pi
/// about the approach (the fingers are symmetric); a roll-free map (capability_map.hpp) does not
/// tell the two apart. nullopt for an unknown object or an object whose grasp is not request.grasp.
std::optional<Eigen::Isometry3d> requestGraspPose(const EpisodeRequest& request, double tableHeight);

/// A plain-text summary: one line per count (for stderr and reports).
std::string formatGatherSummary(const GatherSummary& summary);
/// The counts as JSON (`arplace gather --json`, the Python module's gather): {"requests",
/// "already_stored", "executed", "labelled", "committed", "outcomes": {...}, "reasons": {...},
/// "saved_by_prefilter": {...}, "rings", "complete", "wall_s"}.
std::string gatherSummaryJson(const GatherSummary& summary);

}  // namespace arplace

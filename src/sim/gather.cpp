#include "arplace/sim/gather.hpp"

#include "arplace/base/error.hpp"
#include "arplace/base/parallel.hpp"
#include "arplace/base/random.hpp"
#include "arplace/base/text.hpp"
#include "arplace/geometry/pose.hpp"
#include "arplace/sim/objects.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <unordered_map>
#include <utility>

namespace arplace {
namespace {

// -0 reads as 0, as in the store.
std::string shortest(double v) { return shortestDecimal(v + 0.0); }

// The store key of a row as a string: exact (shortest round-trip numbers).
std::string keyOf(const std::string& grasp, Arm arm, double objDx, double objDpsi, double robDx, double robDy,
                  double robDpsi, std::uint64_t seed) {
  std::string k = grasp;
  k += '/';
  k += toString(arm);
  for (double v : {objDx, objDpsi, robDx, robDy, robDpsi}) {
    k += '/';
    k += shortest(v);
  }
  k += '/';
  k += std::to_string(seed);
  return k;
}

std::string keyOf(const Experience& e) {
  return keyOf(e.grasp, e.arm, e.objDx, e.objDpsi, e.robDx, e.robDy, e.robDpsi, e.simSeed);
}

std::string keyOf(const EpisodeRequest& r) {
  return keyOf(r.grasp, r.arm, r.objDx, r.objDpsi, r.robDx, r.robDy, r.robDpsi, r.seed);
}

void checkOptions(const GatherOptions& options) {
  ARPLACE_REQUIRE(options.jobs >= 1, "at least one job");
  ARPLACE_REQUIRE(options.batchSize >= 1, "batch size >= 1");
  ARPLACE_REQUIRE(options.shard.count >= 1 && options.shard.index >= 0 && options.shard.index < options.shard.count,
                  "shard 0 <= I < N");
  ARPLACE_REQUIRE(options.limit >= 0, "limit >= 0");
  ARPLACE_REQUIRE(std::isfinite(options.progressIntervalS) && options.progressIntervalS >= 0.0,
                  "progress interval >= 0");
}

// The rows of one parallel run, finished by the workers in any order and taken by the calling
// thread in request order.
class FinishedRows {
 public:
  explicit FinishedRows(std::size_t count) : rows_(count), finished_(count) {}

  /// Called by the worker that ran request k (one call per k).
  void put(std::size_t k, Experience row) {
    rows_[k] = std::move(row);
    finished_[k].store(true, std::memory_order_release);
  }

  /// Appends to `out` the finished rows not taken yet, in request order, up to the first unfinished
  /// one; returns how many.
  std::size_t takeInOrder(std::vector<Experience>& out) {
    const std::size_t first = next_;
    while (next_ < rows_.size() && finished_[next_].load(std::memory_order_acquire))
      out.push_back(std::move(rows_[next_++]));
    return next_ - first;
  }

  /// Once no worker runs any more: appends every finished row not taken yet, in request order;
  /// returns how many.
  std::size_t takeRest(std::vector<Experience>& out) {
    std::size_t taken = 0;
    for (; next_ < rows_.size(); ++next_)
      if (finished_[next_].load(std::memory_order_acquire)) {
        out.push_back(std::move(rows_[next_]));
        ++taken;
      }
    return taken;
  }

 private:
  std::vector<Experience> rows_;
  std::vector<std::atomic<bool>> finished_;
  std::size_t next_ = 0;  // the first row not taken
};

// One gathering in progress: the stored rows, the counters, the workers and the writer.
class Gatherer {
 public:
  Gatherer(const GatherPlan& plan, const EpisodeRunnerFactory& makeRunner, const std::vector<const Prefilter*>& prefilters,
           ExperienceStorage& store, const GatherOptions& options)
      : plan_(plan), makeRunner_(makeRunner), prefilters_(prefilters), store_(store), options_(options),
        start_(std::chrono::steady_clock::now()) {
    for (Experience& e : store_.read(plan.grasp, plan.arm)) stored_.emplace(keyOf(e), std::move(e));
  }

  /// Processes one list of requests (a grid shard or a ring wave); returns false when the limit
  /// stopped it before the end.
  bool process(const std::vector<EpisodeRequest>& requests, long knownTotal) {
    total_ = knownTotal;
    std::vector<std::size_t> toRun;
    std::vector<Experience> labels;
    std::vector<std::size_t> order;  // indices of new work in request order (for the limit)
    std::vector<std::optional<EpisodeResult>> label(requests.size());
    for (std::size_t i = 0; i < requests.size(); ++i) {
      const EpisodeRequest& r = requests[i];
      ++summary_.requests;
      for (const Prefilter* p : prefilters_) {
        if (auto l = p->label(r)) {
          ++summary_.savedByPrefilter[p->name()];
          label[i] = std::move(l);
          break;
        }
      }
      if (stored_.count(keyOf(r)) != 0) {
        ++summary_.alreadyStored;
        ++done_;
        continue;
      }
      order.push_back(i);
    }
    bool complete = true;
    if (options_.limit > 0) {
      const long budget = std::max(0L, options_.limit - summary_.committed - pendingCount_);
      if (static_cast<long>(order.size()) > budget) {
        order.resize(static_cast<std::size_t>(budget));
        complete = false;
      }
    }
    for (std::size_t i : order) {
      if (label[i]) {
        labels.push_back(toExperience(requests[i], *label[i]));
      } else {
        toRun.push_back(i);
      }
    }
    pendingCount_ += static_cast<long>(labels.size() + toRun.size());
    summary_.labelled += static_cast<long>(labels.size());
    for (Experience& e : labels) enqueue(std::move(e));
    runAll(requests, toRun);
    flush(true);
    return complete;
  }

  const Experience* find(const EpisodeRequest& r) const {
    const auto it = stored_.find(keyOf(r));
    return it == stored_.end() ? nullptr : &it->second;
  }

  GatherSummary finish(bool complete, int rings) {
    for (const auto& [key, e] : accounted_) {
      (void)key;
      ++summary_.outcomes[std::string(toString(e->outcome))];
      if (e->outcome != Outcome::Success) ++summary_.reasons[std::string(toString(e->outcome)) + "/" + e->reason];
    }
    summary_.rings = rings;
    summary_.complete = complete;
    summary_.wallS = elapsed();
    report(true);
    return summary_;
  }

  /// Marks a request's row (if any) as part of this shard's counts.
  void account(const EpisodeRequest& r) {
    const auto it = stored_.find(keyOf(r));
    if (it != stored_.end()) accounted_.emplace(it->first, &it->second);
  }

 private:
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  void enqueue(Experience e) { batch_.push_back(std::move(e)); }

  // Commits the batch when it is full (or always when `all`), updating the stored map.
  void flush(bool all) {
    while (batch_.size() >= static_cast<std::size_t>(options_.batchSize) || (all && !batch_.empty())) {
      const std::size_t n = std::min(batch_.size(), static_cast<std::size_t>(options_.batchSize));
      std::vector<Experience> chunk(std::make_move_iterator(batch_.begin()),
                                    std::make_move_iterator(batch_.begin() + static_cast<long>(n)));
      batch_.erase(batch_.begin(), batch_.begin() + static_cast<long>(n));
      summary_.committed += store_.insert(chunk);
      pendingCount_ -= static_cast<long>(n);
      done_ += static_cast<long>(n);
      committedNow_ += static_cast<long>(n);
      for (Experience& e : chunk) {
        std::string k = keyOf(e);
        stored_.emplace(std::move(k), std::move(e));
      }
      report(false);
    }
  }

  void report(bool force) {
    if (!options_.progress) return;
    const double t = elapsed();
    if (!force && t - lastReport_ < options_.progressIntervalS) return;
    lastReport_ = t;
    GatherProgress p;
    p.done = done_;
    p.total = std::max(total_, done_);
    p.elapsedS = t;
    p.ratePerS = t > 0.0 ? static_cast<double>(committedNow_) / t : 0.0;
    p.etaS = (p.ratePerS > 0.0 && plan_.strategy == GatherStrategy::Grid)
                 ? static_cast<double>(p.total - p.done) / p.ratePerS
                 : (p.done >= p.total && plan_.strategy == GatherStrategy::Grid ? 0.0 : -1.0);
    options_.progress(p);
  }

  // Runs requests[toRun[k]] on parallelFor's workers, one runner each. The calling thread is worker 0
  // (base/parallel.hpp): between its own episodes it takes the rows finished so far, in request
  // order, and commits full batches. After a runner error the rows finished before are committed;
  // after a store error nothing more is written.
  void runAll(const std::vector<EpisodeRequest>& requests, const std::vector<std::size_t>& toRun) {
    if (toRun.empty()) return;
    const int workers = parallelWorkers(toRun.size(), options_.jobs);
    while (static_cast<int>(runners_.size()) < workers) {
      std::unique_ptr<EpisodeRunner> runner = makeRunner_();
      ARPLACE_REQUIRE(runner != nullptr, "the runner factory made a runner");
      runners_.push_back(std::move(runner));
    }
    FinishedRows finished(toRun.size());
    bool storeFailed = false;
    const auto commitFinished = [&] {
      summary_.executed += static_cast<long>(finished.takeInOrder(batch_));
      try {
        flush(false);
      } catch (...) {
        storeFailed = true;
        throw;
      }
      report(false);
    };
    try {
      parallelFor(toRun.size(), options_.jobs, [&](std::size_t k, int worker) {
        const EpisodeRequest& r = requests[toRun[k]];
        finished.put(k, toExperience(r, runners_[static_cast<std::size_t>(worker)]->run(r)));
        if (worker == 0) commitFinished();
      });
    } catch (...) {
      if (storeFailed) throw;
      summary_.executed += static_cast<long>(finished.takeRest(batch_));
      flush(true);
      throw;
    }
    commitFinished();
  }

  const GatherPlan& plan_;
  const EpisodeRunnerFactory& makeRunner_;
  const std::vector<const Prefilter*>& prefilters_;
  ExperienceStorage& store_;
  const GatherOptions& options_;
  std::chrono::steady_clock::time_point start_;
  std::unordered_map<std::string, Experience> stored_;
  std::unordered_map<std::string, const Experience*> accounted_;
  std::vector<std::unique_ptr<EpisodeRunner>> runners_;
  std::vector<Experience> batch_;
  GatherSummary summary_;
  long pendingCount_ = 0;
  long done_ = 0;
  long total_ = 0;
  long committedNow_ = 0;
  double lastReport_ = -1e300;
};

}  // namespace

GatherShard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  GatherShard shard;
  const auto parse = [&](std::string_view s, int& out) {
    const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
    return !s.empty() && res.ec == std::errc() && res.ptr == s.data() + s.size();
  };
  const std::string_view t(text);
  if (slash == std::string::npos || !parse(t.substr(0, slash), shard.index) || !parse(t.substr(slash + 1), shard.count))
    throw InvalidInput("--shard", "", "expected I/N (for example 0/4), got '" + text + "'");
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw InvalidInput("--shard", "", "needs 0 <= I < N, got '" + text + "'");
  return shard;
}

namespace {

// Requests per list handed to the Gatherer: the memory of a grid gathering, whatever the design's
// size (about 300 B a request).
constexpr std::uint64_t kGridChunk = std::uint64_t{1} << 14;

// Grid: the shard's requests of the design (index % N == I), streamed in lists of kGridChunk. A
// run stopped by the limit ends with the list that reached it.
GatherSummary gatherGrid(Gatherer& g, const GatherPlan& plan, const GatherShard& shard) {
  const DesignGrid grid(plan);
  const auto n = static_cast<std::uint64_t>(shard.count), first = static_cast<std::uint64_t>(shard.index);
  const std::uint64_t mine = grid.size() > first ? (grid.size() - first + n - 1) / n : 0;
  bool complete = true;
  std::vector<EpisodeRequest> list;
  for (std::uint64_t k = 0; k < mine && complete; k += kGridChunk) {
    list.clear();
    for (std::uint64_t j = k; j < std::min(mine, k + kGridChunk); ++j) list.push_back(grid.at(first + j * n));
    complete = g.process(list, static_cast<long>(mine));
    for (const EpisodeRequest& r : list) g.account(r);
  }
  return g.finish(complete, 0);
}

// One object pose of a human-biased gathering: its base positions ring by ring.
struct RingedPose {
  ObjectPose pose;
  std::vector<std::vector<Vector2>> rings;  // candidates per ring
  bool active = true;                       // no ring without a success yet
};

// Design pose `i` with the design's base positions sorted into rings; with samplesPerRing, a
// seeded sample of each ring.
RingedPose ringedPose(const GatherPlan& plan, const DesignGrid& grid, std::uint64_t i) {
  const HumanBiasedStrategy& hb = plan.humanBiased;
  RingedPose s;
  s.pose = grid.pose(i);
  for (std::uint64_t b = 0; b < grid.baseCount(); ++b) {
    const Vector2 base = grid.base(b);
    const int k = ringIndex(hb, s.pose, base);
    if (static_cast<std::size_t>(k) >= s.rings.size()) s.rings.resize(static_cast<std::size_t>(k) + 1);
    s.rings[static_cast<std::size_t>(k)].push_back(base);
  }
  if (hb.samplesPerRing > 0) {
    for (std::size_t k = 0; k < s.rings.size(); ++k) {
      std::vector<Vector2>& ring = s.rings[k];
      Random random(deriveSeed(plan.seed, "human_biased/" + std::to_string(i) + "/" + std::to_string(k)));
      for (std::size_t j = ring.size(); j > 1; --j) std::swap(ring[j - 1], ring[random.next() % j]);
      if (ring.size() > static_cast<std::size_t>(hb.samplesPerRing)) ring.resize(static_cast<std::size_t>(hb.samplesPerRing));
    }
  }
  return s;
}

// The requests of ring k of every active pose, and per pose its [begin, end) in them.
struct Wave {
  std::vector<EpisodeRequest> requests;
  std::vector<std::pair<std::size_t, std::size_t>> spans;
};

Wave ringWave(const GatherPlan& plan, const std::vector<RingedPose>& poses, std::size_t k) {
  Wave wave;
  for (const RingedPose& s : poses) {
    const std::size_t begin = wave.requests.size();
    if (s.active && k < s.rings.size())
      for (const Vector2& b : s.rings[k]) wave.requests.push_back(makeRequest(plan, s.pose, b));
    wave.spans.emplace_back(begin, wave.requests.size());
  }
  return wave;
}

// A pose whose ring of this wave had no success stops (an empty ring neither stops nor continues it).
void stopPosesWithoutSuccess(const Gatherer& g, const Wave& wave, std::vector<RingedPose>& poses) {
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const auto [begin, end] = wave.spans[p];
    if (begin == end) continue;
    bool success = false;
    for (std::size_t j = begin; j < end; ++j) {
      const Experience* e = g.find(wave.requests[j]);
      success = success || (e != nullptr && e->outcome == Outcome::Success);
    }
    if (!success) poses[p].active = false;
  }
}

// Base positions held at once by a human-biased gathering (16 B each): the shard's poses are
// explored in groups of consecutive poses whose base positions add up to at most this (a group has
// one pose at least).
constexpr std::uint64_t kHumanBiasedGroupBases = std::uint64_t{1} << 20;

// Human-biased: the shard's poses (pose index % N == I) in groups; in each group, waves of rings
// over its poses, ring 0 first, until no pose of the group is active.
GatherSummary gatherHumanBiased(Gatherer& g, const GatherPlan& plan, const GatherShard& shard) {
  const DesignGrid grid(plan);
  const auto n = static_cast<std::uint64_t>(shard.count);
  const std::uint64_t perGroup = std::max<std::uint64_t>(1, kHumanBiasedGroupBases / std::max<std::uint64_t>(1, grid.baseCount()));
  bool complete = true;
  int explored = 0;
  long known = 0;
  for (std::uint64_t next = static_cast<std::uint64_t>(shard.index); next < grid.poseCount() && complete;) {
    std::vector<RingedPose> poses;
    for (; next < grid.poseCount() && poses.size() < perGroup; next += n) poses.push_back(ringedPose(plan, grid, next));
    std::size_t rings = 0;
    for (const RingedPose& s : poses) rings = std::max(rings, s.rings.size());
    for (std::size_t k = 0; k < rings && complete; ++k) {
      const Wave wave = ringWave(plan, poses, k);
      if (wave.requests.empty()) continue;
      explored = std::max(explored, static_cast<int>(k));
      known += static_cast<long>(wave.requests.size());
      complete = g.process(wave.requests, known);
      for (const EpisodeRequest& r : wave.requests) g.account(r);
      if (complete) stopPosesWithoutSuccess(g, wave, poses);
    }
  }
  return g.finish(complete, explored);
}

}  // namespace

GatherSummary gather(const GatherPlan& plan, const EpisodeRunnerFactory& makeRunner,
                     const std::vector<const Prefilter*>& prefilters, ExperienceStorage& store,
                     const GatherOptions& options) {
  checkOptions(options);
  ARPLACE_REQUIRE(static_cast<bool>(makeRunner), "a runner factory");
  for (const Prefilter* p : prefilters) ARPLACE_REQUIRE(p != nullptr, "non-null prefilters");
  Gatherer g(plan, makeRunner, prefilters, store, options);
  return plan.strategy == GatherStrategy::Grid ? gatherGrid(g, plan, options.shard)
                                               : gatherHumanBiased(g, plan, options.shard);
}

std::vector<Experience> designRows(const GatherPlan& plan, const ExperienceStorage& store) {
  const std::vector<ObjectPose> poses = designPoses(plan.design);
  const std::vector<Vector2> bases = designBasePositions(plan.design);
  std::unordered_map<std::string, int> poseKeys, baseKeys;
  for (const ObjectPose& p : poses) poseKeys.emplace(shortest(p.dx) + "/" + shortest(p.dpsi), 0);
  for (const Vector2& b : bases) baseKeys.emplace(shortest(b.x()) + "/" + shortest(b.y()), 0);
  const double robDpsi = normalizeAngle(plan.design.robDpsi);
  std::vector<Experience> rows;
  for (Experience& e : store.read(plan.grasp, plan.arm)) {
    if (e.robDpsi != robDpsi) continue;
    if (poseKeys.count(shortest(e.objDx) + "/" + shortest(e.objDpsi)) == 0) continue;
    if (baseKeys.count(shortest(e.robDx) + "/" + shortest(e.robDy)) == 0) continue;
    const EpisodeRequest r = makeRequest(plan, {e.objDx, e.objDpsi}, {e.robDx, e.robDy});
    if (r.seed != e.simSeed) continue;
    rows.push_back(std::move(e));
  }
  return rows;
}

std::optional<Eigen::Isometry3d> requestGraspPose(const EpisodeRequest& request, double tableHeight) {
  ObjectModel object;
  try {
    object = objectModel(request.object);
  } catch (const InvalidInput&) {
    return std::nullopt;
  }
  if (object.grasp.name != request.grasp) return std::nullopt;
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() = Eigen::AngleAxisd(request.objDpsi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  frame.translation() = Eigen::Vector3d(request.objDx, 0.0, tableHeight + object.supportHeight);
  return frame * graspToolPose(object.grasp);
}

std::string formatGatherSummary(const GatherSummary& s) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "requests %ld: %ld already stored, %ld run now, %ld labelled now, %ld new rows%s\n",
                s.requests, s.alreadyStored, s.executed, s.labelled, s.committed, s.complete ? "" : " (stopped early)");
  out += line;
  for (const auto& [name, count] : s.outcomes) {
    std::snprintf(line, sizeof line, "  %-12s %8ld\n", name.c_str(), count);
    out += line;
  }
  for (const auto& [name, count] : s.reasons) {
    std::snprintf(line, sizeof line, "    %-32s %8ld\n", name.c_str(), count);
    out += line;
  }
  for (const auto& [name, count] : s.savedByPrefilter) {
    std::snprintf(line, sizeof line, "  prefilter %-16s saved %ld episodes\n", name.c_str(), count);
    out += line;
  }
  if (s.rings > 0) {
    std::snprintf(line, sizeof line, "  rings explored up to %d\n", s.rings);
    out += line;
  }
  std::snprintf(line, sizeof line, "  wall time %.2f s\n", s.wallS);
  out += line;
  return out;
}

std::string gatherSummaryJson(const GatherSummary& summary) {
  const auto counts = [](const std::map<std::string, long>& c) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, count] : c) j[name] = count;
    return j;
  };
  const nlohmann::json j = {{"requests", summary.requests},
                            {"already_stored", summary.alreadyStored},
                            {"executed", summary.executed},
                            {"labelled", summary.labelled},
                            {"committed", summary.committed},
                            {"outcomes", counts(summary.outcomes)},
                            {"reasons", counts(summary.reasons)},
                            {"saved_by_prefilter", counts(summary.savedByPrefilter)},
                            {"rings", summary.rings},
                            {"complete", summary.complete},
                            {"wall_s", summary.wallS}};
  return j.dump(2) + "\n";
}

}  // namespace arplace

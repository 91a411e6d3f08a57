#pragma once
/// @file parallel.hpp
/// The one parallel loop of the project: independent tasks on a few threads (object poses of the
/// learner, episodes of a gathering or an evaluation, voxels of a capability map). Results must not
/// depend on the number of threads, so every task writes only its own slot; per-thread state (an
/// episode runner, a workspace) is indexed by the worker number.

#include <cstddef>
#include <functional>

namespace arplace {

/// The most worker threads a user may ask for (`--jobs` of every command, `jobs=` of the Python
/// module).
inline constexpr int kMaxJobs = 1024;

/// The task of index `index` [0, count), run by worker `worker` [0, parallelWorkers(count, jobs)).
using ParallelTask = std::function<void(std::size_t index, int worker)>;
/// Called after each finished task with the number of finished tasks; calls never overlap.
using ParallelProgress = std::function<void(std::size_t done)>;

/// The number of workers parallelFor(count, jobs, ...) uses: min(max(jobs, 1), count).
int parallelWorkers(std::size_t count, int jobs);

/// Runs task(i, worker) for every i in [0, count) on parallelWorkers(count, jobs) threads, the
/// calling thread being worker 0 (with one worker: in the calling thread, in index order). Tasks
/// are handed out in index order. The first exception thrown (in time: with several workers not
/// necessarily the lowest index's) is rethrown after every thread has stopped; tasks not yet
/// started are skipped once one has failed. `progress`, when
/// given, is called after each finished task, from the thread that finished it, one call at a time.
void parallelFor(std::size_t count, int jobs, const ParallelTask& task, const ParallelProgress& progress = {});

}  // namespace arplace

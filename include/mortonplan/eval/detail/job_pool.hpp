#pragma once
// The worker pool of `bench` and `profile` (internal to the eval area): independent jobs 0..n-1 on
// a few threads, each result stored at its job's index, so the results do not depend on the thread
// count or on the completion order.

#include <cstddef>
#include <functional>
#include <type_traits>
#include <vector>

namespace mortonplan::detail {

/// (done, total) after each finished job; calls are serialized and `done` counts 1..total.
using JobProgress = std::function<void(std::size_t done, std::size_t total)>;

/// Runs job(i) for every i in [0, count) on max(1, min(threads, count)) worker threads, each
/// pulling the next index, and returns when all have finished; then `progress` (may be empty) is
/// called after each job. When a job (or `progress`) throws, the workers take no new job and the
/// first exception is rethrown here once all of them have stopped.
void for_each_job(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& job,
                  const JobProgress& progress);

/// for_each_job collecting job(i)'s value at index i (R default-constructible).
template <class Job, class R = std::invoke_result_t<Job&, std::size_t>>
std::vector<R> map_jobs(std::size_t count, unsigned threads, Job&& job, const JobProgress& progress) {
  std::vector<R> results(count);
  for_each_job(
      count, threads, [&](std::size_t i) { results[i] = job(i); }, progress);
  return results;
}

}  // namespace mortonplan::detail

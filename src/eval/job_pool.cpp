#include "mortonplan/eval/detail/job_pool.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace mortonplan::detail {

void for_each_job(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& job,
                  const JobProgress& progress) {
  if (count == 0) return;
  const auto workers = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, count)));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;  // guards done, progress and first_error
  std::size_t done = 0;
  std::exception_ptr first_error;
  {
    std::vector<std::jthread> pool;
    pool.reserve(workers);
    for (unsigned t = 0; t < workers; ++t) {
      pool.emplace_back([&] {
        for (std::size_t i = next.fetch_add(1); i < count && !failed; i = next.fetch_add(1)) {
          try {
            job(i);
            std::lock_guard lock(mu);
            ++done;
            if (progress) progress(done, count);
          } catch (...) {
            std::lock_guard lock(mu);
            if (!first_error) first_error = std::current_exception();
            failed = true;
            return;
          }
        }
      });
    }
  }  // joins
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace mortonplan::detail

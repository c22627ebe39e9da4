#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "mortonplan/eval/detail/job_pool.hpp"

namespace mortonplan {
namespace {

TEST(JobPool, ResultsByIndexWhateverTheThreadCount) {
  for (const unsigned threads : {0u, 1u, 2u, 7u, 64u}) {
    std::vector<std::size_t> progress;
    const std::vector<std::size_t> r = detail::map_jobs(
        50, threads, [](std::size_t i) { return i * i; },
        [&](std::size_t done, std::size_t total) {
          EXPECT_EQ(total, 50u);
          progress.push_back(done);  // serialized: no lock needed here
        });
    ASSERT_EQ(r.size(), 50u);
    for (std::size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i], i * i) << threads;
    ASSERT_EQ(progress.size(), 50u);
    for (std::size_t i = 0; i < progress.size(); ++i) EXPECT_EQ(progress[i], i + 1);
  }
}

TEST(JobPool, UsesAtMostOneWorkerPerJob) {
  std::atomic<int> running{0}, most{0};
  detail::for_each_job(3, 16,
                       [&](std::size_t) {
                         const int now = ++running;
                         for (int m = most; now > m && !most.compare_exchange_weak(m, now);) {
                         }
                         std::this_thread::sleep_for(std::chrono::milliseconds(20));
                         --running;
                       },
                       {});
  EXPECT_LE(most.load(), 3);
  detail::for_each_job(0, 4, [](std::size_t) { FAIL() << "no job to run"; }, {});
}

TEST(JobPool, FirstExceptionIsRethrownAfterTheWorkersStop) {
  for (const unsigned threads : {1u, 2u}) {
    std::atomic<int> ran{0};
    auto job = [&](std::size_t i) {
      if (i == 3) throw std::runtime_error("job 3");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ++ran;
    };
    EXPECT_THROW(detail::for_each_job(1000, threads, job, {}), std::runtime_error);
    if (threads == 1) {
      EXPECT_EQ(ran.load(), 3);  // jobs 0..2, then no new one
    } else {
      EXPECT_LT(ran.load(), 500);  // the other worker stops too (its 1000 jobs would take >= 1 s)
    }
  }
}

}  // namespace
}  // namespace mortonplan

#pragma once
// A planning run's wall-clock deadline, shared by the planner's search loop and by the set-up work
// before it (building the collision world and the drivable area, refining a path), so that a run
// that reaches its time limit in set-up stops there instead of overrunning (docs/planners.md,
// "Time limits"). Thread safety: a Deadline is a value; reading it is thread-safe.

#include <chrono>
#include <stdexcept>
#include <string>

namespace mortonplan {

/// Thrown by set-up work that checks a Deadline when the deadline has passed; run_planner turns it
/// into a Failed result with the message "time limit reached".
class TimeLimitReached : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  /// Never expires.
  Deadline() = default;
  /// Expires `limit_s` [s] after `start`; a limit beyond the clock's range never expires.
  Deadline(Clock::time_point start, double limit_s) : start_(start), end_(Clock::time_point::max()) {
    const std::chrono::duration<double> limit(limit_s);
    if (limit < std::chrono::duration<double>(Clock::time_point::max() - start))
      end_ = start + std::chrono::duration_cast<Clock::duration>(limit);
  }
  static Deadline from_now(double limit_s) { return Deadline(Clock::now(), limit_s); }

  bool bounded() const { return end_ != Clock::time_point::max(); }
  bool expired() const { return bounded() && Clock::now() >= end_; }
  /// Throws TimeLimitReached("time limit reached during <what>") when expired.
  void check(const char* what) const {
    if (expired()) throw TimeLimitReached(std::string("time limit reached during ") + what);
  }
  Clock::time_point start() const { return start_; }
  /// When it expires (Clock::time_point::max() when never).
  Clock::time_point end() const { return end_; }
  /// Since the start [ms].
  double elapsed_ms() const { return std::chrono::duration<double, std::milli>(Clock::now() - start_).count(); }

 private:
  Clock::time_point start_ = Clock::now();
  Clock::time_point end_ = Clock::time_point::max();
};

/// Asks a Deadline from a search loop at each of its steps (an iteration, one motion of a greedy
/// connection), reading the clock at every `every`-th call. The steps are counted rather than timed
/// so that where the clock is read does not depend on timing: instruction counts (`profile`, which
/// runs under valgrind) stay repeatable. A passed deadline is seen within `every` steps. Holds a
/// copy of the deadline (a value); one loop's state, not thread-safe.
class DeadlinePoller {
 public:
  explicit DeadlinePoller(const Deadline& deadline, int every = 16) : deadline_(deadline), every_(every) {}
  /// True once the deadline has passed (read at most every `every` calls; stays true).
  bool expired() {
    if (expired_) return true;
    if (!deadline_.bounded() || --countdown_ > 0) return false;
    countdown_ = every_;
    expired_ = deadline_.expired();
    return expired_;
  }

 private:
  Deadline deadline_;
  int every_;
  int countdown_ = 1;  // the first call reads the clock
  bool expired_ = false;
};

}  // namespace mortonplan

#pragma once
// The progress line of a long run on stderr: simulated time, particle-steps per second,
// ETA. On a terminal it rewrites one line; into a log it appends a line every so often.
#include <chrono>
#include <cstdint>
#include <string>

namespace wetbed::io {

class Progress {
 public:
  // A resumed run starts at start_time; steps_done then counts from there.
  Progress(std::string label, double end_time, std::size_t particles, bool quiet, double start_time = 0.0);
  // Call often; prints at most once a second (terminal) or every 10 s (log).
  void update(double time, std::int64_t steps_done, const std::string& extra);
  // Where this process's share of the time began, when it is known only later (a sweep
  // learns each resumed run's start as it starts it): the ETA counts from there.
  void set_start_time(double start_time) { start_time_ = start_time; }
  void finish();
  double elapsed() const;

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  double end_time_, start_time_;
  std::size_t particles_;
  bool quiet_, tty_;
  Clock::time_point start_, last_print_;
  bool printed_ = false;
};

std::string format_duration(double seconds);

// Seconds left when `wall` seconds took the run from start_time to `time` of end_time, at
// that rate; NaN before any progress.
double progress_eta(double wall, double time, double start_time, double end_time);

}  // namespace wetbed::io

#include "io/app/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace wetbed::io {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const auto total = static_cast<long long>(std::llround(s));
  return fmt::format("{}:{:02}:{:02}", total / 3600, (total / 60) % 60, total % 60);
}

double progress_eta(double wall, double time, double start_time, double end_time) {
  const double done = end_time > start_time ? (time - start_time) / (end_time - start_time) : 1.0;
  return done > 0 ? wall * (1.0 - done) / done : NAN;
}

Progress::Progress(std::string label, double end_time, std::size_t particles, bool quiet, double start_time)
    : label_(std::move(label)),
      end_time_(end_time),
      start_time_(start_time),
      particles_(particles),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(Clock::now()),
      last_print_(start_) {}

double Progress::elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Progress::update(double time, std::int64_t steps_done, const std::string& extra) {
  if (quiet_) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (tty_ ? 1.0 : 10.0)) return;
  last_print_ = now;
  const double wall = elapsed();
  const double rate =
      wall > 0 ? static_cast<double>(steps_done) * static_cast<double>(particles_) / wall : 0.0;
  const double fraction = end_time_ > 0 ? time / end_time_ : 1.0;
  const double eta = progress_eta(wall, time, start_time_, end_time_);
  const std::string line =
      fmt::format("[{}] t = {:.4f} / {:.4f} s ({:5.1f} %)  {:.3g} particle-steps/s  ETA {}  {}", label_, time,
                  end_time_, 100.0 * fraction, rate, format_duration(eta), extra);
  if (tty_) fmt::print(stderr, "\r{}\033[K", line);
  else fmt::print(stderr, "{}\n", line);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (printed_ && tty_) fmt::print(stderr, "\n");
}

}  // namespace wetbed::io

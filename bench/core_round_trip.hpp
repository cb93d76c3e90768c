#pragma once
// How far apart the machine's first two cores are: the time of one cache-line round trip
// between two threads pinned to the first two CPUs the process may use, each waiting for
// the other's store. A 2-thread step that shares one bed moves lines between the cores
// every pass, so its rate follows this figure where a 1-thread step and two beds side by
// side (BM_ProtocolTwin) do not: on a virtual machine whose two CPUs the host places
// sometimes on cores that share a cache and sometimes not, the 2-thread rates of one
// binary differ by up to 1.5 x between those phases (docs/performance.md, "The two
// phases of the 2-core machine"). The benchmarks that time a shared bed report it as the
// counter core_rtt_ns, measured after the timed loop, so that a 2-thread figure names its
// phase.
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include <benchmark/benchmark.h>

namespace wetbed::bench {

namespace detail {
inline bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}
}  // namespace detail

// Nanoseconds a round trip, the mean over `rounds`; NaN when the process may use fewer
// than two CPUs or a thread cannot be pinned. The calling thread's affinity is restored.
inline double core_round_trip_ns(int rounds = 20000) {
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return std::nan("");
  int cpu[2] = {-1, -1};
  for (int c = 0, found = 0; c < CPU_SETSIZE && found < 2; ++c)
    if (CPU_ISSET(c, &allowed)) cpu[found++] = c;
  if (cpu[1] < 0) return std::nan("");
  cpu_set_t own;
  if (pthread_getaffinity_np(pthread_self(), sizeof own, &own) != 0) return std::nan("");
  struct alignas(64) Line {
    std::atomic<int> turn{0};
  };
  Line line;
  std::atomic<bool> pinned{true};
  std::thread other([&] {
    if (!detail::pin_to(cpu[1])) pinned = false;
    for (int i = 0; i < rounds; ++i) {
      while (line.turn.load(std::memory_order_acquire) != 2 * i + 1) {
      }
      line.turn.store(2 * i + 2, std::memory_order_release);
    }
  });
  if (!detail::pin_to(cpu[0])) pinned = false;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < rounds; ++i) {
    line.turn.store(2 * i + 1, std::memory_order_release);
    while (line.turn.load(std::memory_order_acquire) != 2 * i + 2) {
    }
  }
  const auto stop = std::chrono::steady_clock::now();
  other.join();
  pthread_setaffinity_np(pthread_self(), sizeof own, &own);
  if (!pinned) return std::nan("");
  return std::chrono::duration<double, std::nano>(stop - start).count() / rounds;
}

// The counter core_rtt_ns (above), for a benchmark on more than one thread.
inline void core_round_trip_counter(benchmark::State& state, int threads) {
  if (threads < 2) return;
  const double ns = core_round_trip_ns();
  if (std::isfinite(ns)) state.counters["core_rtt_ns"] = ns;
}

}  // namespace wetbed::bench

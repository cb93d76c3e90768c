#pragma once
// Deterministic parallel passes. Work is cut into blocks of a fixed size that depends
// only on the problem size, never on the thread count; each block is processed serially
// and reductions combine per-block partials in block order. Hence every result is
// bitwise identical for any number of threads.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wetbed {

inline std::size_t block_count(std::size_t n, std::size_t block) { return (n + block - 1) / block; }

// body(b) for each b of [0, nb).
template <class F>
void for_each_index(std::size_t nb, F&& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) body(b);
  });
}

// f(begin, end, block_index) for each block of [0, n).
template <class F>
void for_each_block(std::size_t n, std::size_t block, F&& f) {
  for_each_index(block_count(n, block),
                 [&](std::size_t b) { f(b * block, std::min(n, (b + 1) * block), b); });
}

// The blocks of a loop run every step, cut into one run of consecutive blocks per thread
// (tbb::static_partitioner hands the t-th run to the same thread slot each time), so that
// each core finds most of the data it wrote in the last step in its own cache, as a rank
// of a domain decomposition does. A thread takes its own run's blocks from the front and,
// when they are done, the other runs' blocks from their back: a late or slowed thread
// costs no idle time. The cuts then move by one block per run toward the side that took
// the other's blocks. Only which thread runs a block depends on the timing, never what
// the block computes, so the results stay the same bits for any thread count.
class OwnedBlocks {
 public:
  template <class F>
  void run(std::size_t n, std::size_t block, F&& f) {
    run_blocks(block_count(n, block), [&](std::size_t b) { f(b * block, std::min(n, (b + 1) * block), b); });
  }

  // body(b) for each block b of [0, nb).
  template <class F>
  void run_blocks(std::size_t nb, F&& body) {
    const auto parts = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
    if (parts == 1 || nb < 2) {
      for (std::size_t b = 0; b < nb; ++b) body(b);
      return;
    }
    if (cut_.size() != parts + 1 || cut_.back() != nb) {
      cut_.assign(parts + 1, 0);
      for (std::size_t t = 0; t <= parts; ++t) cut_[t] = nb * t / parts;
    }
    if (claims_.size() != parts) claims_ = std::vector<Claims>(parts);
    for (Claims& c : claims_) c.taken.store(0, std::memory_order_relaxed);
    stolen_.assign(parts, 0);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, parts, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t t = r.begin(); t != r.end(); ++t) {
            for (std::size_t b; claim(t, true, b);) body(b);
            for (std::size_t o = 1; o < parts; ++o)
              for (std::size_t b; claim((t + o) % parts, false, b);) {
                body(b);
                ++stolen_[t];
              }
          }
        },
        tbb::static_partitioner());
    for (std::size_t t = 0; t + 1 < parts; ++t) {
      if (stolen_[t] > stolen_[t + 1] && cut_[t + 1] < cut_[t + 2]) ++cut_[t + 1];
      else if (stolen_[t] < stolen_[t + 1] && cut_[t + 1] > cut_[t]) --cut_[t + 1];
    }
  }

 private:
  // Blocks taken from run t: from the front (low 32 bits) and from the back (high 32).
  struct alignas(64) Claims {
    std::atomic<std::uint64_t> taken{0};
  };
  // The next block of run t from its front or back; false once the run is used up.
  bool claim(std::size_t t, bool front, std::size_t& b) {
    const std::uint64_t size = cut_[t + 1] - cut_[t];
    const std::uint64_t old =
        claims_[t].taken.fetch_add(front ? 1 : std::uint64_t{1} << 32, std::memory_order_relaxed);
    const std::uint64_t f = old & 0xffffffffu, k = old >> 32;
    if (f + k + 1 > size) return false;
    b = front ? cut_[t] + f : cut_[t + 1] - 1 - k;
    return true;
  }

  std::vector<std::size_t> cut_;
  std::vector<Claims> claims_;
  std::vector<std::size_t> stolen_;
};

// Sum per-block partials in block order.
template <class T>
T sum_in_order(const std::vector<T>& partials) {
  T total{};
  for (const T& p : partials) total += p;
  return total;
}

}  // namespace wetbed

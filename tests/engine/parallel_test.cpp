// engine/parallel.hpp: OwnedBlocks hands every block of a loop to exactly one thread in
// every run, whatever the thread count, the timing, or the cuts it has learnt.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "engine/parallel.hpp"

namespace wetbed {
namespace {

// Runs a loop of n items in blocks of `block` `runs` times and counts the calls of each
// block; a call must get the block's own [begin, end). slow_blocks of the lowest blocks
// take 20 us more, so that the thread owning them falls behind and the other one takes
// blocks from their back (and the cuts move).
std::vector<int> calls_per_block(int threads, std::size_t n, std::size_t block, int runs,
                                 std::size_t slow_blocks) {
  tbb::task_arena arena(threads);
  OwnedBlocks owned;
  std::vector<std::atomic<int>> calls(block_count(n, block));
  std::atomic<int> wrong{0};
  arena.execute([&] {
    for (int r = 0; r < runs; ++r)
      owned.run(n, block, [&](std::size_t begin, std::size_t end, std::size_t b) {
        if (begin != b * block || end != std::min(n, (b + 1) * block) || begin >= end) ++wrong;
        if (b < slow_blocks) {
          const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(20);
          while (std::chrono::steady_clock::now() < until) {
          }
        }
        calls[b].fetch_add(1, std::memory_order_relaxed);
      });
  });
  EXPECT_EQ(wrong.load(), 0) << threads << " threads, n = " << n;
  std::vector<int> out;
  for (auto& c : calls) out.push_back(c.load());
  return out;
}

TEST(OwnedBlocks, EveryBlockRunsOnceInEveryRun) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  // 1 thread (the serial path), 2 (the machine's), 3 (cuts not at halves), 8 (more threads
  // than cores, and than blocks for the short loops); loops of no block, one block, fewer
  // blocks than threads, a partial last block, and many blocks.
  for (const int threads : {1, 2, 3, 8}) {
    for (const std::size_t n :
         {std::size_t{0}, std::size_t{7}, std::size_t{5 * 64}, std::size_t{100 * 64 + 13}}) {
      for (const std::size_t slow : {std::size_t{0}, std::size_t{40}}) {
        const int runs = 60;
        const std::vector<int> calls = calls_per_block(threads, n, 64, runs, slow);
        ASSERT_EQ(calls.size(), block_count(n, 64));
        for (std::size_t b = 0; b < calls.size(); ++b)
          ASSERT_EQ(calls[b], runs) << threads << " threads, n = " << n << ", slow " << slow << ", block "
                                    << b;
      }
    }
  }
}

// The loop's size may change between runs (a rebuilt pair list): the cuts start afresh.
TEST(OwnedBlocks, ALoopThatChangesSizeStillRunsEveryBlockOnce) {
  tbb::task_arena arena(2);
  OwnedBlocks owned;
  arena.execute([&] {
    for (const std::size_t n :
         {std::size_t{1000}, std::size_t{37}, std::size_t{5000}, std::size_t{64}, std::size_t{3}}) {
      std::vector<std::atomic<int>> calls(block_count(n, 16));
      for (int r = 0; r < 10; ++r)
        owned.run(n, 16, [&](std::size_t, std::size_t, std::size_t b) { calls[b].fetch_add(1); });
      for (std::size_t b = 0; b < calls.size(); ++b)
        ASSERT_EQ(calls[b].load(), 10) << "n = " << n << ", block " << b;
    }
  });
}

}  // namespace
}  // namespace wetbed

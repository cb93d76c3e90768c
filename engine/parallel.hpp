#pragma once
// Deterministic parallel passes. Work is cut into blocks of a fixed size that depends
// only on the problem size, never on the thread count; each block is processed serially
// and reductions combine per-block partials in block order. Hence every result is
// bitwise identical for any number of threads.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace wetbed {

inline std::size_t block_count(std::size_t n, std::size_t block) {
  return (n + block - 1) / block;
}

// f(begin, end, block_index) for each block of [0, n).
template <class F>
void for_each_block(std::size_t n, std::size_t block, F&& f) {
  const std::size_t nb = block_count(n, block);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t b = r.begin(); b != r.end(); ++b)
                        f(b * block, std::min(n, (b + 1) * block), b);
                    });
}

// Sum per-block partials in block order.
template <class T>
T sum_in_order(const std::vector<T>& partials) {
  T total{};
  for (const T& p : partials) total += p;
  return total;
}

}  // namespace wetbed

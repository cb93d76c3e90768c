#include "engine/dem/pair_table.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "engine/parallel.hpp"

namespace wetbed {

void PairTable::resize(std::size_t n) {
  spring_x.resize(n);
  spring_y.resize(n);
  spring_z.resize(n);
  flags.resize(n);
}

// The buffer is the pair forces' storage, used as bytes (memcpy in and out) while no
// pair force lives in it.
std::size_t PairCarry::collect(const PairTable& table, const PairList& pairs,
                               std::span<const std::int32_t> id, std::span<PairForce> buffer) {
  static_assert(sizeof(Live) + sizeof(Record) <= sizeof(PairForce));  // see sort()
  if (pairs.size() != table.size() || buffer.size() < table.size())
    throw std::logic_error("PairCarry::collect: the table, pair list and buffer differ in size");
  bytes_ = reinterpret_cast<std::byte*>(buffer.data());
  capacity_ = buffer.size() * sizeof(PairForce);
  live_ = 0;
  for (std::size_t k = 0; k < table.size(); ++k) live_ += table.flags[k] != 0;
  // Live entry q at the end: its bytes start at capacity - (live - q) * sizeof(Live).
  std::byte* tail = bytes_ + capacity_ - live_ * sizeof(Live);
  std::size_t q = 0;
  pairs.for_each([&](std::size_t k, std::int32_t i, std::int32_t j) {
    if (table.flags[k] == 0) return;
    const Live e{id[i], id[j], static_cast<std::int32_t>(k), 0};
    std::memcpy(tail + q++ * sizeof(Live), &e, sizeof(Live));
  });
  return live_;
}

void PairCarry::sort(std::span<const std::int32_t> place_of, std::size_t new_pairs) {
  const std::byte* tail = bytes_ + capacity_ - live_ * sizeof(Live);
  auto live = [&](std::size_t q) {
    Live e;
    std::memcpy(&e, tail + q * sizeof(Live), sizeof(Live));
    return e;
  };
  // Counting sort by the lower place: group_[p] first counts, then ends, then (each
  // record placed at --group_[p]) starts.
  group_.assign(place_of.size() + 1, 0);
  for (std::size_t q = 0; q < live_; ++q) {
    const Live e = live(q);
    ++group_[std::min(place_of[e.id_a], place_of[e.id_b])];
  }
  std::int32_t end = 0;
  for (std::int32_t& g : group_) g = end += g;
  // Record r ends at (r + 1) * 8 <= live * 8 <= capacity - live * 16 (as live <= table
  // entries <= buffer entries of 24 bytes): writes never reach the ids still to be read.
  for (std::size_t q = 0; q < live_; ++q) {
    const Live e = live(q);
    const std::int32_t pa = place_of[e.id_a], pb = place_of[e.id_b];
    const Record r{pa < pb ? e.id_b : e.id_a, e.entry};
    const std::int32_t at = --group_[std::min(pa, pb)];
    std::memcpy(bytes_ + static_cast<std::size_t>(at) * sizeof(Record), &r, sizeof(Record));
  }
  from_.resize(new_pairs);
}

bool PairCarry::find(std::int32_t i, std::int32_t j, std::int32_t id_i, std::int32_t id_j, std::size_t k) {
  const std::int32_t g = std::min(i, j), other = i < j ? id_j : id_i;
  for (std::int32_t at = group_[g]; at < group_[g + 1]; ++at) {
    Record r;
    std::memcpy(&r, bytes_ + static_cast<std::size_t>(at) * sizeof(Record), sizeof(Record));
    if (r.other_id != other) continue;
    from_[k] = r.entry;
    return true;
  }
  from_[k] = -1;
  return false;
}

namespace {

// column := spare with entry k = column[from[k]] (or zero), then the two swap. Without a
// branch: in a packed bed live and dead pairs alternate unpredictably, and a branch per
// entry cost more than the loads.
template <class T, class A>
void gather_column(std::vector<T, A>& column, std::vector<T, A>& spare,
                   const AlignedVector<std::int32_t>& from) {
  using Bits = std::conditional_t<sizeof(T) == 8, std::uint64_t, std::uint8_t>;
  static_assert(sizeof(Bits) == sizeof(T));
  spare.resize(from.size());
  if (column.empty()) {  // nothing was live: every entry zero
    std::fill(spare.begin(), spare.end(), T{});
  } else {
    const T* const old = column.data();
    T* const out = spare.data();
    const std::int32_t* const f = from.data();
    constexpr std::size_t block = 1 << 14;
    for_each_block(from.size(), block, [=](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t k = begin; k < end; ++k) {
        const std::int32_t e = f[k];
        const auto keep = static_cast<Bits>(Bits{0} - static_cast<Bits>(e >= 0));  // all ones or 0
        const Bits v = std::bit_cast<Bits>(old[e & ~(e >> 31)]);                   // old[max(e, 0)]
        out[k] = std::bit_cast<T>(static_cast<Bits>(v & keep));
      }
    });
  }
  column.swap(spare);
}

}  // namespace

void PairCarry::carry(PairTable& table) {
  gather_column(table.spring_x, spare_, from_);
  gather_column(table.spring_y, spare_, from_);
  gather_column(table.spring_z, spare_, from_);
  gather_column(table.flags, spare_flags_, from_);
}

}  // namespace wetbed

#include "engine/pair_table.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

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
  static_assert(sizeof(Live) + sizeof(Record) <= sizeof(PairForce));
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

void PairCarry::sort(const PairTable& old_table, std::span<const std::int32_t> place_of) {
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
  // Record r ends at (r + 1) * sizeof(Record) <= live * 32 <= capacity - live * 16 (as
  // live <= table entries <= buffer entries of 48 bytes): writes never reach the ids.
  for (std::size_t q = 0; q < live_; ++q) {
    const Live e = live(q);
    const std::int32_t pa = place_of[e.id_a], pb = place_of[e.id_b];
    const auto k = static_cast<std::size_t>(e.entry);
    const Record r{old_table.spring_x[k], old_table.spring_y[k], old_table.spring_z[k],
                   pa < pb ? e.id_b : e.id_a, old_table.flags[k]};
    const std::int32_t at = --group_[std::min(pa, pb)];
    std::memcpy(bytes_ + static_cast<std::size_t>(at) * sizeof(Record), &r, sizeof(Record));
  }
}

bool PairCarry::carry(std::int32_t i, std::int32_t j, std::int32_t id_i, std::int32_t id_j,
                      PairTable& table, std::size_t k) const {
  const std::int32_t g = std::min(i, j), other = i < j ? id_j : id_i;
  for (std::int32_t at = group_[g]; at < group_[g + 1]; ++at) {
    Record r;
    std::memcpy(&r, bytes_ + static_cast<std::size_t>(at) * sizeof(Record), sizeof(Record));
    if (r.other_id != other) continue;
    table.spring_x[k] = r.spring_x;
    table.spring_y[k] = r.spring_y;
    table.spring_z[k] = r.spring_z;
    table.flags[k] = static_cast<std::uint8_t>(r.flags);
    return true;
  }
  table.spring_x[k] = table.spring_y[k] = table.spring_z[k] = 0.0;
  table.flags[k] = 0;
  return false;
}

}  // namespace wetbed

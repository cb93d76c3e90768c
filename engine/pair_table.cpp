#include "engine/pair_table.hpp"

#include <cassert>
#include <stdexcept>

namespace wetbed {

namespace {
std::size_t next_pow2(std::size_t n) {
  std::size_t c = 16;
  while (c < n) c <<= 1;
  return c;
}
}  // namespace

void PairTable::clear() {
  keys_.clear();
  spring_x.clear();
  spring_y.clear();
  spring_z.clear();
  flags.clear();
  std::fill(index_.begin(), index_.end(), empty_bucket);
  erased_ = 0;
  tombstones_ = 0;
  indexed_ = true;
}

void PairTable::reserve(std::size_t n) {
  keys_.reserve(n);
  spring_x.reserve(n);
  spring_y.reserve(n);
  spring_z.reserve(n);
  flags.reserve(n);
}

void PairTable::push_slot(Key k) {
  keys_.push_back(k);
  spring_x.push_back(0.0);
  spring_y.push_back(0.0);
  spring_z.push_back(0.0);
  flags.push_back(0);
}

void PairTable::resize_unindexed(std::size_t n) {
  indexed_ = false;
  erased_ = 0;
  keys_.resize(n);
  spring_x.resize(n);
  spring_y.resize(n);
  spring_z.resize(n);
  flags.resize(n);
}

void PairTable::rebuild_index(std::size_t min_capacity) {
  index_.assign(next_pow2(2 * min_capacity), empty_bucket);
  tombstones_ = 0;
  const std::size_t mask = index_.size() - 1;
  for (std::size_t s = 0; s < keys_.size(); ++s) {
    if (keys_[s] == erased_key) continue;
    std::size_t b = hash(keys_[s]) & mask;
    while (index_[b] != empty_bucket) b = (b + 1) & mask;
    index_[b] = static_cast<std::int32_t>(s);
  }
  indexed_ = true;
}

std::int32_t PairTable::find(Key k) const {
  assert(indexed_);
  if (index_.empty()) return npos;
  const std::size_t mask = index_.size() - 1;
  for (std::size_t b = hash(k) & mask;; b = (b + 1) & mask) {
    const std::int32_t s = index_[b];
    if (s == empty_bucket) return npos;
    if (s >= 0 && keys_[s] == k) return s;
  }
}

std::int32_t PairTable::insert(Key k) {
  if (k == erased_key) throw std::invalid_argument("PairTable: reserved key");
  if (!indexed_) rebuild_index(keys_.size());
  if (const std::int32_t s = find(k); s != npos) return s;
  // Keep the load (slots plus tombstones) at or below one half.
  if (2 * (keys_.size() - erased_ + tombstones_ + 1) > index_.size())
    rebuild_index(keys_.size() - erased_ + 1);
  const std::size_t mask = index_.size() - 1;
  std::size_t b = hash(k) & mask;
  while (index_[b] >= 0) b = (b + 1) & mask;
  if (index_[b] == tombstone) --tombstones_;
  push_slot(k);
  index_[b] = static_cast<std::int32_t>(keys_.size() - 1);
  return index_[b];
}

bool PairTable::erase(Key k) {
  if (!indexed_) rebuild_index(keys_.size());
  if (index_.empty()) return false;
  const std::size_t mask = index_.size() - 1;
  for (std::size_t b = hash(k) & mask;; b = (b + 1) & mask) {
    const std::int32_t s = index_[b];
    if (s == empty_bucket) return false;
    if (s >= 0 && keys_[s] == k) {
      index_[b] = tombstone;
      ++tombstones_;
      keys_[s] = erased_key;
      flags[s] = 0;
      ++erased_;
      return true;
    }
  }
}

void PairTable::compact(bool live_only) {
  std::size_t out = 0;
  for (std::size_t s = 0; s < keys_.size(); ++s) {
    if (keys_[s] == erased_key) continue;
    if (live_only && flags[s] == 0) continue;
    keys_[out] = keys_[s];
    spring_x[out] = spring_x[s];
    spring_y[out] = spring_y[s];
    spring_z[out] = spring_z[s];
    flags[out] = flags[s];
    ++out;
  }
  keys_.resize(out);
  spring_x.resize(out);
  spring_y.resize(out);
  spring_z.resize(out);
  flags.resize(out);
  erased_ = 0;
  rebuild_index(out);
}

}  // namespace wetbed

#pragma once
// Per-pair state that outlives a time step (the tangential spring, whether the pair
// touches, whether a liquid bridge joins it), keyed by the pair of stable particle ids.
//
// Storage is dense: slot s holds the state of one pair, in the order the pairs were
// appended, so the per-step passes walk it sequentially through the slot index kept in
// the pair list. An open-addressing hash index (power-of-two capacity, linear probing)
// maps a key to its slot; it is consulted only when the pair list is rebuilt.
//
// At each rebuild the table is compacted to the live pairs (touching or bridged), the
// new pair list appends one slot per listed pair, and live state is carried over by key,
// so history survives both the rebuild and any reordering of the particles. The spring is
// kept from the side of the pair's lower id (the pair pass negates it when the higher id is
// the list's first member), so a reorder that swaps the members does not flip it.
#include <cstdint>
#include <vector>

#include "engine/aligned.hpp"

namespace wetbed {

namespace pair_flag {
inline constexpr std::uint8_t contact = 1;  // the pair overlaps
inline constexpr std::uint8_t bridge = 2;   // a liquid bridge joins the pair
}  // namespace pair_flag

class PairTable {
 public:
  using Key = std::uint64_t;
  static constexpr std::int32_t npos = -1;

  static Key key(std::int32_t id_a, std::int32_t id_b) {
    const auto lo = static_cast<std::uint32_t>(id_a < id_b ? id_a : id_b);
    const auto hi = static_cast<std::uint32_t>(id_a < id_b ? id_b : id_a);
    return (static_cast<Key>(lo) << 32) | hi;
  }

  // Spring history and flags per slot (structure of arrays).
  AlignedVector<double> spring_x, spring_y, spring_z;
  AlignedVector<std::uint8_t> flags;

  std::size_t slots() const { return keys_.size(); }  // dense entries, erased included
  std::size_t size() const { return keys_.size() - erased_; }  // entries not erased
  std::size_t index_capacity() const { return index_.size(); }
  Key key_of(std::int32_t slot) const { return keys_[slot]; }
  bool erased(std::int32_t slot) const { return keys_[slot] == erased_key; }
  // Bytes held by the table's arrays (capacity).
  std::size_t memory_bytes() const {
    return (spring_x.capacity() + spring_y.capacity() + spring_z.capacity()) * sizeof(double) +
           flags.capacity() + keys_.capacity() * sizeof(Key) + index_.capacity() * sizeof(std::int32_t);
  }

  // Empty the table, keeping allocated memory.
  void clear();

  // Find-or-insert; returns the key's slot. New slots start with zero state.
  std::int32_t insert(Key k);
  // Slot of key k, or npos.
  std::int32_t find(Key k) const;
  // Remove key k (its slot becomes a hole until compact()). False if absent.
  bool erase(Key k);

  void reserve(std::size_t n);
  // Bulk path for a rebuild: n unindexed slots whose keys and state the caller then sets
  // (each slot from one thread) with set_unindexed(). Contents are unspecified until set;
  // the table is unindexed until the next compact(), and find/insert/erase must not be
  // used meanwhile.
  void resize_unindexed(std::size_t n);
  // Slot s gets key k and the state of `from_slot` of `other`, or zero state when
  // from_slot is npos.
  void set_unindexed(std::int32_t s, Key k, const PairTable& other, std::int32_t from_slot) {
    keys_[s] = k;
    if (from_slot == npos) {
      spring_x[s] = spring_y[s] = spring_z[s] = 0.0;
      flags[s] = 0;
    } else {
      copy_state(s, other, from_slot);
    }
  }

  // Drop erased slots and, if live_only, slots whose flags are zero; renumber the rest
  // densely (order kept) and rebuild the hash index over them.
  void compact(bool live_only);

  // Copy the state of `from_slot` of `other` into `slot`.
  void copy_state(std::int32_t slot, const PairTable& other, std::int32_t from_slot) {
    spring_x[slot] = other.spring_x[from_slot];
    spring_y[slot] = other.spring_y[from_slot];
    spring_z[slot] = other.spring_z[from_slot];
    flags[slot] = other.flags[from_slot];
  }

 private:
  static constexpr Key erased_key = ~Key{0};
  static constexpr std::int32_t empty_bucket = -1;
  static constexpr std::int32_t tombstone = -2;

  static std::uint64_t hash(Key k) {
    // A 64-bit finaliser (multiply-xorshift); ids are small and dense, so mix them well.
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    k *= 0xc4ceb9fe1a85ec53ULL;
    k ^= k >> 33;
    return k;
  }
  void rebuild_index(std::size_t min_capacity);
  void push_slot(Key k);

  std::vector<Key> keys_;
  std::vector<std::int32_t> index_;  // bucket -> slot, or empty/tombstone
  std::size_t erased_ = 0;
  std::size_t tombstones_ = 0;
  bool indexed_ = true;
};

}  // namespace wetbed

#pragma once
// Per-pair state that outlives a time step (the tangential spring, whether the pair
// touches, whether a liquid bridge joins it): one entry per listed pair, entry k for pair
// k of the pair list, so the per-step passes walk it in step with the list.
//
// At each rebuild the live entries (touching or bridged) are carried over to the new list
// by the pair's stable ids (PairCarry), so history survives both the rebuild and any
// reordering of the particles. The spring is kept from the side of the pair's lower id
// (the pair pass negates it when the higher id is the list's first member), so a reorder
// that swaps the members does not flip it.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/aligned.hpp"
#include "engine/dem/pair_list.hpp"

namespace wetbed {

namespace pair_flag {
inline constexpr std::uint8_t contact = 1;  // the pair overlaps
inline constexpr std::uint8_t bridge = 2;   // a liquid bridge joins the pair
}  // namespace pair_flag

struct PairTable {
  using Key = std::uint64_t;
  // The order-free name of the pair of stable ids a and b: lower id in the high word.
  static Key key(std::int32_t id_a, std::int32_t id_b) {
    const auto lo = static_cast<std::uint32_t>(id_a < id_b ? id_a : id_b);
    const auto hi = static_cast<std::uint32_t>(id_a < id_b ? id_b : id_a);
    return (static_cast<Key>(lo) << 32) | hi;
  }

  // Spring history and flags per listed pair (structure of arrays).
  AlignedVector<double> spring_x, spring_y, spring_z;
  AlignedVector<std::uint8_t> flags;

  std::size_t size() const { return flags.size(); }
  // Entries keep their values up to the old size; new ones are unspecified.
  void resize(std::size_t n);
  std::size_t memory_bytes() const {
    return (spring_x.capacity() + spring_y.capacity() + spring_z.capacity()) * sizeof(double) +
           flags.capacity();
  }
};

// Carries live pair state across a rebuild with neither a hash nor a second table. The
// pair-force array is dead from the start of a rebuild until the next pair pass writes
// it, and has an entry (24 bytes) per old pair: it holds the live entries' names meanwhile.
//   1. collect(), while the old list still names the particles by their places: the live
//      entries' pairs of ids and old entries, packed at the end of the buffer.
//   2. sort(), after any reordering and the new list's build: the live entries sorted into
//      groups by the lower of their particles' places now (a counting sort into the front
//      of the buffer, which cannot reach the packed ids).
//   3. find(), once per new pair and from any thread: the group of the pair's lower place
//      is searched for the other particle's id, and the new pair notes the old entry.
//   4. carry(): every column of the table gathered from the old entries (or zero state)
//      into a spare column, which then swaps with it. The old table stays whole until
//      then, so the state itself never needs a copy in the buffer.
// The new list runs in place order, so the searches stream through the groups.
class PairCarry {
 public:
  // Step 1. Entry k of `table` is pair k of `pairs`, whose particles `id` names; `buffer`
  // has at least table.size() entries. Returns the number of live entries.
  std::size_t collect(const PairTable& table, const PairList& pairs, std::span<const std::int32_t> id,
                      std::span<PairForce> buffer);
  // Step 2. `place_of` maps an id to its place now (ids 0..place_of.size()-1); the new
  // list has `new_pairs` pairs.
  void sort(std::span<const std::int32_t> place_of, std::size_t new_pairs);
  // Step 3. New pair k joins the particles at places i and j (ids id_i, id_j). True when
  // it was a live entry of the old table.
  bool find(std::int32_t i, std::int32_t j, std::int32_t id_i, std::int32_t id_j, std::size_t k);
  // Step 4. `table`, the one collect() read and unchanged since, becomes the new list's:
  // entry k the old state of new pair k, or zero state when it was not live.
  void carry(PairTable& table);
  std::size_t memory_bytes() const {
    return group_.capacity() * sizeof(std::int32_t) + from_.capacity() * sizeof(std::int32_t) +
           spare_.capacity() * sizeof(double) + spare_flags_.capacity();
  }

 private:
  struct Live {  // step 1: a live entry's ids and its index in the old table
    std::int32_t id_a, id_b, entry, unused;
  };
  struct Record {           // step 2: a live entry in the group of one particle
    std::int32_t other_id;  // the pair's other particle
    std::int32_t entry;     // its index in the old table
  };
  std::byte* bytes_ = nullptr;  // the buffer
  std::size_t capacity_ = 0;    // its size, bytes
  std::size_t live_ = 0;
  std::vector<std::int32_t> group_;   // place p's records: [group_[p], group_[p + 1])
  AlignedVector<std::int32_t> from_;  // new pair k's old entry, or -1
  AlignedVector<double> spare_;       // step 4's spare columns
  AlignedVector<std::uint8_t> spare_flags_;
};

}  // namespace wetbed

#include "engine/state/particle_store.hpp"

#include <cassert>
#include <type_traits>

namespace wetbed {

void ParticleStore::resize(std::size_t n) {
  for_each_array([n](auto& a) { a.assign(n, {}); });
  index_of_id_.assign(n, -1);
  ++generation_;
}

void ParticleStore::rebuild_id_index() {
  index_of_id_.assign(size(), -1);
  for (std::size_t i = 0; i < size(); ++i) index_of_id_[id[i]] = static_cast<std::int32_t>(i);
}

void ParticleStore::reorder(std::span<const std::int32_t> order) {
  assert(order.size() == size());
  const std::size_t n = size();
  for_each_array([&](auto& a) {
    using Array = std::remove_reference_t<decltype(a)>;
    Array& scratch = [&]() -> Array& {
      if constexpr (std::is_same_v<Array, Reals>) return scratch_real_;
      else return scratch_int_;
    }();
    scratch.resize(n);
    for (std::size_t k = 0; k < n; ++k) scratch[k] = a[order[k]];
    a.swap(scratch);
  });
  rebuild_id_index();
  ++generation_;
}

}  // namespace wetbed

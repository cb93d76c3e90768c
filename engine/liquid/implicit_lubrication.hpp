#pragma once
// Implicit lubrication (MODEL.md 2, liquid.lubrication = "implicit"): the pair pass leaves
// each bridge's viscous coefficients here instead of applying the viscous force, and the
// step relaxes every bridge's relative velocity by them, v' = v / (1 + c h / m_eff), in
// half-steps before and after the force passes. Stable at any step, and every update only
// takes energy out.
#include <cstdint>

#include "engine/aligned.hpp"
#include "engine/dem/pair_list.hpp"
#include "engine/liquid/bridge_model.hpp"
#include "engine/state/particle_store.hpp"

namespace wetbed {

class ImplicitLubrication {
 public:
  // Before a pair pass over `pairs` listed pairs: every coefficient 0 (no bridge).
  void clear(std::size_t pairs) {
    c_n_.assign(pairs, 0.0);
    c_t_.assign(pairs, 0.0);
  }
  // Pair k's bridge, from the pair pass.
  void set(std::size_t k, double c_n, double c_t) {
    c_n_[k] = c_n;
    c_t_[k] = c_t;
  }
  // Every bridge's viscous impulse over h: the pairs in list order, then the wall bridges
  // in particle order, one after another (each sees the velocities its predecessors left:
  // the same result for any thread count). Adds the energy taken out to work().
  void relax(double h, ParticleStore& p, const PairList& pairs, const BridgeConstants& bc, const Vec3& box,
             bool rotation);

  double work() const { return work_; }  // J since t = 0
  // The state a checkpoint holds.
  AlignedVector<double>& normal() { return c_n_; }
  AlignedVector<double>& tangential() { return c_t_; }
  const AlignedVector<double>& normal() const { return c_n_; }
  const AlignedVector<double>& tangential() const { return c_t_; }
  double& mutable_work() { return work_; }

 private:
  AlignedVector<double> c_n_, c_t_;  // per listed pair, N s/m (0: no bridge)
  double work_ = 0.0;
};

}  // namespace wetbed

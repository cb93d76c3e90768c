#pragma once
// The liquid bridges of equal spheres at gaps below H_min, as vector code over a chunk of
// the contact lanes (engine/dem/contact_lanes.hpp). Such a bridge sees the force laws at
// H_min (BridgeConstants::pair_at_h_min), the same for every pair, so what is left is a
// few products a lane; in a wet bed they are most bridges (every pair in contact, and the
// pairs that cohesion holds within H_min). Every lane is evaluated, bridged or not: the
// pair pass's epilogue takes a lane's result only for a bridged pair of equal spheres at
// h <= H_min, where bridge_force() would take the same precomputed laws. The operations
// are bridge_force()'s and the wet epilogue's in their order (Eigen's 3-vector sums run
// left to right), so the results are the same bits (tests
// Determinism.VectorPairPassGivesTheScalarLawsBitsWet, scripts/same_bits.py).
#include <cstddef>

#include "engine/dem/contact_lanes.hpp"
#include "engine/liquid/bridge_model.hpp"

namespace wetbed {

struct BridgeLanes {
  static constexpr std::size_t C = ContactLanes::C;
  // Lane c's pair force with its bridge (PairForce's six components), and the bridge's
  // work terms for BridgeTally::add_work (dt times the powers).
  alignas(64) double fx[C], fy[C], fz[C], tx[C], ty[C], tz[C];
  alignas(64) double capillary_work[C], viscous_work[C];
};

// Viscous = false: implicit lubrication takes the viscous part (the capillary force only).
template <bool Viscous>
inline void bridge_lanes_at_h_min(const BridgeConstants::AtHmin& at, double dt, const ContactLanes& L,
                                  BridgeLanes& B) {
  constexpr std::size_t C = ContactLanes::C;
  const double f_cap = at.f_cap, c_n = at.c_n, c_t = at.c_t, minus_c_t = -at.c_t;
  for (std::size_t c = 0; c < C; ++c) {
    const double v_rn = L.v_rn[c], vt_x = L.vt_x[c], vt_y = L.vt_y[c], vt_z = L.vt_z[c];
    const double nx = L.nx[c], ny = L.ny[c], nz = L.nz[c];
    double bridge_n = f_cap, bt_x = 0.0, bt_y = 0.0, bt_z = 0.0, viscous_power = 0.0;
    if constexpr (Viscous) {
      bridge_n = f_cap + c_n * v_rn;
      bt_x = minus_c_t * vt_x;
      bt_y = minus_c_t * vt_y;
      bt_z = minus_c_t * vt_z;
      viscous_power = c_n * v_rn * v_rn + c_t * (vt_x * vt_x + vt_y * vt_y + vt_z * vt_z);
    }
    const double f_n = L.f_n[c] + bridge_n;
    const double ft_x = L.ft_x[c] + bt_x, ft_y = L.ft_y[c] + bt_y, ft_z = L.ft_z[c] + bt_z;
    B.fx[c] = -f_n * nx + ft_x;
    B.fy[c] = -f_n * ny + ft_y;
    B.fz[c] = -f_n * nz + ft_z;
    B.tx[c] = ny * ft_z - nz * ft_y;
    B.ty[c] = nz * ft_x - nx * ft_z;
    B.tz[c] = nx * ft_y - ny * ft_x;
    B.capillary_work[c] = dt * (f_cap * v_rn);
    B.viscous_work[c] = dt * viscous_power;
  }
}

}  // namespace wetbed

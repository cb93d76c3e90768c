#pragma once
// The liquid bridges of one chunk of contact lanes (engine/dem/contact_lanes.hpp) as vector
// code, for equal spheres: whether each lane's pair is bridged after this step, its bridge
// force, and the pair's whole force and torque. Most bridges of a bed join touching pairs,
// whose gap is below H_min: their laws are the scene's constants at H_min
// (BridgeConstants::AtHmin), evaluated lane by lane without a branch. The few bridges
// beyond H_min (across an open gap, up to the rupture distance) take the scalar laws,
// bridge_force(), one by one.
//
// These are LiquidBridges::pair_exists' and pair_force's IEEE operations in their order
// (and the vector pair pass's epilogue's after them), so the results are the scalar pass's
// bits: tests Determinism.VectorPairPassGivesTheScalarLawsBitsWet. The tallies, which are
// sums in pair order, are left to the caller's per-lane epilogue.
#include <cstddef>
#include <cstdint>

#include "engine/dem/contact_lanes.hpp"
#include "engine/dem/pair_table.hpp"
#include "engine/dispatch.hpp"
#include "engine/liquid/bridge_law.hpp"

namespace wetbed {

struct BridgeLanes {
  static constexpr std::size_t C = ContactLanes::C;
  // Whether the pair had a bridge before this step and has one after it (1 or 0).
  alignas(64) std::int64_t before[C], now[C];
  // The bridge's force: its normal scalar and tangential force (zero beyond the reach of a
  // bridge), and the power its capillary and viscous parts take (BridgeForce's).
  alignas(64) double f_n[C], ft_x[C], ft_y[C], ft_z[C], capillary_power[C], viscous_power[C];
  // The viscous coefficients (set for implicit lubrication only).
  alignas(64) double c_n[C], c_t[C];
  // The pair's force and torque (PairForce's): the contact's plus the bridge's where
  // bridged, the contact's alone elsewhere.
  alignas(64) double fx[C], fy[C], fz[C], tx[C], ty[C], tz[C];
};

// Whether bridge_lanes applies: a wet scene of equal spheres (uniform_radius > 0 and the
// bridge constants made for that radius).
inline bool bridge_lanes_apply(const LiquidBridges& b, double uniform_radius) {
  return uniform_radius > 0.0 && uniform_radius == b.c.uniform_radius;
}

namespace detail {

template <bool Implicit, bool ContactFormation>
inline void bridge_lanes(const LiquidBridges& b, const ContactLanes& L, std::size_t n,
                         const std::uint8_t* flags, BridgeLanes& B) {
  constexpr std::size_t C = ContactLanes::C;
  const BridgeConstants& c = b.c;
  const BridgeConstants::AtHmin& at = c.pair_at_h_min;
  for (std::size_t l = 0; l < n; ++l) B.before[l] = (flags[L.k[l]] & pair_flag::bridge) != 0 ? 1 : 0;
  for (std::size_t l = n; l < C; ++l) B.before[l] = 0;
  const double h_cr = c.uniform_h_cr, h_min = c.h_min;
  const double f_cap = at.f_cap, c_n = at.c_n, c_t = at.c_t;
  // Every lane as if at H_min (the scalar laws' shortcut there: the same values); `beyond`
  // marks the bridged lanes that are not.
  alignas(64) std::int64_t beyond[C];
  for (std::size_t l = 0; l < C; ++l) {
    const double h = L.gap[l];
    const bool before = B.before[l] != 0;
    const bool now = BridgeConstants::exists_rule<ContactFormation>(h, h_cr, before);
    B.now[l] = now ? 1 : 0;
    beyond[l] = now & !(h <= h_min) ? 1 : 0;
    const double v_rn = L.v_rn[l];
    const double vt_x = L.vt_x[l], vt_y = L.vt_y[l], vt_z = L.vt_z[l];
    B.capillary_power[l] = f_cap * v_rn;
    if constexpr (Implicit) {
      // The capillary force only; the tangential force stays +0 (BridgeForce's), and the
      // viscous coefficients go to the implicit update.
      B.c_n[l] = c_n;
      B.c_t[l] = c_t;
      B.f_n[l] = f_cap;
      B.ft_x[l] = B.ft_y[l] = B.ft_z[l] = 0.0;
      B.viscous_power[l] = 0.0;
    } else {
      B.f_n[l] = f_cap + c_n * v_rn;
      B.ft_x[l] = -c_t * vt_x;
      B.ft_y[l] = -c_t * vt_y;
      B.ft_z[l] = -c_t * vt_z;
      const double vt2 = vt_x * vt_x + vt_y * vt_y + vt_z * vt_z;  // squaredNorm's order
      B.viscous_power[l] = c_n * v_rn * v_rn + c_t * vt2;
    }
  }
  alignas(64) std::int32_t beyond_lane[C];
  const std::size_t n_beyond = flagged_lanes<C>(beyond, beyond_lane);
  for (std::size_t q = 0; q < n_beyond; ++q) {
    const auto l = static_cast<std::size_t>(beyond_lane[q]);
    const Vec3 v_rt(L.vt_x[l], L.vt_y[l], L.vt_z[l]);
    const BridgeForce bf =
        bridge_force<false, !Implicit>(c, L.gap[l], at.r_b, at.r_lub, at.volume, L.v_rn[l], v_rt);
    B.f_n[l] = bf.f_n;
    B.ft_x[l] = bf.f_t.x();
    B.ft_y[l] = bf.f_t.y();
    B.ft_z[l] = bf.f_t.z();
    B.capillary_power[l] = bf.capillary_power;
    B.viscous_power[l] = bf.viscous_power;
    B.c_n[l] = bf.c_n;
    B.c_t[l] = bf.c_t;
  }
  // The pair's force: the contact's normal and tangential force plus the bridge's (the
  // epilogue's -f_n n + f_t and n x f_t).
  for (std::size_t l = 0; l < C; ++l) {
    const bool now = B.now[l] != 0;
    const double nx = L.nx[l], ny = L.ny[l], nz = L.nz[l];
    const double f_n = L.f_n[l] + B.f_n[l];
    const double ft_x = L.ft_x[l] + B.ft_x[l];
    const double ft_y = L.ft_y[l] + B.ft_y[l];
    const double ft_z = L.ft_z[l] + B.ft_z[l];
    B.fx[l] = now ? -f_n * nx + ft_x : L.fx[l];
    B.fy[l] = now ? -f_n * ny + ft_y : L.fy[l];
    B.fz[l] = now ? -f_n * nz + ft_z : L.fz[l];
    B.tx[l] = now ? ny * ft_z - nz * ft_y : L.tx[l];
    B.ty[l] = now ? nz * ft_x - nx * ft_z : L.ty[l];
    B.tz[l] = now ? nx * ft_y - ny * ft_x : L.tz[l];
  }
}

}  // namespace detail

// The bridges of lanes [0, n) of L (pairs L.k[c], their table flags in `flags`), into B.
inline void bridge_lanes(const LiquidBridges& b, const ContactLanes& L, std::size_t n,
                         const std::uint8_t* flags, BridgeLanes& B) {
  dispatch(
      [&]<bool Implicit, bool ContactFormation>() {
        detail::bridge_lanes<Implicit, ContactFormation>(b, L, n, flags, B);
      },
      b.implicit, b.c.contact_formation);
}

}  // namespace wetbed

// The force passes of a step: the pair pass (contact and liquid-bridge laws on every
// listed pair, scalar or as vector code) and the gather (each particle's sum of its pair
// forces, gravity, gas and the six walls, with the second half-kick folded in).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <type_traits>
#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "engine/dem/contact_lanes.hpp"
#include "engine/dem/wall_contact.hpp"
#include "engine/dispatch.hpp"
#include "engine/drift.hpp"
#include "engine/liquid/bridge_lanes.hpp"
#include "engine/parallel.hpp"
#include "engine/simulation.hpp"
#include "kernels/bridge.hpp"
#include "kernels/contact.hpp"

namespace wetbed {

namespace {
// Where under one listed pair in this many is within reach, the vector pass screens with a
// branch on reach (ContactLaneArgs::few_within).
constexpr std::int64_t few_within_ratio = 8;
}  // namespace

// Clears the live-particle marks and returns the function that sets one: a particle with
// a pair that touches or is bridged, for the sparse gather. Both members of a pair are
// marked, from whichever thread takes the pair, so the store is atomic (a plain byte
// store on x86).
auto Simulation::start_marking_live_particles() -> MarkLive {
  pair_out_.live_particle.assign(p_.size(), 0);
  return MarkLive{pair_out_.live_particle.data()};
}

// Pair block b's list of live pairs, cleared, where this pass lists them (else null).
std::vector<std::int32_t>* Simulation::live_list(std::size_t b) {
  if (pair_out_.live_pairs.empty()) return nullptr;
  pair_out_.live_pairs[b].clear();
  return &pair_out_.live_pairs[b];
}

void Simulation::pair_pass(double spring_dt) {
  // The live pairs are listed where the last pass found few (the sparse gather's case), or
  // always when the sparse gather is asked for. A block clears its list before it runs.
  const bool list =
      gather_mode_ == GatherMode::sparse || (gather_mode_ == GatherMode::automatic && pair_out_.few_live);
  pair_out_.live_pairs.resize(list ? pair_blocks() : 0);
  with_bridge_law([&](const auto& bridge) {
    if (vector_pair_pass_) vector_pair_pass(spring_dt, bridge);
    else pair_pass_impl(spring_dt, bridge);
  });
  if (list) pair_out_.index_by_second(nb_.pairs.second, p_.size());
  pair_out_.lists = list;
  pair_out_.few_live = 4 * sum_in_order(pair_out_.live) < static_cast<std::int64_t>(nb_.pairs.size());
  pair_out_.current = true;
}

void PairPassOutput::index_by_second(std::span<const std::int32_t> second, std::size_t particles) {
  // Counts, scanned to ends, then each pair placed from the last at --end (as
  // index_second_members): ascending within a chunk, as the blocks' lists are and follow.
  by_second_start.assign((particles + live_chunk - 1) / live_chunk + 1, 0);
  std::size_t total = 0;
  for (const std::vector<std::int32_t>& block : live_pairs) {
    total += block.size();
    for (const std::int32_t k : block) ++by_second_start[static_cast<std::size_t>(second[k]) / live_chunk];
  }
  std::partial_sum(by_second_start.begin(), by_second_start.end(), by_second_start.begin());
  by_second.resize(total);
  for (auto block = live_pairs.rbegin(); block != live_pairs.rend(); ++block)
    for (auto k = block->rbegin(); k != block->rend(); ++k)
      by_second[--by_second_start[static_cast<std::size_t>(second[*k]) / live_chunk]] = *k;
}

// The screen's branch on reach pays where under one listed pair in few_within_ratio was
// within reach at the block's last pass (its list may have been rebuilt since); counted.
bool Simulation::screen_with_branch(std::size_t b, std::size_t pairs) {
  const std::int64_t within_before = pair_out_.within[b];
  const bool branch = screen_mode_ == ScreenMode::branch ||
                      (screen_mode_ == ScreenMode::automatic && within_before >= 0 &&
                       few_within_ratio * within_before < static_cast<std::int64_t>(pairs));
  ++pair_out_.screens[b];
  pair_out_.branch_screens[b] += branch;
  return branch;
}

bool Simulation::fetch_ahead_active() const {
  switch (fetch_ahead_) {
    case FetchAhead::on: return true;
    case FetchAhead::off: return false;
    case FetchAhead::automatic: break;
  }
  return p_.size() >= fetch_ahead_min_particles;
}

namespace {

// What the vector pass writes for the pairs of one block: the pair table's flags and springs,
// the force records, the block's tallies and the live marks.
template <class Bridge, class Mark>
struct PairStores {
  const Bridge& bridge;
  PairTable& table;
  std::uint8_t* flags;  // table.flags'
  PairForce* force;
  bool forces_current;
  PairBlockTally& counts;
  Mark mark;
  std::vector<std::int32_t>* live_list;  // the block's list of live pairs, or null

  // A pair beyond reach. One neither touching nor bridged has zero state already, and
  // since the last pass a zero force too (most of a loose bed's list: the stores are its
  // traffic).
  __attribute__((always_inline)) void apart(std::size_t k) {
    std::uint8_t& fl = flags[k];
    if (fl == 0) {
      if (!forces_current) force[k] = PairForce{0, 0, 0, 0, 0, 0};
      return;
    }
    force[k] = PairForce{0, 0, 0, 0, 0, 0};
    if constexpr (Bridge::wet) bridge.out_of_reach((fl & pair_flag::bridge) != 0, counts.bridges);
    fl = 0;
    table.spring_x[k] = table.spring_y[k] = table.spring_z[k] = 0.0;
  }
  // Lane c's contact tallied (clamps; the overlap guard keeps the first pair of the largest
  // overlap / smaller radius); whether it touches.
  __attribute__((always_inline)) bool contact(std::size_t k, const ContactLanes& L, std::size_t c) {
    counts.clamps += L.clamped[c] != 0.0;
    const bool touch = L.touch[c] != 0.0;
    if (touch) guard(k, L, c);
    return touch;
  }
  // The overlap guard's record of touching lane c (pair k), taken in pair order.
  __attribute__((always_inline)) void guard(std::size_t k, const ContactLanes& L, std::size_t c) {
    const double r_small = std::min(L.r_i[c], L.r_j[c]);
    if (-L.gap[c] > counts.worst.fraction * r_small)
      counts.worst = {-L.gap[c] / r_small, static_cast<std::int64_t>(k)};
  }
  // The pair's flags and force once its bridge (if any) is known; both members marked live
  // where it touches or is bridged.
  __attribute__((always_inline)) void store(std::size_t k, const ContactLanes& L, std::size_t c,
                                            std::uint8_t fl, const PairForce& f) {
    flags[k] = fl;
    force[k] = f;
    counts.live += fl != 0;
    if (fl != 0) {
      mark(L.i[c]);
      mark(L.j[c]);
      if (live_list != nullptr) live_list->push_back(static_cast<std::int32_t>(k));
    }
  }
  // What store() and contact() do for each of a chunk's n lanes, with the bridges of B
  // (bridge_lanes'), in passes over the lanes rather than lane by lane with a branch on
  // each case: the counts (integers, so in any order) as vector code; then, in lane order,
  // the touching lanes' guard, the bridged lanes' work (a sum that rounds, so in pair
  // order, as lane by lane) and implicit lubrication, every lane's flags and force, and
  // the live lanes' marks.
  void bridged_chunk(const ContactLanes& L, std::size_t n, const BridgeLanes& B, double dt,
                     ImplicitLubrication& lubrication) requires(Bridge::wet) {
    constexpr std::size_t C = ContactLanes::C;
    alignas(64) std::int64_t touch[C], bridged[C], live[C];
    alignas(64) std::uint8_t fl[C];
    const double h_min = bridge.c.h_min;
    std::int64_t clamps = 0, formed = 0, ruptured = 0, alive = 0, below_h_min = 0, n_live = 0;
    for (std::size_t c = 0; c < n; ++c) {
      const std::int64_t t = L.touch[c] != 0.0 ? 1 : 0;
      const std::int64_t now = B.now[c], before = B.before[c];
      clamps += L.clamped[c] != 0.0 ? 1 : 0;
      formed += now & (before ^ 1);
      ruptured += before & (now ^ 1);
      alive += now;
      below_h_min += now & (L.gap[c] < h_min ? 1 : 0);
      touch[c] = t;
      bridged[c] = now;
      live[c] = t | now;
      n_live += t | now;
      fl[c] =
          static_cast<std::uint8_t>((t != 0 ? pair_flag::contact : 0) | (now != 0 ? pair_flag::bridge : 0));
    }
    for (std::size_t c = n; c < C; ++c) touch[c] = bridged[c] = live[c] = 0;
    counts.clamps += clamps;
    counts.live += n_live;
    counts.bridges.add_counts(formed, ruptured, alive, below_h_min);
    alignas(64) std::int32_t lane[C];
    const std::size_t n_touch = detail::flagged_lanes<C>(touch, lane);
    for (std::size_t q = 0; q < n_touch; ++q) {
      const auto c = static_cast<std::size_t>(lane[q]);
      guard(L.k[c], L, c);
    }
    const std::size_t n_bridged = detail::flagged_lanes<C>(bridged, lane);
    for (std::size_t q = 0; q < n_bridged; ++q) {
      const auto c = static_cast<std::size_t>(lane[q]);
      counts.bridges.add_work(B.capillary_power[c], B.viscous_power[c], dt);
      if (bridge.implicit) lubrication.set(L.k[c], B.c_n[c], B.c_t[c]);
    }
    for (std::size_t c = 0; c < n; ++c) {
      const std::size_t k = L.k[c];
      flags[k] = fl[c];
      force[k] = PairForce{B.fx[c], B.fy[c], B.fz[c], B.tx[c], B.ty[c], B.tz[c]};
    }
    const std::size_t n_live_lanes = detail::flagged_lanes<C>(live, lane);
    for (std::size_t q = 0; q < n_live_lanes; ++q) {
      const auto c = static_cast<std::size_t>(lane[q]);
      mark(L.i[c]);
      mark(L.j[c]);
      if (live_list != nullptr) live_list->push_back(static_cast<std::int32_t>(L.k[c]));
    }
  }
};

}  // namespace

// The contact law as vector code (engine/dem/contact_lanes.hpp); the per-pair epilogue stores
// it. A wet scene's bridges join it: those of equal spheres chunk by chunk as vector code
// (engine/liquid/bridge_lanes.hpp), others pair by pair in the epilogue, both in the scalar
// pass's order of operations.
template <class Bridge>
void Simulation::vector_pair_pass(double spring_dt, const Bridge& bridge) {
  constexpr bool Wet = Bridge::wet;
  const ParticleStore& p = p_;
  PairTable& table = nb_.table;
  // The arguments in ContactLaneArgs' groups:
  // clang-format off
  const ContactLaneArgs args{
      p.x.data(), p.y.data(), p.z.data(), p.vx.data(), p.vy.data(), p.vz.data(),
      p.wx.data(), p.wy.data(), p.wz.data(), p.radius.data(), p.mass.data(), p.id.data(),
      nb_.pairs.first.data(), nb_.pairs.second.data(),
      table.spring_x.data(), table.spring_y.data(), table.spring_z.data(),
      laws_.pp.k_n, laws_.pp.k_t, laws_.pp.mu, laws_.pp.eta_n_per_sqrt_m, laws_.pp.eta_t_per_sqrt_m, spring_dt,
      bridge.reach(), equal_.radius, equal_.mass, fetch_ahead_active()};
  // clang-format on
  if constexpr (Wet) bridge.start(lubrication_, nb_.pairs.size());
  const std::uint8_t* const flags = table.flags.data();
  PairForce* const force = pair_out_.force.data();
  const bool forces_current = pair_out_.current;
  const auto mark = start_marking_live_particles();
  bool lanes_bridges = false;
  if constexpr (Wet) lanes_bridges = bridge_lanes_ && bridge_lanes_apply(bridge, equal_.radius);
  if (pair_out_.within.size() != pair_blocks()) {
    pair_out_.within.assign(pair_blocks(), -1);
    pair_out_.screens.resize(pair_blocks(), 0);
    pair_out_.branch_screens.resize(pair_blocks(), 0);
  }
  owned_->pairs.run_blocks(pair_blocks(), [&](std::size_t b) {
    const std::size_t begin = pair_block_begin(b), end = pair_block_begin(b + 1);
    ContactLaneArgs block_args = args;
    block_args.few_within = screen_with_branch(b, end - begin);
    PairBlockTally counts;
    PairStores<Bridge, MarkLive> out{bridge, table, table.flags.data(), force, forces_current,
                                     counts, mark,  live_list(b)};
    ContactLanes lanes;
    const auto apart = [&](std::size_t k) __attribute__((always_inline)) { out.apart(k); };
    if constexpr (Wet) {
      if (lanes_bridges) {
        // The bridges tallied here, chunk by chunk, in pair order.
        BridgeLanes B;
        pair_out_.within[b] = static_cast<std::int64_t>(contact_lanes<Wet>(
            block_args, begin, end, lanes, apart,
            [&](const ContactLanes& L, std::size_t n) {
              bridge_lanes(bridge, L, n, flags, B);
              out.bridged_chunk(L, n, B, spring_dt, lubrication_);
            },
            [](std::size_t, const ContactLanes&, std::size_t) {}));
        pair_out_.store(b, counts, Wet);
        return;
      }
    }
    pair_out_.within[b] = static_cast<std::int64_t>(contact_lanes<Wet>(
        block_args, begin, end, lanes,
        apart, [&](std::size_t k, const ContactLanes& L, std::size_t c) __attribute__((always_inline)) {
          const bool touch = out.contact(k, L, c);
          PairForce f{L.fx[c], L.fy[c], L.fz[c], L.tx[c], L.ty[c], L.tz[c]};
          std::uint8_t fl = touch ? pair_flag::contact : 0;
          if constexpr (Wet) {
            // Within reach (contact_lanes' apart() takes the others).
            double volume = 0.0;
            if (bridge.pair_exists(L.r_i[c], L.r_j[c], L.gap[c], flags[k] & pair_flag::bridge, counts.bridges,
                                   volume)) {
              const Vec3 n(L.nx[c], L.ny[c], L.nz[c]);
              const Vec3 v_rt(L.vt_x[c], L.vt_y[c], L.vt_z[c]);
              const BridgeForce bf = bridge.pair_force(k, L.r_i[c], L.r_j[c], L.gap[c], volume, L.v_rn[c],
                                                       v_rt, spring_dt, counts.bridges, lubrication_);
              const double f_n = L.f_n[c] + bf.f_n;
              const Vec3 f_t = Vec3(L.ft_x[c], L.ft_y[c], L.ft_z[c]) + bf.f_t;
              fl |= pair_flag::bridge;
              const Vec3 fv = -f_n * n + f_t;
              const Vec3 t = n.cross(f_t);
              f = PairForce{fv.x(), fv.y(), fv.z(), t.x(), t.y(), t.z()};
            }
          }
          out.store(k, L, c, fl, f);
        }));
    pair_out_.store(b, counts, Wet);
  });
}

void Simulation::gather(bool kick) { gather_pass(kick, false); }

void Simulation::gather_pass(bool kick, bool drift_ahead) {
  const bool walls = features_.wall_bridges;
  // Where few listed pairs touch or are bridged (a loose or vibrated bed), the gather adds
  // only the live pairs, from the pair pass's lists; in a dense bed listing them would cost
  // more than it saves, and every force is read. The two give the same bits: a skipped force
  // is +0, and adding +0 changes no sum that does not start at -0 (gravity's components
  // are made +0 or nonzero below, and sums of them never reach -0).
  // The pair pass marks the particles with a live pair; but for the reference mode the
  // gather skips the others' pair loops (all their terms are +0). The sparse form needs
  // the pass's lists of live pairs (made where the pass before found few live pairs; the
  // dense form where it did not), and in the automatic mode few live pairs in this pass
  // (its own count, PairPassOutput::few_live).
  const bool marked = gather_mode_ != GatherMode::reference && pair_out_.current &&
                      pair_out_.live_particle.size() == p_.size();
  const bool sparse =
      marked && pair_out_.lists &&
      (gather_mode_ == GatherMode::sparse || (gather_mode_ == GatherMode::automatic && pair_out_.few_live));
  last_gather_sparse_ = sparse;
  dispatch(
      [&]<bool WallBridges, bool WithGas, bool Sparse>() {
        gather_impl<WallBridges, WithGas, Sparse>(kick, marked, kick && drift_ahead);
      },
      walls, features_.gas, sparse);
}

namespace {

// The contact law of a touching pair (i, j) of table slot s at overlap delta (the scalar
// reference of engine/dem/contact_lanes.hpp): the normal and tangential force, the spring
// advanced by spring_dt. Whether the normal force was clamped at 0.
bool touching_pair(const ParticleStore& p, PairTable& table, std::int32_t s, std::int32_t i, std::int32_t j,
                   const ContactConstants& c, double delta, const Vec3& n, double v_rn, const Vec3& v_rt,
                   double spring_dt, double& f_n, Vec3& f_t) {
  const double sqrt_m = std::sqrt(kernels::effective_mass(p.mass[i], p.mass[j]));
  bool clamped = false;
  f_n = kernels::normal_contact_force(c.k_n, c.eta_n_per_sqrt_m * sqrt_m, delta, v_rn, clamped);
  // The table keeps the spring of the lower id's side: a reorder may make either member
  // first, and the pass works from the first's side (negation is exact).
  const double side = p.id[i] < p.id[j] ? 1.0 : -1.0;
  Vec3 spring = side * Vec3(table.spring_x[s], table.spring_y[s], table.spring_z[s]);
  bool sliding = false;
  f_t = kernels::tangential_contact_force(spring, n, v_rt, c.k_t, c.eta_t_per_sqrt_m * sqrt_m, c.mu, f_n,
                                          spring_dt, sliding);
  table.spring_x[s] = side * spring.x();
  table.spring_y[s] = side * spring.y();
  table.spring_z[s] = side * spring.z();
  return clamped;
}

// The relative velocity of pair (i, j)'s contact point, normal n: along n (v_rn) and in the
// tangent plane (v_rt).
void relative_motion(const ParticleStore& p, std::int32_t i, std::int32_t j, const Vec3& n, double& v_rn,
                     Vec3& v_rt) {
  const Vec3 w_sum =
      p.radius[i] * Vec3(p.wx[i], p.wy[i], p.wz[i]) + p.radius[j] * Vec3(p.wx[j], p.wy[j], p.wz[j]);
  const Vec3 v_r = Vec3(p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], p.vz[i] - p.vz[j]) + w_sum.cross(n);
  v_rn = v_r.dot(n);
  v_rt = v_r - v_rn * n;
}

// The scalar pass's pair k that neither touches nor is bridged: a zero force and zero
// state. Its flags are zero exactly when its spring is (set together, zero in a new slot),
// so only a pair that was live is written when it lets go. Most pairs of a fluidised bed
// are neither.
void zero_apart_pair(PairTable& table, PairForce& force, std::size_t k) {
  force = PairForce{0, 0, 0, 0, 0, 0};
  if (table.flags[k] == 0) return;
  table.flags[k] = 0;
  table.spring_x[k] = table.spring_y[k] = table.spring_z[k] = 0.0;
}

}  // namespace

// NoBridge compiles the dry pass: no bridge test, no bridge state, no bridge tally.
template <class Bridge>
void Simulation::pair_pass_impl(double spring_dt, const Bridge& bridge) {
  constexpr bool Wet = Bridge::wet;
  const ParticleStore& p = p_;
  PairTable& table = nb_.table;
  const ContactConstants c = laws_.pp;
  const auto mark = start_marking_live_particles();
  if constexpr (Wet) bridge.start(lubrication_, nb_.pairs.size());
  auto apart = [&](std::size_t k) { zero_apart_pair(table, pair_out_.force[k], k); };
  for_each_index(pair_blocks(), [&](std::size_t b) {
    const std::size_t begin = pair_block_begin(b), end = pair_block_begin(b + 1);
    PairBlockTally counts;
    std::vector<std::int32_t>* const live = live_list(b);
    for (std::size_t k = begin; k < end; ++k) {
      const std::int32_t i = nb_.pairs.first[k], j = nb_.pairs.second[k];
      const auto s = static_cast<std::int32_t>(k);  // pair k's table slot
      const Vec3 d(p.x[j] - p.x[i], p.y[j] - p.y[i], p.z[j] - p.z[i]);
      const double r_i = p.radius[i], r_j = p.radius[j];
      const double l2 = d.squaredNorm();
      const double r_sum = r_i + r_j;
      const double reach = Wet ? r_sum + bridge.reach() : r_sum;
      const bool bridged_before = Wet && (table.flags[s] & pair_flag::bridge);
      if (l2 >= reach * reach) {
        if constexpr (Wet) bridge.out_of_reach(bridged_before, counts.bridges);
        apart(k);
        continue;
      }
      const double l = std::sqrt(l2);
      const double gap = l - r_sum;
      bool bridged = false;
      double volume = 0.0;
      if constexpr (Wet) bridged = bridge.pair_exists(r_i, r_j, gap, bridged_before, counts.bridges, volume);
      if (gap >= 0.0 && !bridged) {
        apart(k);
        continue;
      }
      const Vec3 n = d / l;
      double v_rn = 0.0;
      Vec3 v_rt;
      relative_motion(p, i, j, n, v_rn, v_rt);
      double f_n = 0.0;
      Vec3 f_t = Vec3::Zero();
      std::uint8_t flags = 0;
      if (gap < 0.0) {
        const double r_small = std::min(r_i, r_j);
        if (-gap > counts.worst.fraction * r_small)
          counts.worst = {-gap / r_small, static_cast<std::int64_t>(k)};
        counts.clamps += touching_pair(p, table, s, i, j, c, -gap, n, v_rn, v_rt, spring_dt, f_n, f_t);
        flags = pair_flag::contact;
      } else {
        table.spring_x[s] = table.spring_y[s] = table.spring_z[s] = 0.0;
      }
      if constexpr (Wet) {
        if (bridged) {
          const BridgeForce bf = bridge.pair_force(k, r_i, r_j, gap, volume, v_rn, v_rt, spring_dt,
                                                   counts.bridges, lubrication_);
          f_n += bf.f_n;
          f_t += bf.f_t;
          flags |= pair_flag::bridge;
        }
      }
      table.flags[s] = flags;
      counts.live += flags != 0;
      if (flags != 0) {
        mark(i);
        mark(j);
        if (live != nullptr) live->push_back(static_cast<std::int32_t>(k));
      }
      const Vec3 f = -f_n * n + f_t;
      const Vec3 t = n.cross(f_t);
      pair_out_.force[k] = PairForce{f.x(), f.y(), f.z(), t.x(), t.y(), t.z()};
    }
    pair_out_.store(b, counts, Wet);
  });
}

namespace {

// Four lanes, for the gather's pair sums (g++ vector extensions: AVX where the target has
// it, two SSE halves where not). Four floats widen to four doubles in one instruction with
// AVX (g++ 12 splits __builtin_convertvector's form into two halves and an insert); a
// macro, since a function taking or returning these would change its ABI with the
// instruction set, which g++ warns of.
using Lanes4d = double __attribute__((vector_size(32)));
using Lanes4f = float __attribute__((vector_size(16)));
#if defined(__AVX__)
#define WETBED_WIDEN(x) _mm256_cvtps_pd(x)
#else
#define WETBED_WIDEN(x) __builtin_convertvector(x, Lanes4d)
#endif
static_assert(sizeof(PairForce) == 6 * sizeof(float) && std::is_standard_layout_v<PairForce>);

// The forces and torques a chunk of the gather summed, for particles [begin, begin + n).
struct GatherChunk {
  std::size_t begin, n;
  double *f_x, *f_y, *f_z, *t_x, *t_y, *t_z;
};

// What the gather's first part needs: gravity, the box and the floor, and the distances
// from the walls of the x and y axes and of the z axis beyond which a particle has nothing
// to do there.
struct ChunkStart {
  Vec3 g, box;
  double floor_z, reach_xy, reach_z;
};

// The gather's first part, as vector code: each particle's force starts as its weight
// (plus the gas force), its torque as +0, and near[l] has bit a set where it is within
// reach of a wall of axis a (written so that a NaN counts as near: the walls then see it
// as before).
template <bool WithGas>
void start_chunk(const ParticleStore& p, const GatherChunk& c, ChunkStart w, std::int64_t* near) {
  const std::size_t s = c.begin;
  const double* const mass = p.mass.data() + s;
  const double* const radius = p.radius.data() + s;
  const double* const x = p.x.data() + s;
  const double* const y = p.y.data() + s;
  const double* const z = p.z.data() + s;
  [[maybe_unused]] const double* const gas_x = p.gas_fx.data() + s;
  [[maybe_unused]] const double* const gas_y = p.gas_fy.data() + s;
  [[maybe_unused]] const double* const gas_z = p.gas_fz.data() + s;
  const double gx = w.g.x(), gy = w.g.y(), gz = w.g.z();
  const double lx = w.box.x(), ly = w.box.y(), lz = w.box.z();
  const double half_x = 0.5 * lx, half_y = 0.5 * ly, half_z = 0.5 * lz;
  const double floor_z = w.floor_z, reach_xy = w.reach_xy, reach_z = w.reach_z;
  double* const f_x = c.f_x;
  double* const f_y = c.f_y;
  double* const f_z = c.f_z;
  double* const t_x = c.t_x;
  double* const t_y = c.t_y;
  double* const t_z = c.t_z;
  const std::size_t n = c.n;
#pragma GCC ivdep
  for (std::size_t l = 0; l < n; ++l) {
    const double m = mass[l], r = radius[l];
    double fx = m * gx, fy = m * gy, fz = m * gz;
    if constexpr (WithGas) {
      fx += gas_x[l];
      fy += gas_y[l];
      fz += gas_z[l];
    }
    f_x[l] = fx;
    f_y[l] = fy;
    f_z[l] = fz;
    t_x[l] = t_y[l] = t_z[l] = 0.0;
    const double gap_x = (x[l] < half_x ? x[l] : lx - x[l]) - r;
    const double gap_y = (y[l] < half_y ? y[l] : ly - y[l]) - r;
    const double gap_z = (z[l] < half_z ? z[l] - floor_z : lz - z[l]) - r;
    near[l] = static_cast<std::int64_t>(!(gap_x > reach_xy)) |
              static_cast<std::int64_t>(!(gap_y > reach_xy)) << 1 |
              static_cast<std::int64_t>(!(gap_z > reach_z)) << 2;
  }
}

// The gather's last part: a chunk's forces and torques stored and, when kicking, its
// half-kick, as vector code (the arrays are distinct; GCC ignores restrict on local
// pointers, hence the ivdep). Equal spheres use 1/m and 1/I computed once: the same
// values as the division, so the same bits. Drift: then the next step's kick-drift, the
// same operations as kick_drift_block's (its half-kick by the same a and b, the drift by
// drift_particle), so the same bits.
template <bool Kick, bool Rotation, bool Uniform, bool Drift>
void store_chunk(ParticleStore& p, const GatherChunk& c, double h, double inverse_mass_u,
                 double inverse_inertia_u, double dt, const Vec3& box, DriftLanes& lanes) {
  const std::size_t s = c.begin;
  double* const fx = p.fx.data() + s;
  double* const fy = p.fy.data() + s;
  double* const fz = p.fz.data() + s;
  double* const tx = p.tx.data() + s;
  double* const ty = p.ty.data() + s;
  double* const tz = p.tz.data() + s;
  double* const vx = p.vx.data() + s;
  double* const vy = p.vy.data() + s;
  double* const vz = p.vz.data() + s;
  double* const wx = p.wx.data() + s;
  double* const wy = p.wy.data() + s;
  double* const wz = p.wz.data() + s;
  [[maybe_unused]] double* const x = p.x.data() + s;
  [[maybe_unused]] double* const y = p.y.data() + s;
  [[maybe_unused]] double* const z = p.z.data() + s;
  [[maybe_unused]] const double* const x_ref = p.x_ref.data() + s;
  [[maybe_unused]] const double* const y_ref = p.y_ref.data() + s;
  [[maybe_unused]] const double* const z_ref = p.z_ref.data() + s;
  const double* const mass = p.mass.data() + s;
  const double* const radius = p.radius.data() + s;
  [[maybe_unused]] const double lx = box.x(), ly = box.y(), lz = box.z();
#pragma GCC ivdep
  for (std::size_t l = 0; l < c.n; ++l) {
    fx[l] = c.f_x[l];
    fy[l] = c.f_y[l];
    fz[l] = c.f_z[l];
    tx[l] = c.t_x[l];
    ty[l] = c.t_y[l];
    tz[l] = c.t_z[l];
    if constexpr (Kick) {
      const double a = h * (Uniform ? inverse_mass_u : 1.0 / mass[l]);  // ParticleStore::inverse_mass
      double ux = vx[l] + a * c.f_x[l], uy = vy[l] + a * c.f_y[l], uz = vz[l] + a * c.f_z[l];
      if constexpr (Drift) {
        ux += a * c.f_x[l];
        uy += a * c.f_y[l];
        uz += a * c.f_z[l];
      }
      vx[l] = ux;
      vy[l] = uy;
      vz[l] = uz;
      if constexpr (Rotation) {
        const double b =
            h * (Uniform ? inverse_inertia_u : ParticleStore::inverse_inertia_of(mass[l], radius[l]));
        double ox = wx[l] + b * c.t_x[l], oy = wy[l] + b * c.t_y[l], oz = wz[l] + b * c.t_z[l];
        if constexpr (Drift) {
          ox += b * c.t_x[l];
          oy += b * c.t_y[l];
          oz += b * c.t_z[l];
        }
        wx[l] = ox;
        wy[l] = oy;
        wz[l] = oz;
      }
      if constexpr (Drift)
        drift_particle(x[l], y[l], z[l], ux, uy, uz, x_ref[l], y_ref[l], z_ref[l], dt, lx, ly, lz, lanes, l);
    }
  }
}

// A particle's pair sums, in the fixed order (its forward pairs, then its reverse pairs), in
// four lanes of doubles: a record's floats 0-3 (fx fy fz, and tx unused) add to the force,
// its floats 2-5 (fz unused, tx ty tz) times r to the torque; two loads and two widenings a
// pair, both within the record. Each used lane is the scalar sum in the same order (the
// same bits: no fused multiply-add here). The arrays are held as plain pointers: through
// the members they were reloaded at every pair (a store to the chunk's sums may alias
// them, as far as the compiler knows).
struct PairSums {
  const PairForce* force;
  const std::int32_t *offset, *rev_offset, *rev_pair;

  // Every listed pair, touching or not (a branch on whether it touches costs more in a
  // dense bed, where it is unpredictable, than the loads it saves).
  __attribute__((always_inline)) void add(std::size_t i, double r, Vec3& f, Vec3& t) const {
    Lanes4d fl = {f.x(), f.y(), f.z(), 0.0};
    Lanes4d tl = {0.0, t.x(), t.y(), t.z()};
    const Lanes4d rl = {r, r, r, r};
    Lanes4f lo, hi;
    for (std::int32_t k = offset[i], k_end = offset[i + 1]; k < k_end; ++k) {
      const auto* const pf = reinterpret_cast<const unsigned char*>(force + k);
      std::memcpy(&lo, pf, sizeof lo);
      std::memcpy(&hi, pf + 2 * sizeof(float), sizeof hi);
      fl += WETBED_WIDEN(lo);
      tl += rl * WETBED_WIDEN(hi);
    }
    for (std::int32_t q = rev_offset[i], q_end = rev_offset[i + 1]; q < q_end; ++q) {
      const std::int32_t k = rev_pair[q];
      const auto* const pf = reinterpret_cast<const unsigned char*>(force + k);
      std::memcpy(&lo, pf, sizeof lo);
      std::memcpy(&hi, pf + 2 * sizeof(float), sizeof hi);
      fl -= WETBED_WIDEN(lo);
      tl += rl * WETBED_WIDEN(hi);
    }
    f = Vec3(fl[0], fl[1], fl[2]);
    t = Vec3(tl[1], tl[2], tl[3]);
  }
};

// The sparse gather's pair sums (few live pairs, see Simulation::gather()): a chunk's live
// pairs from the pair pass's lists (PairPassOutput::live_pairs, by_second), added pair by
// pair into the chunk's sums, not read through each particle's list. Each particle's terms
// come in PairSums::add's order, its forward pairs ascending and then its reverse pairs
// ascending, in the same operations per component: the same bits as PairSums (whose
// skipped pairs add +0).
struct LivePairSums {
  const PairForce* force;
  const std::int32_t *first, *second;
  const std::int32_t *by_second, *by_second_start;
  const double* radius;

  // `next`: the first of the block's live pairs (ascending, so by first member) not yet
  // added; those of the chunk's particles are added and passed.
  __attribute__((always_inline)) void add(const GatherChunk& c, const std::int32_t*& next,
                                          const std::int32_t* end) const {
    const auto chunk_begin = static_cast<std::int32_t>(c.begin);
    const auto chunk_end = static_cast<std::int32_t>(c.begin + c.n);
    for (; next != end && first[*next] < chunk_end; ++next) {
      const std::int32_t i = first[*next];
      add_pair<false>(c, static_cast<std::size_t>(i - chunk_begin), force[*next], radius[i]);
    }
    const std::size_t chunk = c.begin / PairPassOutput::live_chunk;
    for (std::int32_t q = by_second_start[chunk], q_end = by_second_start[chunk + 1]; q < q_end; ++q) {
      const std::int32_t k = by_second[q], j = second[k];
      add_pair<true>(c, static_cast<std::size_t>(j - chunk_begin), force[k], radius[j]);
    }
  }
  // Pair force f on lane l of radius r: added for the first member, subtracted for the
  // second; its torque added for either.
  template <bool Second>
  __attribute__((always_inline)) static void add_pair(const GatherChunk& c, std::size_t l, const PairForce& f,
                                                      double r) {
    const auto term = [](double& sum, float v) {
      sum = Second ? sum - static_cast<double>(v) : sum + static_cast<double>(v);
    };
    term(c.f_x[l], f.fx);
    term(c.f_y[l], f.fy);
    term(c.f_z[l], f.fz);
    c.t_x[l] += r * static_cast<double>(f.tx);
    c.t_y[l] += r * static_cast<double>(f.ty);
    c.t_z[l] += r * static_cast<double>(f.tz);
  }
};

// The gather's last part for one chunk, with the kick's cases chosen.
struct ChunkKick {
  double h;  // half the step
  bool kick, rotation, uniform;
  double inverse_mass_u, inverse_inertia_u;  // equal spheres' 1/m and 1/I
  bool drift;                                // the next step's kick-drift too (kick only)
  double dt;
  Vec3 box;
  void operator()(ParticleStore& p, const GatherChunk& c, DriftLanes& lanes) const {
    dispatch(
        [&]<bool Kick, bool Rotation, bool Uniform, bool Drift>() {
          store_chunk<Kick, Rotation, Uniform, Drift>(p, c, h, inverse_mass_u, inverse_inertia_u, dt, box,
                                                      lanes);
        },
        kick, kick && rotation, kick && uniform, kick && drift);
  }
};

}  // namespace

struct Simulation::GatherSetup {
  WallPass walls;
  ChunkStart start;
  ChunkKick kick;
};

// What every chunk of one gather shares: the walls at this instant, how near a particle
// must be to visit them, and the kick.
Simulation::GatherSetup Simulation::gather_setup(bool kick, bool wall_bridges, bool drift_ahead) {
  const double spring_dt = kick ? scene_.dt : 0.0;
  // The floor at the time of these positions (after the drift when kicking).
  const double t_walls = time() + (kick ? scene_.dt : 0.0);
  const double floor_z = scene_.floor_vibration.height(t_walls);
  const double floor_vz = scene_.floor_vibration.velocity(t_walls);
  // A spring is live only in contact and zeroed on the first step off the wall. Between
  // rebuilds no particle moves a skin/2 (the rebuild rule), so that step finds it within
  // the skin (plus, on the z axis, the floor's whole stroke); the full sweep after a
  // rebuild catches any that left faster. Off the band the springs are already zero: no
  // stores (this pass is memory-bound, and nine spring arrays are most of its traffic).
  const double everywhere = std::numeric_limits<double>::infinity();
  const double zero_band_xy = walls_.full_sweep ? everywhere : scene_.skin;
  const double zero_band_z =
      walls_.full_sweep ? everywhere : scene_.skin + 2.0 * scene_.floor_vibration.amplitude;
  walls_.full_sweep = false;
  // A particle farther than the reach from the walls of an axis has nothing to do there:
  // no force, no spring to zero (beyond the zero band), and no wall bridge to form (beyond
  // the uniform spheres' rupture distance; unequal spheres are all treated as near; a
  // bridge already there is seen through its bit). Such particles, most of a bed, skip the
  // walls, and the test runs as vector code; a near one visits only its near axes (in a
  // box 10 mm deep the y walls' layers are a quarter of the bed, most of them far from the
  // x walls and the floor).
  double reach_xy = std::max(zero_band_xy, 0.0), reach_z = std::max(zero_band_z, 0.0);
  if (wall_bridges) {
    auto bridged_reach = [&](double band_reach) {
      return equal_.radius > 0.0 && equal_.radius == laws_.bridge.c.uniform_radius
                 ? std::max(band_reach, laws_.bridge.c.uniform_wall_h_cr)
                 : everywhere;
    };
    reach_xy = bridged_reach(reach_xy);
    reach_z = bridged_reach(reach_z);
  }
  // Equal spheres: 1/m and 1/I once (the same values, so the same bits), not a division
  // per particle.
  const bool uniform = equal_.both();
  return GatherSetup{
      WallPass{scene_.box, laws_.pw, laws_.bridge, spring_dt, floor_z, floor_vz, zero_band_xy, zero_band_z},
      ChunkStart{scene_.gravity + Vec3::Zero(),  // a -0 component made +0 (see gather())
                 scene_.box, floor_z, reach_xy, reach_z},
      ChunkKick{0.5 * scene_.dt, kick, features_.rotation, uniform, uniform ? 1.0 / equal_.mass : 0.0,
                uniform ? ParticleStore::inverse_inertia_of(equal_.mass, equal_.radius) : 0.0, drift_ahead,
                scene_.dt, scene_.box}};
}

template <bool WallBridges, bool WithGas, bool Sparse>
void Simulation::gather_impl(bool kick, bool marked, bool drift_ahead) {
  const GatherSetup setup = gather_setup(kick, WallBridges, drift_ahead);
  const std::uint8_t* const live_particle = pair_out_.live_particle.data();
  ParticleStore& p = p_;
  owned_->gather.run(p.size(), particle_block, [&](std::size_t begin, std::size_t end, std::size_t b) {
    WallTally tally;
    DriftLanes lanes;
    // Chunks of C particles in three parts: the start (gravity, gas, the wall test) and the
    // end (the stores and the kick) as vector code, the pair sums and the near particles'
    // walls between them, scalar. Each particle's sum is taken in the order of one loop:
    // gravity, gas, the pairs, the walls x, y, z.
    constexpr std::size_t C = DriftLanes::width;
    static_assert(C == PairPassOutput::live_chunk && particle_block % C == 0);  // LivePairSums' chunks
    alignas(64) double f_x[C], f_y[C], f_z[C], t_x[C], t_y[C], t_z[C];
    alignas(64) std::int64_t near[C];  // as wide as a double: one vector shape
    const double* const radius = p.radius.data();
    const PairSums sums{pair_out_.force.data(), nb_.pairs.offset.data(), nb_.pairs.rev_offset.data(),
                        nb_.pairs.rev_pair.data()};
    const LivePairSums live_sums{pair_out_.force.data(),           nb_.pairs.first.data(),
                                 nb_.pairs.second.data(),          pair_out_.by_second.data(),
                                 pair_out_.by_second_start.data(), radius};
    const std::int32_t* next_live = nullptr;
    const std::int32_t* live_end = nullptr;
    if constexpr (Sparse) {
      next_live = pair_out_.live_pairs[b].data();
      live_end = next_live + pair_out_.live_pairs[b].size();
    }
    for (std::size_t s = begin; s < end; s += C) {
      const std::size_t n = std::min(C, end - s);
      const GatherChunk chunk{s, n, f_x, f_y, f_z, t_x, t_y, t_z};
      start_chunk<WithGas>(p, chunk, setup.start, near);
      if constexpr (Sparse) live_sums.add(chunk, next_live, live_end);
      for (std::size_t l = 0; l < n; ++l) {
        const std::size_t i = s + l;
        Vec3 f(f_x[l], f_y[l], f_z[l]);
        Vec3 t(t_x[l], t_y[l], t_z[l]);
        // No pair loops for a particle the pair pass found without a live pair (in a packed
        // bed this branch is always taken).
        if constexpr (!Sparse)
          if (!marked || live_particle[i] != 0) sums.add(i, radius[i], f, t);
        std::int64_t axes = near[l];
        if constexpr (WallBridges) axes |= p.wall_bridge[i];  // bit a: a bridge on axis a
        if (axes != 0) wall_contacts<WallBridges>(p, i, axes, setup.walls, tally, f, t);
        f_x[l] = f.x();
        f_y[l] = f.y();
        f_z[l] = f.z();
        t_x[l] = t.x();
        t_y[l] = t.y();
        t_z[l] = t.z();
      }
      setup.kick(p, chunk, lanes);
    }
    walls_.store(b, tally, WallBridges);
    if (drift_ahead) {
      drift_.max_disp2[b] = lanes.max_d2();
      drift_.outside[b] = lanes.outside();
    }
  });
}

#undef WETBED_WIDEN

}  // namespace wetbed

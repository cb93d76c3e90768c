#include "engine/simulation.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "engine/analysis/analysis.hpp"
#include "engine/dem/packing.hpp"
#include "engine/dispatch.hpp"
#include "engine/drift.hpp"
#include "engine/errors.hpp"
#include "engine/guards.hpp"
#include "engine/parallel.hpp"
#include "kernels/bridge.hpp"

namespace wetbed {

namespace {

std::unique_ptr<tbb::task_arena> make_arena(int threads) {
  return threads > 0 ? std::make_unique<tbb::task_arena>(threads) : std::make_unique<tbb::task_arena>();
}
}  // namespace

Simulation::Simulation(const Scene& scene, int threads) : scene_(scene), arena_(make_arena(threads)) {
  place_particles(scene_, p_);
  initialise();
}

Simulation::Simulation(const Scene& scene, ParticleStore initial, int threads)
    : scene_(scene), arena_(make_arena(threads)), p_(std::move(initial)) {
  p_.rebuild_id_index();
  initialise();
}

void Simulation::set_threads(int threads) {
  if (threads > 0 && threads == this->threads()) return;
  arena_ = make_arena(threads);
}

void Simulation::initialise() {
  if (scene_.packing.tag_by_median_height) tag_by_median_height(p_.z, p_.tag);
  laws_.pp = ContactConstants::from(scene_.particle_material);
  laws_.pw = ContactConstants::from(scene_.wall_material);
  double r_max = 0.0;
  for (const double r : p_.radius) r_max = std::max(r_max, r);
  equal_ = EqualSpheres::of(p_);
  laws_.bridge = LiquidBridges::of(scene_.liquid, equal_.radius, r_max);
  const bool wet = scene_.liquid.wet();
  features_ = Features{.wet = wet,
                       .wall_bridges = wet && laws_.bridge.c.wall_bridges,
                       .gas = scene_.gas.enabled,
                       .rotation = scene_.rotation,
                       .implicit_lubrication = wet && laws_.bridge.implicit};

  // The pair list reaches past contact as far as the bridge law does (the largest rupture
  // distance, so that no bridge is missed), plus the skin that lets particles move between
  // rebuilds.
  with_bridge_law([&](const auto& law) { laws_.reach = law.reach() + scene_.skin; });
  nb_.grid.configure(scene_.box, 2.0 * r_max + laws_.reach);
  const std::size_t nb = block_count(p_.size(), particle_block);
  if (features_.wall_bridges) {
    p_.wall_bridge.assign(p_.size(), 0);
    walls_.tally.assign(nb, BridgeTally{});
  } else {
    p_.wall_bridge = {};
  }
  drift_.max_disp2.assign(nb, 0.0);
  drift_.outside.assign(nb, 0);
  walls_.clamps.assign(nb, 0);
  walls_.floor_force.assign(nb, 0.0);
  walls_.force.assign(nb, Vec3::Zero());
  walls_.contacts.assign(nb, 0);
  walls_.overlap.assign(nb, WorstOverlap{});
  if (features_.gas) {
    for (auto* a : {&p_.gas_fx, &p_.gas_fy, &p_.gas_fz}) a->assign(p_.size(), 0.0);
    gas_ = std::make_unique<GasCoupling>(scene_, p_.size());
    next_gas_step_ = step_;
  }
  refresh_forces();
}

void Simulation::gas_step() {
  ParticleStore& p = p_;
  arena_->execute([&] {
    // p.f holds the gas force of the last step: swap it for the new one, so that the
    // next half kick sees the forces of this instant.
    for_each_block(p.size(), particle_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        p.fx[i] -= p.gas_fx[i];
        p.fy[i] -= p.gas_fy[i];
        p.fz[i] -= p.gas_fz[i];
      }
    });
    gas_->step(p, time(), scene_.dt * scene_.gas.substeps);
    const GasStepStats& st = gas_->report().solve;
    check_gas_fields();
    if (!st.converged) {
      std::ostringstream msg;
      msg << "the gas solve did not converge (velocity residual " << st.momentum_residual
          << ", pressure residual " << st.pressure_residual << " after " << st.pressure_iterations
          << " iterations; tolerance " << scene_.gas.tolerance << ")";
      throw SimulationError(step_, msg.str());
    }
    for_each_block(p.size(), particle_block, [&](std::size_t begin, std::size_t end, std::size_t) {
      for (std::size_t i = begin; i < end; ++i) {
        p.fx[i] += p.gas_fx[i];
        p.fy[i] += p.gas_fy[i];
        p.fz[i] += p.gas_fz[i];
      }
    });
  });
}

void Simulation::refresh_forces() {
  arena_->execute([&] {
    rebuild();
    pair_pass(0.0);  // no time passes: springs are not advanced
    gather(false);
  });
}

void Simulation::advance(std::int64_t steps) {
  using Clock = std::chrono::steady_clock;
  PhaseSeconds& ph = phase_seconds_;
  arena_->execute([&] {
    Clock::time_point mark = Clock::now();
    // Adds the time since the last mark to `part` and moves the mark.
    auto lap = [&mark](double& part) {
      const Clock::time_point now = Clock::now();
      part += std::chrono::duration<double>(now - mark).count();
      mark = now;
    };
    bool drifted = false;  // this step's kick-drift ran in the last step's gather
    for (std::int64_t s = 0; s < steps; ++s) {
      if (gas_ && step_ == next_gas_step_) {
        gas_step();
        next_gas_step_ += scene_.gas.substeps;
        lap(ph.gas);
      }
      if (features_.implicit_lubrication) {
        kick_drift_impl(true, false);
        lap(ph.kick_drift);
        relax_lubrication(0.5 * scene_.dt);
        lap(ph.lubrication);
        kick_drift_impl(false, true);
      } else if (!drifted) {
        kick_drift();
      } else {
        ++drift_ahead_steps_;
      }
      lap(ph.kick_drift);
      check_box_and_rebuild_rule();
      lap(ph.rebuild);
      pair_pass(scene_.dt);
      lap(ph.pair_pass);
      // The gather runs the next step's kick-drift too, the same operations a pass fewer,
      // where nothing comes between them: not on this call's last step (between calls the
      // state is at a whole step), not before a gas step (it reads the whole step's
      // velocities), not with implicit lubrication (its relaxation comes between).
      drifted = drift_ahead_ && s + 1 < steps && !features_.implicit_lubrication &&
                !(gas_ && step_ + 1 == next_gas_step_);
      gather_pass(true, drifted);
      lap(ph.gather);
      if (features_.implicit_lubrication) {
        relax_lubrication(0.5 * scene_.dt);
        lap(ph.lubrication);
      }
      if (drifted) {
        try {
          check_overlaps();
        } catch (const SimulationError&) {
          undo_drift_ahead();
          check_overlaps();  // throws again, its message from the particles at the step
          throw;
        }
      } else {
        check_overlaps();
      }
      ++step_;
      lap(ph.checks);
    }
  });
}

void Simulation::kick_drift() { kick_drift_impl(true, true); }

// A step that fails its overlap guard after its gather ran the next step's kick-drift
// stops with its particles put back at the step (for the state written at the failure):
// the drift and the half-kick taken back, exact but for round-off.
void Simulation::undo_drift_ahead() {
  ParticleStore& p = p_;
  const double dt = scene_.dt, h = 0.5 * dt;
  const bool rotation = features_.rotation;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] -= dt * p.vx[i];
    p.y[i] -= dt * p.vy[i];
    p.z[i] -= dt * p.vz[i];
    const double a = h * p.inverse_mass(i);
    p.vx[i] -= a * p.fx[i];
    p.vy[i] -= a * p.fy[i];
    p.vz[i] -= a * p.fz[i];
    if (rotation) {
      const double b = h * ParticleStore::inverse_inertia_of(p.mass[i], p.radius[i]);
      p.wx[i] -= b * p.tx[i];
      p.wy[i] -= b * p.ty[i];
      p.wz[i] -= b * p.tz[i];
    }
  }
}

namespace {

// One block of kick_drift, written so that the compiler turns it into vector code: no
// branch in the loop (the cases are template arguments), the arrays through restrict
// pointers, and the largest displacement and the outside flag kept per lane of a chunk
// and reduced at the end. Lane by lane these are the scalar loop's operations, and a
// maximum does not depend on the order it is taken in (a NaN is ignored by both, and is
// caught as outside), so the results are the same bits.
template <bool Kick, bool Drift, bool Rotation>
void kick_drift_block(ParticleStore& p, std::size_t begin, std::size_t end, double dt, const Vec3& box,
                      double& max_d2, bool& outside) {
  constexpr std::size_t C = DriftLanes::width;
  const double h = 0.5 * dt;
  const double lx = box.x(), ly = box.y(), lz = box.z();
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict z = p.z.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict mass = p.mass.data();
  const double* __restrict radius = p.radius.data();
  const double* __restrict x_ref = p.x_ref.data();
  const double* __restrict y_ref = p.y_ref.data();
  const double* __restrict z_ref = p.z_ref.data();
  DriftLanes lanes;
  for (std::size_t s = begin; s < end; s += C) {
    const std::size_t n = std::min(C, end - s);
    // The arrays are distinct (GCC honours restrict on parameters, not on these locals).
#pragma GCC ivdep
    for (std::size_t c = 0; c < n; ++c) {
      const std::size_t i = s + c;
      if constexpr (Kick) {
        const double a = h * (1.0 / mass[i]);  // ParticleStore::inverse_mass
        vx[i] += a * fx[i];
        vy[i] += a * fy[i];
        vz[i] += a * fz[i];
        if constexpr (Rotation) {
          const double b = h * ParticleStore::inverse_inertia_of(mass[i], radius[i]);
          wx[i] += b * tx[i];
          wy[i] += b * ty[i];
          wz[i] += b * tz[i];
        }
      }
      if constexpr (Drift)
        drift_particle(x[i], y[i], z[i], vx[i], vy[i], vz[i], x_ref[i], y_ref[i], z_ref[i], dt, lx, ly, lz,
                       lanes, c);
    }
  }
  if constexpr (Drift) {
    max_d2 = lanes.max_d2();
    outside = lanes.outside();
  }
}

}  // namespace

void Simulation::kick_drift_impl(bool kick, bool drift) {
  const double dt = scene_.dt;
  const Vec3 box = scene_.box;
  ParticleStore& p = p_;
  auto run = [&]<bool Kick, bool Drift, bool Rotation>() {
    owned_->kick_drift.run(p.size(), particle_block, [&](std::size_t begin, std::size_t end, std::size_t b) {
      double max_d2 = 0.0;
      bool outside = false;
      kick_drift_block<Kick, Drift, Rotation>(p, begin, end, dt, box, max_d2, outside);
      if constexpr (Drift) {
        drift_.max_disp2[b] = max_d2;
        drift_.outside[b] = outside;
      }
    });
  };
  if (kick || drift) dispatch(run, kick, drift, kick && features_.rotation);  // no kick: no spin to update
}

void Simulation::relax_lubrication(double h) {
  lubrication_.relax(h, p_, nb_.pairs, laws_.bridge.c, scene_.box, features_.rotation);
}

void Simulation::check_box_and_rebuild_rule() {
  if (std::any_of(drift_.outside.begin(), drift_.outside.end(), [](auto f) { return f; }))
    check_inside_box(p_, scene_.box, step_ + 1);
  const double max_d2 = *std::max_element(drift_.max_disp2.begin(), drift_.max_disp2.end());
  if (4.0 * max_d2 > scene_.skin * scene_.skin) rebuild();
}

void Simulation::check_overlaps() const {
  check_overlap_limit(pair_out_.overlap, walls_.overlap, scene_.max_overlap, p_, nb_.pairs, step_ + 1);
}

void Simulation::check_gas_fields() const { wetbed::check_gas_fields(gas_->solver(), step_); }

void Simulation::rebuild() { rebuild_impl({}); }

void Simulation::rebuild_reordered(std::span<const std::int32_t> order) {
  std::vector<bool> seen(p_.size(), false);
  bool permutation = order.size() == p_.size();
  for (std::size_t k = 0; permutation && k < order.size(); ++k) {
    const auto q = static_cast<std::size_t>(order[k]);
    permutation = order[k] >= 0 && q < seen.size() && !seen[q];
    if (permutation) seen[q] = true;
  }
  if (!permutation)
    throw std::invalid_argument("Simulation::rebuild_reordered: the order (" + std::to_string(order.size()) +
                                " entries for " + std::to_string(p_.size()) +
                                " particles) is not a permutation of the particles");
  rebuild_impl(order);
}

void Simulation::rebuild_impl(std::span<const std::int32_t> order) {
  // The old list names the particles by their places: a store resized or permuted behind
  // the simulation's back (mutable_particles) would carry spring history to wrong pairs.
  if (!nb_.pairs.offset.empty() &&
      (nb_.pairs.offset.size() != p_.size() + 1 || p_.generation() != nb_.generation))
    throw std::logic_error(
        "Simulation::rebuild: the particle store was resized or reordered "
        "since the pair list was built (use rebuild_reordered)");
  // The live pair state, by stable ids, into the pair forces (dead until the next pair
  // pass), while the old list still names the particles by their places in memory.
  pair_out_.force.resize(std::max(pair_out_.force.size(), nb_.table.size()));
  const std::size_t live = nb_.carry.collect(nb_.table, nb_.pairs, p_.id, pair_out_.force);
  if (!order.empty()) p_.reorder(order);

  equal_ = EqualSpheres::of(p_);  // radii and masses may be set between builds (tests, set-up)
  nb_.grid.bin(p_);
  if (scene_.reorder_every > 0 && nb_.rebuilds % scene_.reorder_every == 0 && !nb_.grid.particles_sorted()) {
    p_.reorder(nb_.grid.cell_particles());
    nb_.grid.bin(p_);
  }
  build_pair_list(p_, nb_.grid, laws_.reach, nb_.pairs, nb_.workspace);
  nb_.generation = p_.generation();

  // Pair k of the new list gets the collected state of its pair of ids, or zero state.
  const std::size_t n_pairs = nb_.pairs.size();
  nb_.carry.sort(p_.index_of_ids(), n_pairs);
  nb_.carried.assign(pair_blocks(), 0);
  for_each_index(pair_blocks(), [&](std::size_t b) {
    const std::size_t begin = pair_block_begin(b), end = pair_block_begin(b + 1);
    std::int64_t carried = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const std::int32_t i = nb_.pairs.first[k], j = nb_.pairs.second[k];
      carried += nb_.carry.find(i, j, p_.id[i], p_.id[j], k);
    }
    nb_.carried[b] = carried;
  });
  nb_.carry.carry(nb_.table);
  nb_.history_lost += static_cast<std::int64_t>(live) - sum_in_order(nb_.carried);

  pair_out_.force.resize(nb_.pairs.size());
  pair_out_.current = false;
  pair_out_.clamps_total += sum_in_order(pair_out_.clamps);
  pair_out_.clamps.assign(pair_blocks(), 0);
  pair_out_.live.assign(pair_blocks(), 0);
  pair_out_.overlap.assign(pair_blocks(), WorstOverlap{});
  if (features_.wet) {
    for (const BridgeTally& t : pair_out_.tally) pair_out_.tally_total += t;
    pair_out_.tally_total.alive = 0;  // a count at one instant, not a total
    pair_out_.tally.assign(pair_blocks(), BridgeTally{});
  }
  std::copy(p_.x.begin(), p_.x.end(), p_.x_ref.begin());
  std::copy(p_.y.begin(), p_.y.end(), p_.y_ref.begin());
  std::copy(p_.z.begin(), p_.z.end(), p_.z_ref.begin());
  walls_.full_sweep = true;
  ++nb_.rebuilds;
}

double Simulation::weight() const {
  double m = 0.0;
  for (const double mi : p_.mass) m += mi;
  return m * scene_.gravity.norm();
}

Diagnostics Simulation::diagnostics() {
  Diagnostics d;
  d.step = step_;
  d.time = time();
  const ParticleStore& p = p_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    d.kinetic_energy += 0.5 * p.mass[i] * p.velocity(i).squaredNorm();
    d.rotational_energy += 0.5 / p.inverse_inertia(i) * p.angular_velocity(i).squaredNorm();
  }
  nb_.pairs.for_each([&](std::size_t, std::int32_t i, std::int32_t j) {
    const double overlap = p.radius[i] + p.radius[j] - (p.position(j) - p.position(i)).norm();
    if (overlap > 0.0) {
      ++d.pair_contacts;
      d.max_overlap = std::max(d.max_overlap, overlap);
    }
  });
  const double floor_z = scene_.floor_vibration.height(time());
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const double q = p.position(i)[a];
      d.max_overlap =
          std::max(d.max_overlap, p.radius[i] - std::min(q - (a == 2 ? floor_z : 0.0), scene_.box[a] - q));
    }
  d.wall_contacts = sum_in_order(walls_.contacts);
  d.floor_force = sum_in_order(walls_.floor_force);
  const double g = scene_.gravity.norm();
  Vec3 wall_force = Vec3::Zero();
  for (const Vec3& f : walls_.force) wall_force += f;
  d.wall_support = g > 0.0 ? -wall_force.dot(scene_.gravity) / g : wall_force.norm();
  std::vector<double> heights(p.z.begin(), p.z.end());
  if (!heights.empty()) {
    const std::size_t q = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(heights.size()))) - 1;
    std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(q), heights.end());
    d.bed_height = heights[q];
  }
  d.rebuilds = nb_.rebuilds;
  d.normal_force_clamps =
      pair_out_.clamps_total + sum_in_order(pair_out_.clamps) + sum_in_order(walls_.clamps);
  d.history_lost = nb_.history_lost;
  d.wet = features_.wet;
  if (features_.wet) {
    BridgeTally pairs = pair_out_.tally_total, walls;
    for (const BridgeTally& t : pair_out_.tally) pairs += t;
    for (const BridgeTally& t : walls_.tally) walls += t;
    d.bridges = pairs.alive;
    d.wall_bridges = walls.alive;
    d.bridges_formed = pairs.formed + walls.formed;
    d.bridges_ruptured = pairs.ruptured + walls.ruptured;
    d.bridge_evaluations = pairs.evaluations + walls.evaluations;
    d.h_min_clamps = pairs.h_min_clamps + walls.h_min_clamps;
    d.capillary_work = pairs.capillary_work + walls.capillary_work;
    d.viscous_work = pairs.viscous_work + walls.viscous_work + lubrication_.work();
  }
  if (gas_) {
    const GasReport& r = gas_->report();
    d.gas = true;
    d.gas_steps = r.steps;
    d.superficial_velocity = r.superficial_velocity;
    d.pressure_drop = r.pressure_drop;
    d.face_pressure_drop = r.face_pressure_drop;
    d.momentum_iterations = r.solve.momentum_iterations;
    d.momentum_residual = r.solve.momentum_residual;
    d.pressure_iterations = r.solve.pressure_iterations;
    d.pressure_residual = r.solve.pressure_residual;
    d.mass_residual = r.solve.mass_residual;
    d.gas_cfl = r.solve.cfl;
    d.gas_cfl_substepped = r.cfl_substepped;
    d.gas_solves = r.solves;
    d.min_void_fraction = r.min_eps;
    d.void_fraction_clamps = r.eps_clamps;
    d.drag_on_particles_z = r.drag_on_particles.z();
    const double scale = r.drag_on_particles.norm();
    d.drag_imbalance = scale > 0.0 ? (r.drag_on_particles - r.drag_on_gas).norm() / scale : 0.0;
  }
  return d;
}

std::vector<std::int32_t> Simulation::bridge_counts() const {
  std::vector<std::int32_t> count(p_.size(), 0);
  if (!features_.wet) return count;
  nb_.pairs.for_each([&](std::size_t k, std::int32_t i, std::int32_t j) {
    if (nb_.table.flags[k] & pair_flag::bridge) {
      ++count[i];
      ++count[j];
    }
  });
  if (!p_.wall_bridge.empty())
    for (std::size_t i = 0; i < p_.size(); ++i)
      count[i] += std::popcount(static_cast<std::uint32_t>(p_.wall_bridge[i]));
  return count;
}

std::size_t Simulation::bridge_state_bytes() const {
  return p_.wall_bridge.size() * sizeof(std::int32_t) + pair_out_.tally.size() * sizeof(BridgeTally) +
         walls_.tally.size() * sizeof(BridgeTally);
}

std::vector<std::pair<std::string, std::size_t>> Simulation::memory_breakdown() const {
  std::vector<std::pair<std::string, std::size_t>> parts;
  std::size_t bytes = 0;
  auto add = [&](const auto& v) {
    bytes += v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type);
  };
  auto part = [&](const char* name) {
    parts.emplace_back(name, bytes);
    bytes = 0;
  };
  const_cast<ParticleStore&>(p_).for_each_array([&](const auto& a) { add(a); });
  part("particles");
  add(nb_.pairs.second);
  add(nb_.pairs.offset);
  add(nb_.pairs.rev_offset);
  add(nb_.pairs.rev_pair);
  add(nb_.pairs.first);
  part("pair list");
  for (const auto& b : nb_.workspace.block_partners) add(b);
  part("pair list workspace");
  bytes += nb_.table.memory_bytes() + nb_.carry.memory_bytes();
  part("pair table");
  add(pair_out_.force);
  add(pair_out_.live_particle);
  for (const auto& b : pair_out_.live_pairs) add(b);
  add(pair_out_.by_second);
  add(pair_out_.by_second_start);
  part("pair forces");
  add(lubrication_.normal());
  add(lubrication_.tangential());
  part("lubrication");
  bytes += nb_.grid.memory_bytes();
  add(pair_out_.clamps);
  add(pair_out_.live);
  add(pair_out_.overlap);
  add(pair_out_.tally);
  add(nb_.carried);
  part("cell grid and block partials");
  return parts;
}

std::size_t Simulation::memory_bytes() const {
  std::size_t bytes = 0;
  for (const auto& [name, b] : memory_breakdown()) bytes += b;
  return bytes;
}

}  // namespace wetbed

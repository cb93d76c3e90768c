// Checkpoint state of a simulation: what save_state writes and restore_state
// reads back. The list is every member that outlives a step; the scratch of a step (pair
// forces, neighbour workspace, the cell grid binned anew at each rebuild) is left out.
#include <string>

#include "engine/simulation.hpp"

#include "engine/parallel.hpp"

namespace wetbed {

namespace {

void put_tallies(StateArchive& a, const std::string& name, const std::vector<BridgeTally>& t) {
  std::vector<std::int64_t> ints;
  std::vector<double> reals;
  for (const BridgeTally& b : t) {
    ints.insert(ints.end(), {b.formed, b.ruptured, b.alive, b.evaluations, b.h_min_clamps});
    reals.insert(reals.end(), {b.capillary_work, b.viscous_work});
  }
  a.put_ints(name + ".counts", ints);
  a.put_reals(name + ".work", reals);
}

std::vector<BridgeTally> get_tallies(const StateArchive& a, const std::string& name) {
  const std::vector<std::int64_t>& ints = a.int_array(name + ".counts");
  const std::vector<double>& reals = a.real_array(name + ".work");
  if (ints.size() % 5 != 0 || reals.size() * 5 != ints.size() * 2)
    throw StateError("the checkpoint's '" + name + "' tallies are malformed");
  std::vector<BridgeTally> t(ints.size() / 5);
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k].formed = ints[5 * k];
    t[k].ruptured = ints[5 * k + 1];
    t[k].alive = ints[5 * k + 2];
    t[k].evaluations = ints[5 * k + 3];
    t[k].h_min_clamps = ints[5 * k + 4];
    t[k].capillary_work = reals[2 * k];
    t[k].viscous_work = reals[2 * k + 1];
  }
  return t;
}

template <class WorstOverlap>
void put_overlaps(StateArchive& a, const std::string& name, const std::vector<WorstOverlap>& w) {
  std::vector<double> f;
  std::vector<std::int64_t> where;
  for (const auto& o : w) {
    f.push_back(o.fraction);
    where.push_back(o.where);
  }
  a.put_reals(name + ".fraction", f);
  a.put_ints(name + ".where", where);
}

template <class WorstOverlap>
void get_overlaps(const StateArchive& a, const std::string& name, std::vector<WorstOverlap>& w) {
  const std::vector<double>& f = a.real_array(name + ".fraction");
  const std::vector<std::int64_t>& where = a.int_array(name + ".where");
  if (f.size() != where.size()) throw StateError("the checkpoint's '" + name + "' is malformed");
  w.resize(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) {
    w[k].fraction = f[k];
    w[k].where = where[k];
  }
}

ParticleStore particles_from(const StateArchive& a) {
  ParticleStore p;
  // Optional arrays are present in the archive only when the saved run had them.
  if (a.has("particle.wall_bridge")) p.wall_bridge.resize(1);
  if (a.has("particle.gas_fx")) p.gas_fx.resize(1), p.gas_fy.resize(1), p.gas_fz.resize(1);
  p.for_each_named_array([&](const char* name, auto& array) {
    using T = typename std::decay_t<decltype(array)>::value_type;
    if constexpr (std::is_floating_point_v<T>) a.get_reals(std::string("particle.") + name, array);
    else a.get_ints(std::string("particle.") + name, array);
  });
  const std::size_t n = p.id.size();
  p.for_each_array([&](auto& array) {
    if (array.size() != n) throw StateError("the checkpoint's particle arrays differ in length");
  });
  std::vector<bool> seen(n, false);
  for (const std::int32_t pid : p.id) {
    if (pid < 0 || static_cast<std::size_t>(pid) >= n || seen[static_cast<std::size_t>(pid)])
      throw StateError("the checkpoint's particle ids are not 0..n-1, each once");
    seen[static_cast<std::size_t>(pid)] = true;
  }
  return p;
}

}  // namespace

Simulation::Simulation(const Scene& scene, const StateArchive& state, int threads)
    : Simulation(scene, particles_from(state), threads) {
  restore_from(state);  // a refused state discards the new simulation anyway
}

void Simulation::restore_state(const StateArchive& a) {
  // The strong guarantee: a checkpoint refused part-way (its particles already read, its
  // pair list not) leaves this simulation as it was: its steps to come give the same bytes.
  // The snapshot is this simulation's own state, so restoring it cannot be refused.
  StateArchive before;
  save_state(before);
  try {
    restore_from(a);
  } catch (...) {
    restore_from(before);
    throw;
  }
}

void Simulation::save_state(StateArchive& a) const {
  a.put_int("sim.step", step_);
  a.put_int("sim.rebuilds", nb_.rebuilds);
  a.put_int("sim.history_lost", nb_.history_lost);
  a.put_int("sim.pair_clamps_total", pair_out_.clamps_total);
  a.put_int("sim.next_gas_step", next_gas_step_);
  a.put_real("sim.implicit_viscous_work", lubrication_.work());
  a.put_int("sim.particles", static_cast<std::int64_t>(p_.size()));
  a.put_int("sim.wet", features_.wet);

  ParticleStore& p = const_cast<ParticleStore&>(p_);  // for_each_named_array is not const
  p.for_each_named_array([&](const char* name, const auto& array) {
    using T = typename std::decay_t<decltype(array)>::value_type;
    if constexpr (std::is_floating_point_v<T>) a.put_reals(std::string("particle.") + name, array);
    else a.put_ints(std::string("particle.") + name, array);
  });

  a.put_ints("pairs.second", nb_.pairs.second);
  a.put_ints("pairs.offset", nb_.pairs.offset);
  a.put_ints("pairs.rev_offset", nb_.pairs.rev_offset);
  a.put_ints("pairs.rev_pair", nb_.pairs.rev_pair);

  // The pair state, entry k for pair k, with each pair's key (of the ids; a check when
  // it is read back).
  std::vector<std::int64_t> keys(nb_.pairs.size());
  nb_.pairs.for_each([&](std::size_t k, std::int32_t i, std::int32_t j) {
    keys[k] = static_cast<std::int64_t>(PairTable::key(p.id[i], p.id[j]));
  });
  a.put_ints("table.keys", keys);
  a.put_reals("table.spring_x", nb_.table.spring_x);
  a.put_reals("table.spring_y", nb_.table.spring_y);
  a.put_reals("table.spring_z", nb_.table.spring_z);
  a.put_ints("table.flags", nb_.table.flags);

  a.put_reals("block.max_disp2", drift_.max_disp2);
  a.put_ints("block.outside", drift_.outside);
  a.put_ints("block.pair_clamps", pair_out_.clamps);
  a.put_ints("block.wall_clamps", walls_.clamps);
  a.put_reals("block.floor_force", walls_.floor_force);
  std::vector<double> wf;
  for (const Vec3& f : walls_.force) wf.insert(wf.end(), {f.x(), f.y(), f.z()});
  a.put_reals("block.wall_force", wf);
  a.put_ints("block.wall_contacts", walls_.contacts);
  put_overlaps(a, "block.pair_overlap", pair_out_.overlap);
  put_overlaps(a, "block.wall_overlap", walls_.overlap);
  put_tallies(a, "tally.pair", pair_out_.tally);
  put_tallies(a, "tally.wall", walls_.tally);
  put_tallies(a, "tally.pair_total", {pair_out_.tally_total});
  a.put_reals("lubrication.cn", lubrication_.normal());
  a.put_reals("lubrication.ct", lubrication_.tangential());
  if (gas_) gas_->save_state(a);
}

void Simulation::restore_from(const StateArchive& a) {
  if (a.integer("sim.particles") != static_cast<std::int64_t>(p_.size()))
    throw StateError("the checkpoint holds " + std::to_string(a.integer("sim.particles")) +
                     " particles where the case has " + std::to_string(p_.size()));
  if ((gas_ != nullptr) != a.has("gas.eps"))
    throw StateError(gas_ ? "the checkpoint has no gas state but the case has gas"
                          : "the checkpoint has gas state but the case has none");
  if (p_.wall_bridge.empty() == a.has("particle.wall_bridge"))
    throw StateError("the checkpoint and the case differ in their wall bridges");
  if (a.integer("sim.wet") != static_cast<std::int64_t>(features_.wet))
    throw StateError("the checkpoint and the case differ in their liquid (wet or dry)");
  p_ = particles_from(a);
  p_.rebuild_id_index();
  equal_ = EqualSpheres::of(p_);
  step_ = a.integer("sim.step");
  nb_.rebuilds = a.integer("sim.rebuilds");
  nb_.history_lost = a.integer("sim.history_lost");
  pair_out_.clamps_total = a.integer("sim.pair_clamps_total");
  next_gas_step_ = a.integer("sim.next_gas_step");
  lubrication_.mutable_work() = a.real("sim.implicit_viscous_work");

  restore_pairs(a);
  restore_partials(a);
  if (gas_) gas_->restore_state(a);
}

// The pair list and the pair table, each checked against the particles.
void Simulation::restore_pairs(const StateArchive& a) {
  a.get_ints("pairs.second", nb_.pairs.second);
  a.get_ints("pairs.offset", nb_.pairs.offset);
  a.get_ints("pairs.rev_offset", nb_.pairs.rev_offset);
  a.get_ints("pairs.rev_pair", nb_.pairs.rev_pair);
  const auto n = static_cast<std::int32_t>(p_.size());
  const std::vector<std::int32_t>& off = nb_.pairs.offset;
  bool offsets_ok = off.size() == p_.size() + 1 && off.front() == 0 &&
                    off.back() == static_cast<std::int32_t>(nb_.pairs.size());
  for (std::size_t i = 0; offsets_ok && i + 1 < off.size(); ++i) offsets_ok = off[i] <= off[i + 1];
  if (!offsets_ok) throw StateError("the checkpoint's pair list is malformed (pairs.offset)");
  // Older checkpoints wrote the first members: they must be what the offsets say (the
  // list derives them, index_first_members).
  if (a.has("pairs.first")) {
    std::vector<std::int32_t> first;
    a.get_ints("pairs.first", first);
    bool same = first.size() == nb_.pairs.size();
    nb_.pairs.for_each([&](std::size_t k, std::int32_t i, std::int32_t) { same = same && first[k] == i; });
    if (!same) throw StateError("the checkpoint's pair list is malformed (pairs.first)");
  }
  // Pair k's state is in table slot k (checkpoints before the slot index was dropped
  // wrote it, always the identity).
  if (a.has("pairs.slot")) {
    std::vector<std::int32_t> slot;
    a.get_ints("pairs.slot", slot);
    for (std::size_t k = 0; k < slot.size(); ++k)
      if (slot[k] != static_cast<std::int32_t>(k))
        throw StateError("the checkpoint's pair table is not in pair-list order");
  }

  std::vector<PairTable::Key> keys;
  a.get_ints("table.keys", keys);
  if (keys.size() != nb_.pairs.size()) throw StateError("the checkpoint's pair table is malformed");
  nb_.pairs.for_each([&](std::size_t k, std::int32_t i, std::int32_t j) {
    if (j < 0 || j >= n || i == j)
      throw StateError("the checkpoint's pair list names a particle that is not there");
    if (keys[k] != PairTable::key(p_.id[i], p_.id[j]))
      throw StateError("the checkpoint's pair table does not match its pair list (entry " +
                       std::to_string(k) + ")");
  });
  // The reverse index follows from the second members: rebuilt, and the stored one must
  // be it.
  const std::vector<std::int32_t> rev_offset = nb_.pairs.rev_offset, rev_pair = nb_.pairs.rev_pair;
  index_second_members(p_.size(), nb_.pairs);
  index_first_members(nb_.pairs);
  if (rev_offset != nb_.pairs.rev_offset || rev_pair != nb_.pairs.rev_pair)
    throw StateError("the checkpoint's pair list is malformed (pairs.rev_offset, pairs.rev_pair)");
  nb_.generation = p_.generation();
  nb_.table.resize(keys.size());
  a.get_reals_sized("table.spring_x", nb_.table.spring_x);
  a.get_reals_sized("table.spring_y", nb_.table.spring_y);
  a.get_reals_sized("table.spring_z", nb_.table.spring_z);
  std::vector<std::int64_t> flags = a.int_array("table.flags");
  if (flags.size() != keys.size() || keys.size() != nb_.pairs.size())
    throw StateError("the checkpoint's pair table is malformed");
  for (std::size_t s = 0; s < keys.size(); ++s) nb_.table.flags[s] = static_cast<std::uint8_t>(flags[s]);
  pair_out_.force.resize(nb_.pairs.size());
  pair_out_.current = false;
}

// The per-block and per-pair partials of the passes, sized against the blocks.
void Simulation::restore_partials(const StateArchive& a) {
  a.get_reals("block.max_disp2", drift_.max_disp2);
  a.get_ints("block.outside", drift_.outside);
  a.get_ints("block.pair_clamps", pair_out_.clamps);
  a.get_ints("block.wall_clamps", walls_.clamps);
  a.get_reals("block.floor_force", walls_.floor_force);
  const std::vector<double>& wf = a.real_array("block.wall_force");
  walls_.force.resize(wf.size() / 3);
  for (std::size_t b = 0; b < walls_.force.size(); ++b)
    walls_.force[b] = Vec3(wf[3 * b], wf[3 * b + 1], wf[3 * b + 2]);
  a.get_ints("block.wall_contacts", walls_.contacts);
  get_overlaps(a, "block.pair_overlap", pair_out_.overlap);
  get_overlaps(a, "block.wall_overlap", walls_.overlap);
  pair_out_.tally = get_tallies(a, "tally.pair");
  walls_.tally = get_tallies(a, "tally.wall");
  const std::vector<BridgeTally> total = get_tallies(a, "tally.pair_total");
  if (total.size() != 1) throw StateError("the checkpoint's bridge tally is malformed");
  pair_out_.tally_total = total[0];
  a.get_reals("lubrication.cn", lubrication_.normal());
  a.get_reals("lubrication.ct", lubrication_.tangential());
  // Per-block partials and per-pair coefficients are indexed without checks in the passes.
  const std::size_t n_pair_blocks = pair_blocks();
  // A checkpoint whose pair blocks were cut otherwise (by 2048 pairs, before the pair
  // blocks followed the particle blocks) gives its blocks' sums to block 0: every total
  // stays the same, and each block's own part starts again at the next pair pass.
  const std::size_t saved_pair_blocks = pair_out_.clamps.size();
  if (saved_pair_blocks != n_pair_blocks && pair_out_.overlap.size() == saved_pair_blocks &&
      (!features_.wet || pair_out_.tally.size() == saved_pair_blocks) && n_pair_blocks > 0) {
    const std::int64_t clamps = sum_in_order(pair_out_.clamps);
    WorstOverlap worst;
    for (const WorstOverlap& w : pair_out_.overlap)
      if (w.fraction > worst.fraction) worst = w;
    pair_out_.clamps.assign(n_pair_blocks, 0);
    pair_out_.clamps[0] = clamps;
    pair_out_.overlap.assign(n_pair_blocks, WorstOverlap{});
    pair_out_.overlap[0] = worst;
    if (features_.wet) {
      const BridgeTally tally = sum_in_order(pair_out_.tally);
      pair_out_.tally.assign(n_pair_blocks, BridgeTally{});
      pair_out_.tally[0] = tally;
    }
  }
  const std::size_t particle_blocks = block_count(p_.size(), particle_block);
  const bool blocks_ok =
      pair_out_.clamps.size() == n_pair_blocks && pair_out_.overlap.size() == n_pair_blocks &&
      (!features_.wet || pair_out_.tally.size() == n_pair_blocks) &&
      drift_.max_disp2.size() == particle_blocks && drift_.outside.size() == particle_blocks &&
      walls_.clamps.size() == particle_blocks && walls_.floor_force.size() == particle_blocks &&
      walls_.force.size() == particle_blocks && walls_.contacts.size() == particle_blocks &&
      walls_.overlap.size() == particle_blocks &&
      (p_.wall_bridge.empty() || walls_.tally.size() == particle_blocks) &&
      (features_.implicit_lubrication
           ? lubrication_.normal().size() == nb_.pairs.size()
           : lubrication_.normal().empty() || lubrication_.normal().size() == nb_.pairs.size()) &&
      (lubrication_.tangential().empty() || lubrication_.tangential().size() == nb_.pairs.size()) &&
      lubrication_.normal().size() == lubrication_.tangential().size();
  if (!blocks_ok)
    throw StateError("the checkpoint's per-block or per-pair partials do not fit its particles and pairs");
}

void GasCoupling::save_state(StateArchive& a) const {
  const GasSolver& g = solver_;
  a.put_reals("gas.eps", g.eps);
  a.put_reals("gas.eps_old", g.eps_old);
  a.put_reals("gas.p", g.p);
  for (int d = 0; d < 3; ++d) {
    const std::string s = std::to_string(d);
    a.put_reals("gas.u" + s, g.u[d]);
    a.put_reals("gas.drag_a" + s, g.drag_a[d]);
    a.put_reals("gas.drag_b" + s, g.drag_b[d]);
    a.put_reals("gas.grad_p" + s, g.grad_p[d]);
  }
  a.put_reals("gas.c_p", c_p_);
  a.put_reals("gas.eps_p", eps_p_);
  a.put_reals("gas.solid_volume", solid_volume_);
  const GasReport& r = report_;
  a.put_ints("gas.report.ints",
             std::vector<std::int64_t>{r.solve.momentum_iterations, r.solve.pressure_iterations,
                                       r.solve.converged, r.eps_clamps, r.steps, started_});
  a.put_reals(
      "gas.report.reals",
      std::vector<double>{r.solve.momentum_residual, r.solve.pressure_residual, r.solve.mass_residual,
                          r.solve.cfl, r.time, r.superficial_velocity, r.pressure_drop, r.min_eps, r.max_eps,
                          r.drag_on_particles.x(), r.drag_on_particles.y(), r.drag_on_particles.z(),
                          r.drag_on_gas.x(), r.drag_on_gas.y(), r.drag_on_gas.z()});
  a.put_ints("gas.report.cfl", std::vector<std::int64_t>{r.cfl_substepped, r.solves, r.last_substeps});
}

void GasCoupling::restore_state(const StateArchive& a) {
  GasSolver& g = solver_;
  a.get_reals_sized("gas.eps", g.eps);
  a.get_reals_sized("gas.eps_old", g.eps_old);
  a.get_reals_sized("gas.p", g.p);
  for (int d = 0; d < 3; ++d) {
    const std::string s = std::to_string(d);
    a.get_reals_sized("gas.u" + s, g.u[d]);
    a.get_reals_sized("gas.drag_a" + s, g.drag_a[d]);
    a.get_reals_sized("gas.drag_b" + s, g.drag_b[d]);
    a.get_reals_sized("gas.grad_p" + s, g.grad_p[d]);
  }
  a.get_reals_sized("gas.c_p", c_p_);
  a.get_reals_sized("gas.eps_p", eps_p_);
  a.get_reals_sized("gas.solid_volume", solid_volume_);
  const std::vector<std::int64_t>& ri = a.int_array("gas.report.ints");
  const std::vector<double>& rr = a.real_array("gas.report.reals");
  if (ri.size() != 6 || rr.size() != 15) throw StateError("the checkpoint's gas report is malformed");
  GasReport& r = report_;
  r.solve.momentum_iterations = static_cast<int>(ri[0]);
  r.solve.pressure_iterations = static_cast<int>(ri[1]);
  r.solve.converged = ri[2] != 0;
  r.eps_clamps = ri[3];
  r.steps = ri[4];
  started_ = ri[5] != 0;
  r.solve.momentum_residual = rr[0];
  r.solve.pressure_residual = rr[1];
  r.solve.mass_residual = rr[2];
  r.solve.cfl = rr[3];
  r.time = rr[4];
  r.superficial_velocity = rr[5];
  r.pressure_drop = rr[6];
  r.face_pressure_drop = g.face_pressure_drop();  // a function of the restored pressure
  r.min_eps = rr[7];
  r.max_eps = rr[8];
  r.drag_on_particles = Vec3(rr[9], rr[10], rr[11]);
  r.drag_on_gas = Vec3(rr[12], rr[13], rr[14]);
  // Checkpoints written before the CFL limit have no counters: every step one solve.
  if (a.has("gas.report.cfl")) {
    const std::vector<std::int64_t>& rc = a.int_array("gas.report.cfl");
    if (rc.size() != 3) throw StateError("the checkpoint's gas CFL counters are malformed");
    r.cfl_substepped = rc[0];
    r.solves = rc[1];
    r.last_substeps = static_cast<int>(rc[2]);
  } else {
    r.cfl_substepped = 0;
    r.solves = r.steps;
    r.last_substeps = 1;
  }
}

}  // namespace wetbed

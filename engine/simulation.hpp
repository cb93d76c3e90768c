#pragma once
// The state of a run and its step loop (MODEL.md 1, ARCHITECTURE.md "One coupling step").
//
// One step (kick-drift-kick, second order):
//   kick_drift   v += dt/2 F/m, w += dt/2 T/I, x += dt v; tracks the largest
//                displacement since the last neighbour build and checks the box
//   rebuild      when some particle moved more than skin/2
//   pair_pass    contact force of every listed pair, one record per pair
//   gather_kick  per particle, the pair records in a fixed order, walls, gravity;
//                then v += dt/2 F/m, w += dt/2 T/I (and, where nothing comes between
//                them, the next step's kick-drift, the same operations: advance())
// Every pass is blocked deterministically (engine/parallel.hpp), so the same scene gives
// the same bytes for any thread count.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <tbb/task_arena.h>

#include "engine/aligned.hpp"
#include "engine/dem/contact_model.hpp"
#include "engine/dem/pair_list.hpp"
#include "engine/dem/pair_table.hpp"
#include "engine/dem/wall_contact.hpp"
#include "engine/diagnostics.hpp"
#include "engine/gas/gas_coupling.hpp"
#include "engine/liquid/bridge_law.hpp"
#include "engine/liquid/implicit_lubrication.hpp"
#include "engine/parallel.hpp"
#include "engine/scene.hpp"
#include "engine/state/particle_store.hpp"
#include "engine/state/state_archive.hpp"
#include "engine/step_parts.hpp"

namespace wetbed {

// Wall seconds spent in each part of advance(), summed since the simulation was made (or
// since reset_phase_seconds()): where the time of a run goes, for the run's summary and
// the benchmarks' per-part figures. Timing only; no result depends on it.
struct PhaseSeconds {
  double gas = 0.0;         // gas steps (solve, drag, deposition)
  double kick_drift = 0.0;  // first half-kick and drift as a pass of their own (both halves
                            // with implicit lubrication); most steps run them in the gather
  double rebuild = 0.0;     // the box check, the rebuild rule and the rebuilds
  double pair_pass = 0.0;
  double gather = 0.0;       // gather and second half-kick (and the next kick-drift, run ahead)
  double lubrication = 0.0;  // implicit lubrication's relaxations
  double checks = 0.0;       // the overlap guard
  double total() const { return gas + kick_drift + rebuild + pair_pass + gather + lubrication + checks; }
  // (name, seconds) in the order above.
  std::vector<std::pair<const char*, double>> parts() const {
    return {{"gas", gas},       {"kick_drift", kick_drift},   {"rebuild", rebuild}, {"pair_pass", pair_pass},
            {"gather", gather}, {"lubrication", lubrication}, {"checks", checks}};
  }
};

class Simulation {
 public:
  // Places the particles (scene.packing), builds neighbours and the initial forces.
  // threads = 0 uses every core TBB offers.
  explicit Simulation(const Scene& scene, int threads = 0);
  // Starts from given particles instead of the scene's packing (tests, restarts).
  Simulation(const Scene& scene, ParticleStore initial, int threads = 0);
  // Continues a checkpointed run of the same scene (engine/simulation_state.cpp).
  Simulation(const Scene& scene, const StateArchive& state, int threads = 0);

  // Everything that decides the steps to come, bit for bit: particles in their memory
  // order, the pair list and pair table, counters and tallies, lubrication coefficients,
  // the gas. A run restored from it gives the same bytes as one never stopped.
  void save_state(StateArchive& a) const;
  // Replaces the state with a saved one; throws StateError when it does not fit the scene,
  // and then leaves the state as it was (the steps to come give the same bytes).
  void restore_state(const StateArchive& a);

  void advance(std::int64_t steps);
  // Where advance()'s time went (about 0.2 us of clock reads a step).
  const PhaseSeconds& phase_seconds() const { return phase_seconds_; }
  void reset_phase_seconds() { phase_seconds_ = PhaseSeconds{}; }

  Diagnostics diagnostics();
  const Scene& scene() const { return scene_; }
  const ParticleStore& particles() const { return p_; }
  // Direct access for set-up by tests and benchmarks (call refresh_forces() afterwards).
  // Values only: permuting the store goes through rebuild_reordered() (the next rebuild
  // refuses a store resized or reordered here).
  ParticleStore& mutable_particles() { return p_; }
  void refresh_forces();

  std::int64_t step() const { return step_; }
  double time() const { return static_cast<double>(step_) * scene_.dt; }
  const PairList& pairs() const { return nb_.pairs; }
  const PairTable& pair_table() const { return nb_.table; }
  std::int64_t rebuilds() const { return nb_.rebuilds; }
  double weight() const;  // total particle weight, N
  int threads() const { return arena_->max_concurrency(); }
  // Steps from now on run on `threads` threads (0: every core TBB offers). Between steps
  // only, never from inside in_arena(). The results stay the same bits (engine/parallel.hpp).
  void set_threads(int threads);

  // Runs f inside this simulation's thread arena (its thread count).
  template <class F>
  void in_arena(F&& f) {
    arena_->execute(std::forward<F>(f));
  }
  // The passes, public for benchmarks; a normal caller uses advance().
  void kick_drift();
  // Implicit lubrication: every bridge's viscous impulse over h, pair by pair.
  void relax_lubrication(double h);
  // Leaves the pair forces undefined (their memory carries the pair state): pair_pass()
  // must come before gather().
  void rebuild();
  // Permutes the store first (new index k holds what old index order[k] held), then
  // rebuilds: a reordering that the pair state survives (tests scramble the store so).
  void rebuild_reordered(std::span<const std::int32_t> order);
  void pair_pass(double spring_dt);
  // The pair pass runs the contact law as vector code (engine/dem/contact_lanes.hpp) unless
  // this is off; off, it is the scalar law pair by pair, which the vector code matches to
  // the bit (a reference for tests and for A/B benchmarks in one binary).
  void set_vector_pair_pass(bool on) { vector_pair_pass_ = on; }
  // The vector pass takes the bridges of equal spheres chunk by chunk as vector code
  // (engine/liquid/bridge_lanes.hpp) unless this is off; off, pair by pair in its epilogue.
  // The same bits either way (for tests and A/B benchmarks in one binary).
  void set_bridge_lanes(bool on) { bridge_lanes_ = on; }
  // How the vector pass screens its listed pairs for reach (ContactLaneArgs::few_within):
  // with a branch in a block where few were within reach at its last pass, else without
  // (automatic, the default), or one form everywhere. The same bits in every mode (for
  // tests and A/B benchmarks in one binary).
  enum class ScreenMode { automatic, branch, no_branch };
  void set_screen_mode(ScreenMode m) { screen_mode_ = m; }
  // The vector pass's blocks of pairs screened so far with the branch, and in all.
  std::int64_t branch_screens() const { return sum_in_order(pair_out_.branch_screens); }
  std::int64_t block_screens() const { return sum_in_order(pair_out_.screens); }
  // advance() runs a step's kick-drift inside the last step's gather where nothing comes
  // between them (one pass a step fewer) unless this is off; the same bits either way (for
  // tests and A/B benchmarks in one binary).
  void set_drift_ahead(bool on) { drift_ahead_ = on; }
  // Steps whose kick-drift ran in the last step's gather, since the simulation was made.
  std::int64_t drift_ahead_steps() const { return drift_ahead_steps_; }
  // How the gather reads the pair forces. sparse: it adds the live pairs (touching or
  // bridged) pair by pair from the pair pass's lists of them (which the pass makes where
  // the pass before found few, or always in this mode). dense: each particle with a live
  // pair reads every pair of its list; the others skip their lists. automatic (the
  // default): sparse when under a quarter of the listed pairs are live and the pass listed
  // them, else dense. reference reads every pair of every particle (for tests). The same
  // bits in every mode.
  enum class GatherMode { automatic, sparse, dense, reference };
  void set_gather_mode(GatherMode m) { gather_mode_ = m; }
  // Whether the last gather skipped the dead pairs.
  bool last_gather_sparse() const { return last_gather_sparse_; }
  // Whether the vector pair pass requests the second members' state ahead of its screen
  // (ContactLaneArgs::fetch_ahead): by default (automatic) for beds of at least
  // fetch_ahead_min_particles, whose state outgrows the caches; on and off for tests and
  // for A/B benchmarks in one binary. The same bits in every mode. The threshold lies
  // between the beds measured: at 1e4 particles (about 5 MB of state, in
  // the caches) the requests cost the 1-thread protocol bed 1-8 %; at 1e5 (50 MB) they
  // make the pair pass 1.05 x faster, at 1e6 1.13-1.15 x.
  enum class FetchAhead { automatic, on, off };
  void set_fetch_ahead(FetchAhead m) { fetch_ahead_ = m; }
  bool fetch_ahead_active() const;
  static constexpr std::size_t fetch_ahead_min_particles = 50000;
  void gather(bool kick);

  bool wet() const { return features_.wet; }
  // The gas phase, or nullptr for a scene without gas.
  const GasCoupling* gas() const { return gas_.get(); }
  // One gas step with the particles as they are (advance() calls it every
  // scene.gas.substeps particle steps; tests of frozen beds call it directly).
  void gas_step();
  // Liquid bridges (pairs and walls) of each particle, by index. Wet scenes only.
  std::vector<std::int32_t> bridge_counts() const;
  // Bytes of bridge state held (wall-bridge flags; pair bridges share the PairTable's
  // flag byte): 0 for a dry scene.
  std::size_t bridge_state_bytes() const;
  // Bytes the particle phase holds (array capacities: particles, pair list and its
  // workspace, pair table, pair forces, lubrication coefficients, cell grid, per-block
  // partials); the gas and the outputs are not included.
  std::size_t memory_bytes() const;
  // The same by part (name, bytes), in a fixed order.
  std::vector<std::pair<std::string, std::size_t>> memory_breakdown() const;

 private:
  void initialise();
  void rebuild_impl(std::span<const std::int32_t> order);
  void kick_drift_impl(bool kick, bool drift);
  // The scene's bridge law (engine/liquid/bridge_law.hpp), passed to f: f(laws_.bridge) in
  // a wet scene, f(NoBridge{}) in a dry one.
  template <class F>
  void with_bridge_law(F&& f) const {
    if (features_.wet) f(laws_.bridge);
    else f(NoBridge{});
  }
  template <class Bridge>
  void pair_pass_impl(double spring_dt, const Bridge& bridge);
  template <class Bridge>
  void vector_pair_pass(double spring_dt, const Bridge& bridge);
  template <bool WallBridges, bool WithGas, bool Sparse>
  void gather_impl(bool kick, bool marked, bool drift_ahead);
  // gather(kick), and with drift_ahead the next step's kick-drift after each chunk's kick
  // (advance() only: the state is then a half-kick and a drift past the step).
  void gather_pass(bool kick, bool drift_ahead);
  struct GatherSetup;
  GatherSetup gather_setup(bool kick, bool wall_bridges, bool drift_ahead);
  struct MarkLive {
    std::uint8_t* live;
    void operator()(std::int32_t i) const {
      std::atomic_ref<std::uint8_t>(live[i]).store(1, std::memory_order_relaxed);
    }
  };
  MarkLive start_marking_live_particles();
  std::vector<std::int32_t>* live_list(std::size_t b);
  // Whether pair block b (of `pairs` listed pairs) screens with the branch on reach this
  // pass (ScreenMode); counts the choice.
  bool screen_with_branch(std::size_t b, std::size_t pairs);
  void restore_from(const StateArchive& a);  // restore_state without the rollback
  void restore_pairs(const StateArchive& a);
  void restore_partials(const StateArchive& a);
  void check_box_and_rebuild_rule();
  void check_overlaps() const;  // the max_overlap guard, after the force passes
  void undo_drift_ahead();
  void check_gas_fields() const;

  static constexpr std::size_t particle_block = 512;  // particles per parallel block
  // Pair blocks follow the particle blocks: pair block b holds the listed pairs whose
  // first member is in particle block b, so that a core running a particle block's pairs,
  // gather and kick-drift writes and reads the same particles' data.
  std::size_t pair_blocks() const {
    return nb_.pairs.offset.empty() ? 0 : block_count(nb_.pairs.offset.size() - 1, particle_block);
  }
  std::size_t pair_block_begin(std::size_t b) const {
    return static_cast<std::size_t>(
        nb_.pairs.offset[std::min(nb_.pairs.offset.size() - 1, b * particle_block)]);
  }

  Scene scene_;
  std::unique_ptr<tbb::task_arena> arena_;
  // The step's loops, each core keeping its run of blocks from step to step.
  struct Owned {
    OwnedBlocks pairs, gather, kick_drift;
  };
  std::unique_ptr<Owned> owned_ = std::make_unique<Owned>();
  ParticleStore p_;
  Features features_;
  Laws laws_;
  EqualSpheres equal_;  // of the particles at the last rebuild
  // How the passes run (the same bits in every setting).
  bool vector_pair_pass_ = true;
  bool bridge_lanes_ = true;
  bool drift_ahead_ = true;
  std::int64_t drift_ahead_steps_ = 0;
  GatherMode gather_mode_ = GatherMode::automatic;
  ScreenMode screen_mode_ = ScreenMode::automatic;
  bool last_gather_sparse_ = false;
  FetchAhead fetch_ahead_ = FetchAhead::automatic;

  std::int64_t step_ = 0;
  PhaseSeconds phase_seconds_;
  // The state of each pass (engine/step_parts.hpp).
  Neighbours nb_;
  PairPassOutput pair_out_;
  WallPartials walls_;
  DriftPartials drift_;
  ImplicitLubrication lubrication_;
  // Scenes with gas only.
  std::unique_ptr<GasCoupling> gas_;
  std::int64_t next_gas_step_ = 0;  // particle step at which the next gas step runs
};

}  // namespace wetbed

#pragma once
// The state of a step, by the pass that owns it (engine/simulation.hpp: Simulation holds
// one of each). Per-block partials have one entry per fixed block of pairs or particles
// and are summed in block order, so that no figure depends on the thread count.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/aligned.hpp"
#include "engine/dem/cell_grid.hpp"
#include "engine/dem/contact_model.hpp"
#include "engine/dem/pair_list.hpp"
#include "engine/dem/pair_table.hpp"
#include "engine/dem/wall_contact.hpp"
#include "engine/liquid/bridge_law.hpp"
#include "engine/liquid/bridge_tally.hpp"

namespace wetbed {

// What the scene asks of the step, chosen once at set-up: the passes are compiled for
// these (engine/dispatch.hpp). Equal spheres are not here: the radii and masses may change
// between rebuilds, so EqualSpheres is found again at each.
struct Features {
  bool wet = false;                   // liquid bridges (V* > 0)
  bool wall_bridges = false;          // particle-wall bridges too
  bool gas = false;                   // the coupled gas solver
  bool rotation = true;               // angular velocities integrated
  bool implicit_lubrication = false;  // viscous bridge forces by ImplicitLubrication
};

// The force laws of a scene, and how far past contact they reach.
struct Laws {
  ContactConstants pp, pw;  // particle-particle, particle-wall contact
  LiquidBridges bridge;     // wet scenes (a dry one's passes use NoBridge)
  double reach = 0.0;       // pair-list cut-off beyond contact: the bridge law's reach + skin, m
};

// The rebuild's: cell grid, pair list and the pair table that carries each listed pair's
// spring and flags across rebuilds.
struct Neighbours {
  CellGrid grid;
  PairList pairs;
  std::uint64_t generation = 0;  // the store's generation when `pairs` was built
  PairListWorkspace workspace;
  PairTable table;
  PairCarry carry;  // borrows PairPassOutput::force between a rebuild and the next pair pass
  std::vector<std::int64_t> carried;  // pair states carried at the last rebuild, per block
  std::int64_t rebuilds = 0;
  std::int64_t history_lost = 0;  // live pair states not found again at a rebuild
};

// What the pair pass counted in one block of pairs.
struct PairBlockTally {
  std::int64_t clamps = 0;  // normal forces clamped at 0
  std::int64_t live = 0;    // pairs touching or bridged
  BridgeTally bridges;
  WorstOverlap worst;
};

// The pair pass's: one force record per listed pair, read by the gather, and what the
// pass counted.
struct PairPassOutput {
  AlignedVector<PairForce> force;
  // Whether `force` holds the last pair pass's forces for the current list (a rebuild or a
  // restore leaves it undefined): a pair then zero-flagged has a zero force stored.
  bool current = false;
  std::vector<std::uint8_t> live_particle;  // 1: a member of a live pair (touching or bridged)
  // The live pairs of the last pass, where it listed them (few live pairs: the sparse
  // gather then adds them pair by pair, not reading each particle's list of pairs): per
  // pair block, its live pairs in ascending order (so by first member); and all of them by
  // the chunk of live_chunk particles their second member lies in, ascending within a chunk
  // (by_second[by_second_start[c] .. by_second_start[c + 1]) for chunk c).
  static constexpr std::size_t live_chunk = 64;
  bool lists = false;     // whether the last pass listed them
  bool few_live = false;  // whether under a quarter of the last pass's listed pairs were live
  std::vector<std::vector<std::int32_t>> live_pairs;
  std::vector<std::int32_t> by_second, by_second_start;
  // Per pair block.
  std::vector<std::int64_t> clamps;  // normal forces clamped at 0, since the last rebuild
  std::vector<std::int64_t> live;    // live pairs, last pass
  // Pairs within reach at the block's last pass (-1: none yet), kept across rebuilds: the
  // vector pass's guess of the screen's form (ContactLaneArgs::few_within). Speed only.
  std::vector<std::int64_t> within;
  std::vector<std::int64_t> screens, branch_screens;  // the block's passes, those with the branch
  std::vector<WorstOverlap> overlap;
  std::vector<BridgeTally> tally;  // wet scenes
  // The blocks' totals before the last rebuild (which changes the blocks).
  std::int64_t clamps_total = 0;
  BridgeTally tally_total;

  // by_second from live_pairs, for `particles` particles, second members `second`.
  void index_by_second(std::span<const std::int32_t> second, std::size_t particles);

  void store(std::size_t b, const PairBlockTally& t, bool wet) {
    clamps[b] += t.clamps;
    live[b] = t.live;
    overlap[b] = t.worst;
    if (wet) tally[b].add_step(t.bridges);
  }
};

// The gather's wall contacts, per particle block.
struct WallPartials {
  std::vector<double> floor_force;
  std::vector<Vec3> force;
  std::vector<std::int32_t> contacts;
  std::vector<WorstOverlap> overlap;
  std::vector<std::int64_t> clamps;  // since t = 0
  std::vector<BridgeTally> tally;    // wet scenes with wall bridges
  // The gathers zero the wall springs of particles off a wall only within a band of it
  // (where a particle lands on the step it leaves a contact); the first gather after a
  // rebuild, which follows any step that moved a particle further, zeroes them all.
  bool full_sweep = true;

  void store(std::size_t b, const WallTally& t, bool bridges) {
    floor_force[b] = t.floor_force;
    force[b] = t.force;
    contacts[b] = t.contacts;
    overlap[b] = t.worst;
    clamps[b] += t.clamps;
    if (bridges) tally[b].add_step(t.bridges);
  }
};

// Kick-drift's, per particle block: the largest squared displacement since the last
// rebuild, and whether a particle left the box (or became non-finite).
struct DriftPartials {
  std::vector<double> max_disp2;
  std::vector<std::uint8_t> outside;
};

}  // namespace wetbed

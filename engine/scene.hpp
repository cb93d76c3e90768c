#pragma once
// The fully resolved description of a run: every number the engine needs, in SI units,
// already validated by the case reader (io/case_file). The engine never reads files.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kernels/vec.hpp"

namespace wetbed {

struct Material {
  double normal_stiffness = 800.0;      // k_n, N/m
  double tangential_stiffness = 229.0;  // k_t, N/m
  double restitution = 0.97;            // e, -
  double friction = 0.10;               // mu_s, -
};

enum class PackingMethod {
  Random,   // random non-overlapping insertion in the region
  Lattice,  // simple cubic lattice in the region
  File,     // a snapshot of an earlier run (io/ loads it; e.g. the settled bed)
};

struct Packing {
  PackingMethod method = PackingMethod::Random;
  Vec3 region_min = Vec3::Zero();  // region the particle centres are placed in, m
  Vec3 region_max = Vec3::Zero();
  double lattice_spacing = 0.0;  // simple cubic lattice pitch, m (lattice only)
  double initial_speed = 0.0;    // velocity components uniform in +-initial_speed, m/s
  std::uint64_t seed = 1;
  std::string file;            // File: the run's .h5 (resolved path)
  std::int64_t snapshot = -1;  // File: snapshot index, negative counts from the end
  // Tags for the mixing index (MODEL.md 5): at t = 0, particles whose centre lies above
  // the median height are tagged 1, the rest 0. Off: every tag stays 0.
  bool tag_by_median_height = true;
};

// The liquid of a wet scene (MODEL.md 2). Every particle carries V* V_p of liquid, spread
// as 12 half-bridges.
enum class BridgeFormation {
  Paper,    // a bridge acts whenever H < H_cr (the paper's assumption iii)
  Contact,  // forms when the pair touches, lives until H > H_cr (hysteresis)
};
enum class LubricationRadius {
  Paper,    // eq. 17, 18 with the bridge radius R (MODEL.md 2, the paper's letter)
  Reduced,  // with R* = R_i R_j/(R_i + R_j), as LIGGGHTS, MercuryDPM, MUSEN
};

struct Liquid {
  double relative_volume = 0.0;     // V*, liquid volume per particle volume; 0 = dry
  double surface_tension = 0.0728;  // gamma, N/m
  double contact_angle = 0.0;       // theta, rad
  double viscosity = 1.0e-3;        // mu_lb, Pa s
  double h_min = 1.0e-5;            // H_min, m: the force laws use max(H, H_min)
  BridgeFormation formation = BridgeFormation::Paper;
  LubricationRadius lubrication_radius = LubricationRadius::Paper;
  bool wall_bridges = true;  // particle-wall bridges (half volume, dry wall)
  // The share of a particle's liquid in each of its half-bridges (MODEL.md 2, 9): a pair
  // bridge holds it of both particles' liquid, a wall bridge of the particle's. The
  // paper's 12 half-bridges per particle by default; LIGGGHTS' 5 % is 0.05.
  double bridge_volume_fraction = 1.0 / 12.0;
  // Lubrication (eq. 17, 18) integrated implicitly: after each half kick, every bridged
  // pair's relative velocity (normal and tangential) relaxes by backward Euler,
  // pair by pair in a fixed order (Simulation::relax_lubrication); stable at any step.
  // Off: the viscous forces are explicit and bound the time step (MODEL.md 6).
  bool implicit_lubrication = false;
  // Equal spheres' capillary force and tangential lubrication above H_min from a per-scene
  // table in H (engine/liquid/bridge_table.hpp: within 1e-10 relative of the formulas),
  // not from the formulas (roots, a sine, a logarithm per bridge).
  bool bridge_table = false;

  bool wet() const { return relative_volume > 0.0; }
};

// The gas phase (MODEL.md 3, 4). A scene without gas builds no grid and runs no coupling.
enum class DragLaw {
  Paper,  // eq. 22: Ergun below eps = 0.8, Wen-Yu above (discontinuous)
  Blend,  // Huilin-Gidaspow arctan blend of the same two branches
};
enum class VoidFraction {
  Trilinear,  // cloud-in-cell from the centre, folded back at walls
  Centroid,   // all of a particle in the cell holding its centre
};
enum class GasSolverKind { Auto, Cholesky, ConjugateGradient };

struct Gas {
  bool enabled = false;
  int cells[3] = {0, 0, 0};   // MAC grid cells along x, y, z
  double density = 1.205;     // rho_g, kg/m^3
  double viscosity = 1.8e-5;  // mu_g, Pa s
  double dt = 1e-4;           // gas step, s: a whole multiple of the particle step
  // Superficial inflow velocity at the bottom, piecewise linear in time through these
  // (t, U) points and constant beyond the ends; one point = constant U.
  std::vector<std::pair<double, double>> inflow{{0.0, 0.0}};
  bool free_slip_y = false;  // walls of the thin (y) direction free-slip, else no-slip
  DragLaw drag = DragLaw::Paper;
  VoidFraction void_fraction = VoidFraction::Trilinear;
  double eps_min = 0.3;  // void fraction clamp (counted)
  GasSolverKind solver = GasSolverKind::Auto;
  double tolerance = 1e-10;  // relative residual of the iterative solves
  int max_iterations = 2000;
  int substeps = 1;  // particle steps per gas step (resolved)
  // Largest CFL number |u| dt_g / h a gas solve may take (MODEL.md 6): a gas step whose
  // face velocities would carry gas further is solved in equal sub-steps (counted), with
  // the void fraction interpolated between its start and end and the particles given the
  // sub-steps' mean fields. 0 turns the limit off.
  double max_cfl = 0.5;

  double superficial_velocity(double t) const {
    if (inflow.empty()) return 0.0;
    if (t <= inflow.front().first) return inflow.front().second;
    for (std::size_t k = 1; k < inflow.size(); ++k)
      if (t <= inflow[k].first) {
        const auto [t0, u0] = inflow[k - 1];
        const auto [t1, u1] = inflow[k];
        return t1 > t0 ? u0 + (u1 - u0) * (t - t0) / (t1 - t0) : u1;
      }
    return inflow.back().second;
  }
};

// The measurements of a run (MODEL.md 7), taken at every time-series record.
struct Analysis {
  bool enabled = false;
  double average_start = 5.0, average_end = 15.0;            // s, window of the time averages
  std::vector<double> profile_heights{0.010, 0.020, 0.030};  // m (7.6)
  double slab = 2e-3;                                        // m, thickness of a profile slab
  double bin = 2e-3;                   // m, bins across x (profiles) and in x and z (map, 7.7)
  int mixing_cells[3] = {0, 0, 0};     // Lacey sample cells (resolved; the gas grid by default)
  int mixing_min_particles = 5;        // n_min of a sampled cell
  double mixing_plateau = 0.95;        // mixing time: first reaching this fraction of the plateau
  double spectrum_segment = 2.0;       // s, Welch segment of the pressure spectrum (7.3)
  double spectrum_segment_long = 5.0;  // s, the fine spectrum's segment (0.2 Hz bins)
};

// Why the particle time step has the value it has (reported by every run).
enum class TimeStepBound { Explicit, Contact, Viscous };

struct Scene {
  Vec3 box = Vec3::Zero();  // the box spans [0, box] along x, y, z; m
  Vec3 gravity{0.0, 0.0, -9.81};

  int particle_count = 0;
  double diameter = 0.0;  // m
  double density = 0.0;   // kg/m^3
  Material particle_material;
  Material wall_material;
  // The floor (z = 0 wall) oscillating vertically: z_f(t) = A (1 - cos(2 pi (t - t0) / T))
  // from t0 on, at rest before (a smooth start; the floor never goes below z = 0). Dry
  // scenes without gas only (the benchmark protocol "vib").
  struct FloorVibration {
    double amplitude = 0.0, period = 0.0, start = 0.0;  // m, s, s
    bool enabled() const { return amplitude > 0.0 && period > 0.0; }
    double phase(double t) const { return 2.0 * 3.14159265358979323846 * (t - start) / period; }
    double height(double t) const {
      return enabled() && t > start ? amplitude * (1.0 - std::cos(phase(t))) : 0.0;
    }
    double velocity(double t) const {
      return enabled() && t > start ? amplitude * 2.0 * 3.14159265358979323846 / period * std::sin(phase(t))
                                    : 0.0;
    }
  } floor_vibration;
  bool rotation = true;  // integrate angular velocity (spheres always carry it)
  Liquid liquid;         // dry unless liquid.relative_volume > 0
  Gas gas;               // no gas unless gas.enabled
  Analysis analysis;     // off unless analysis.enabled

  Packing packing;

  double duration = 0.0;  // simulated time, s
  double dt = 0.0;        // particle time step, s (resolved)
  TimeStepBound dt_bound = TimeStepBound::Explicit;
  double dt_factor = 20.0;  // dt = t_c / dt_factor when automatic

  // Guards (MODEL.md 6): the run stops, naming the pair or particle, when an overlap
  // exceeds this fraction of the smaller radius; 0 switches the guard off.
  double max_overlap = 0.05;

  double skin = 0.0;       // neighbour-list skin, m
  int reorder_every = 10;  // reorder particles by cell every this many rebuilds

  double timeseries_interval = 1e-3;  // s
  double snapshot_interval = 0.0;     // s, 0 = first and last only
  double checkpoint_interval = 0.0;   // s, checkpoints for --resume; 0 = only when interrupted
};

}  // namespace wetbed

#pragma once
// The fully resolved description of a run: every number the engine needs, in SI units,
// already validated by the case reader (io/case_file). The engine never reads files.
#include <cstdint>
#include <string>

#include "kernels/vec.hpp"

namespace wetbed {

struct Material {
  double normal_stiffness = 800.0;      // k_n, N/m
  double tangential_stiffness = 229.0;  // k_t, N/m
  double restitution = 0.97;            // e, -
  double friction = 0.10;               // mu_s, -
};

enum class PackingMethod { Random, Lattice };

struct Packing {
  PackingMethod method = PackingMethod::Random;
  Vec3 region_min = Vec3::Zero();  // region the particle centres are placed in, m
  Vec3 region_max = Vec3::Zero();
  double lattice_spacing = 0.0;    // simple cubic lattice pitch, m (lattice only)
  double initial_speed = 0.0;      // velocity components uniform in +-initial_speed, m/s
  std::uint64_t seed = 1;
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
  double relative_volume = 0.0;   // V*, liquid volume per particle volume; 0 = dry
  double surface_tension = 0.0728;  // gamma, N/m
  double contact_angle = 0.0;     // theta, rad
  double viscosity = 1.0e-3;      // mu_lb, Pa s
  double h_min = 1.0e-5;          // H_min, m: the force laws use max(H, H_min)
  BridgeFormation formation = BridgeFormation::Paper;
  LubricationRadius lubrication_radius = LubricationRadius::Paper;
  bool wall_bridges = true;       // particle-wall bridges (half volume, dry wall)

  bool wet() const { return relative_volume > 0.0; }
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
  bool rotation = true;   // integrate angular velocity (spheres always carry it)
  Liquid liquid;          // dry unless liquid.relative_volume > 0

  Packing packing;

  double duration = 0.0;    // simulated time, s
  double dt = 0.0;          // particle time step, s (resolved)
  TimeStepBound dt_bound = TimeStepBound::Explicit;
  double dt_factor = 20.0;  // dt = t_c / dt_factor when automatic

  double skin = 0.0;        // neighbour-list skin, m
  int reorder_every = 10;   // Morton-reorder particles every this many rebuilds

  double timeseries_interval = 1e-3;  // s
  double snapshot_interval = 0.0;     // s, 0 = first and last only
};

}  // namespace wetbed

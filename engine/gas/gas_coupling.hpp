#pragma once
// Two-way gas-particle coupling (MODEL.md 4; paper eq. 3, 21-24). Every gas step:
//   1. deposit particle volume to cells -> eps (trilinear, folded back at walls; or the
//      centroid method), clamped below at eps_min (counted);
//   2. per particle, eps and gas velocity interpolated with the same weights, beta from
//      the drag law at the current slip, c_i = V_p beta/(1 - eps);
//   3. deposit the drag as a linear function of the gas velocity on the faces,
//      A = sum w c_i / V_f and B = sum w c_i v_i / V_f, which the gas solver treats
//      implicitly (F_gp = A u - B);
//   4. solve the gas step; when the face velocities at its start would carry gas over
//      more than gas.max_cfl of a cell, in n equal sub-steps with eps interpolated
//      linearly from its old to its new value and A, B held;
//   5. per particle, the gas force for the coming particle steps:
//        F_i = c_i (u_g(x_i) - v_i) - V_p grad p(x_i)
//      with u_g and grad p interpolated from the new fields with the weights of step 3
//      (from the mean of the sub-steps' fields when the step was sub-stepped).
// The particles hold F_i fixed over the gas step's particle sub-steps, so the momentum
// they take from the gas, dt_g sum F_drag, is exactly what the gas gives up,
// dt_g sum_f V_f (A u - B): the same weights both ways make the two sums equal to
// round-off (a test checks it every step).
#include <array>
#include <cstdint>
#include <vector>

#include "engine/gas/gas_grid.hpp"
#include "engine/gas/gas_solver.hpp"
#include "engine/scene.hpp"
#include "engine/state/particle_store.hpp"
#include "engine/state/state_archive.hpp"
#include "kernels/cic.hpp"

namespace wetbed {

struct GasReport {
  GasStepStats solve;
  double time = 0.0;                      // start of the gas step, s
  double superficial_velocity = 0.0;      // U at that time, m/s
  double pressure_drop = 0.0;             // bottom minus top cell layer, Pa
  double face_pressure_drop = 0.0;        // distributor face minus outlet face, Pa
  double min_eps = 1.0, max_eps = 1.0;    // over cells, after the clamp
  std::int64_t eps_clamps = 0;            // cells clamped at eps_min, summed over steps
  Vec3 drag_on_particles = Vec3::Zero();  // sum of particle drag forces, N
  Vec3 drag_on_gas = Vec3::Zero();        // sum over faces of V_f (A u - B), N
  std::int64_t steps = 0;                 // gas steps so far
  std::int64_t cfl_substepped = 0;        // of them, solved in sub-steps (gas.max_cfl)
  std::int64_t solves = 0;                // gas solves so far, sub-steps counted
  int last_substeps = 1;                  // sub-steps of the last gas step
};

class GasCoupling {
 public:
  GasCoupling(const Scene& scene, std::size_t particle_count);

  // One gas step of length dt from time t with the particles as they are; writes the
  // gas force of each particle into p.gas_fx/fy/fz.
  void step(ParticleStore& p, double t, double dt);

  const GasSolver& solver() const { return solver_; }
  GasSolver& mutable_solver() { return solver_; }
  const GasGrid& grid() const { return grid_; }
  const GasReport& report() const { return report_; }
  // The current fields at a point, interpolated with the coupling's weights.
  Vec3 gas_velocity_at(const Vec3& x) const;
  Vec3 pressure_gradient_at(const Vec3& x) const;
  double void_fraction_at(const Vec3& x) const;
  // Checkpoints: the fields, the per-particle coefficients and the report.
  void save_state(StateArchive& a) const;
  void restore_state(const StateArchive& a);
  // Void fraction at each particle at the last step (for output), -.
  const std::vector<double>& particle_eps() const { return eps_p_; }

 private:
  // The axis weights of one point: for cell-centred positions (the trilinear void
  // fraction's, and the transverse axes of a face) and for the faces of each axis.
  struct Stencil {
    kernels::AxisWeights cell[3], face[3];
  };
  Stencil stencil(double x, double y, double z) const;
  // The centroid method's void-fraction weights (trilinear ones are the cells').
  using Nearest = std::array<kernels::AxisWeights, 3>;
  Nearest nearest(double x, double y, double z) const;
  const kernels::AxisWeights* eps_axes(std::size_t i) const {
    return centroid_ ? nearest_[i].data() : stencils_[i].cell;
  }
  // f(face, weight) over the 8 corners of component a's faces, or (layer >= 0) over those
  // of them in z layer `layer` of the faces, in the same order.
  template <class F>
  void for_faces(const Stencil& s, int a, F&& f, int layer = -1) const;
  // f(cell, weight) over the 8 cells of the void fraction (axis weights e[3]), or those in z
  // layer `layer`.
  template <class F>
  void for_cells(const kernels::AxisWeights* e, F&& f, int layer = -1) const;
  // The deposits (steps 1 and 3) in parallel with the serial sums' bits: each task owns one
  // z layer of cells or faces and adds into it the contributions of the particles whose
  // stencil reaches it, in particle order. Those are the particles whose lower corner is
  // in that layer or the one below: layer k's list holds them in index order, each
  // particle in the lists of its lower corner's layer and the next (a stable counting
  // sort that places each particle twice), so a task reads one list without a merge.
  struct LayerLists {                  // particle indices as 32 bits: up to 2^31 particles
    std::vector<std::uint32_t> start;  // layer k's particles: index[start[k] .. start[k + 1])
    std::vector<std::uint32_t> index;
  };
  // The void fraction's lists: its own for the centroid method, else the cell rows'.
  const LayerLists& eps_lists() const { return centroid_ ? eps_layers_ : cell_layers_; }
  void sort_by_layers();
  template <class F>
  static void for_layer_particles(const LayerLists& l, int layer, F&& f);  // f(i), index order
  void deposit_void_fraction();
  // Step 4: the gas solve(s) of a step; returns the fields the particles feel.
  using FaceFields = std::array<std::vector<double>, 3>;
  void solve(double t, double dt, const FaceFields*& u, const FaceFields*& grad_p);
  // The steps of step() around the solve: 2. each particle's void fraction and drag
  // coefficient c_i in the current gas; 3. the drag as A u - B on the faces (summed in
  // particle order, by layers); 5. the gas force on each particle, fixed until the next
  // gas step, and the drag sums of both phases.
  void drag_coefficients(const ParticleStore& p);
  void assemble_drag(const ParticleStore& p);
  void particle_forces(ParticleStore& p, const FaceFields& u_felt, const FaceFields& grad_p);

  Scene scene_;
  GasGrid grid_;
  GasSolver solver_;
  std::vector<double> c_p_, eps_p_;  // per particle: drag coefficient c_i, eps_i
  bool centroid_;                    // void fraction by the centroid method
  std::vector<Stencil> stencils_;    // per particle, this gas step's weights
  std::vector<Nearest> nearest_;     // and the centroid method's (else empty)
  std::vector<double> volume_;       // per particle, m^3
  // The particles by the z layer of the lower corner: of the void fraction's cells (the
  // centroid method's; trilinear weights are the rows', and use their lists), of the
  // cell-centred rows (x and y faces), of the z faces.
  LayerLists eps_layers_, cell_layers_, face_layers_;
  std::array<std::vector<std::uint32_t>, 3> cursor_;  // sort_by_layers' scratch, one per sort
  std::vector<double> solid_volume_;                  // per cell, m^3
  std::vector<Vec3> block_drag_;
  std::vector<double> eps_start_, eps_end_;  // sub-stepping buffers
  FaceFields u_mean_, grad_p_mean_;
  std::array<std::array<int, 3>, 3> face_stride_;  // index stride of faces of a along b
  std::array<double, 3> inv_h_;
  GasReport report_;
  bool started_ = false;
};

}  // namespace wetbed

#pragma once
// The implicit volume-averaged gas solver (MODEL.md 3; paper eq. 1, 2), incompressible
// gas on the MAC grid. One step from t to t + dt, given the new void fraction and the
// interphase drag of the particles as a linear function of the face velocity,
// F_gp = A u - B per unit volume (A, B deposited by the coupling):
//
//  1. predict the face velocities u* from
//       rho eps (u* - u)/dt + rho eps (u.grad)u = -eps grad p + mu div(eps grad u*)
//                                                - (A u* - B) + eps rho g
//     drag and viscous terms implicit (one SPD system per component), convection explicit
//     (first-order upwind);
//  2. solve for the pressure increment phi the variable-coefficient Poisson equation
//       div(eps^2/D grad phi) = d(eps)/dt + div(eps u*)
//     (D = rho eps/dt + A, the diagonal of time and drag) that makes the corrected velocities satisfy
//     the volume-averaged continuity d(eps)/dt + div(eps u) = 0 in every cell;
//  3. correct u = u* - eps/D grad phi and p += phi.
// The steady state of the scheme is the steady solution of the discrete equations (phi
// vanishes there), which is what the Poiseuille and Ergun checks measure.
//
// Boundaries: inflow eps w = U at z = 0; p = 0 at the outlet z = top with zero-gradient
// velocity; no-slip side walls (free-slip on the y walls as an option). Omitted from the
// stress of eq. 2: the transpose and dilatation parts (div(eps mu grad u^T) and
// -2/3 grad(eps mu div u)), which vanish for uniform eps and are small next to the drag.
#include <array>
#include <vector>

#include "engine/gas/gas_grid.hpp"
#include "engine/gas/sparse_spd.hpp"
#include "engine/scene.hpp"

namespace wetbed {

struct GasStepStats {
  int momentum_iterations = 0;     // summed over the three components
  double momentum_residual = 0.0;  // largest relative residual of the three
  int pressure_iterations = 0;
  double pressure_residual = 0.0;
  double mass_residual = 0.0;  // max over cells of |d(eps)/dt + div(eps u)| h_z, m/s
  double cfl = 0.0;            // max over faces of |u| dt / h
  bool converged = true;
};

class GasSolver {
 public:
  GasSolver(const GasGrid& grid, const Gas& gas, const Vec3& gravity);

  const GasGrid& grid() const { return grid_; }
  bool direct() const { return direct_; }

  // Fields. eps is the void fraction at the end of the step (set before step()), eps_old
  // at its start; the caller moves eps to eps_old before setting the next one.
  std::vector<double> eps, eps_old, p;
  std::array<std::vector<double>, 3> u;       // face velocities, m/s
  std::array<std::vector<double>, 3> drag_a;  // A on faces, kg/m^3/s
  std::array<std::vector<double>, 3> drag_b;  // B on faces, N/m^3
  std::array<std::vector<double>, 3> grad_p;  // pressure gradient on free faces, Pa/m

  // Sets the fixed inflow faces for U and eps_old = eps (call once eps is known).
  void start(double superficial_velocity);
  GasStepStats step(double dt, double superficial_velocity);

  // Continuity residual of each cell for the current fields and the step dt, 1/s.
  std::vector<double> continuity_residual(double dt, double superficial_velocity) const;
  // Mean pressure of the bottom cell layer minus the top layer, Pa.
  double pressure_drop() const;
  // The pressure drop a manometer across the bed reads (the paper's measurement): the
  // mean pressure on the distributor face, extrapolated linearly from the two bottom cell
  // layers' centres (1.5 p_1 - 0.5 p_2), minus the outlet's p = 0, Pa.
  double face_pressure_drop() const;
  // Face void fraction (mean of the two cells; the wall/inlet/outlet cell at the ends).
  double face_eps(const std::vector<double>& e, int a, const std::array<int, 3>& idx) const;

 private:
  void build_patterns();
  // eps_face_ from eps: once a step, before anything reads a face's void fraction.
  void update_face_eps();
  void set_inflow(double superficial_velocity);
  // The continuity residual with the face void fractions ef(a, idx, f).
  template <class FaceEps>
  std::vector<double> residual(double dt, double superficial_velocity, const FaceEps& ef) const;
  auto cached_face_eps() const {
    return [this](int a, const std::array<int, 3>&, std::size_t f) { return eps_face_[a][f]; };
  }
  double face_value(int a, const std::array<int, 3>& idx, std::size_t f, std::size_t stride, int b, int s,
                    double self) const;
  double advection(int a, const std::array<int, 3>& idx, std::size_t f,
                   const std::array<std::size_t, 3>& stride) const;
  // The step's parts. D of every free face first; then the three predictions and the
  // pressure matrix (it needs eps and D, not u*) run as four tasks that write apart, so the
  // bits are those of any order; project() then solves with the factorised matrix.
  void time_and_drag_diagonal(double dt);
  void predict(int a, double dt, LinearSolveStats& stats, bool& ok);
  void factorise_pressure();
  void project(double dt, double superficial_velocity, LinearSolveStats& stats, bool& ok);
  void update_pressure_gradient();

  GasGrid grid_;
  Gas gas_;
  Vec3 gravity_;
  bool direct_ = true;
  // Momentum rows: free faces of each component; row_of_face = -1 for a fixed face.
  std::array<std::vector<int>, 3> row_of_face_;
  std::array<std::vector<int>, 3> face_of_row_;
  std::array<SparseSpd, 3> momentum_;
  std::array<std::vector<double>, 3> momentum_diag_;       // D = rho eps/dt + A per face (0 on fixed faces)
  std::array<std::array<std::size_t, 3>, 3> face_stride_;  // grid_.face_strides(a), as sizes
  std::array<std::vector<double>, 3> eps_face_;            // face_eps(eps, a, .) of every face, this step's
  SparseSpd pressure_;
  std::array<std::vector<double>, 3> u_star_;  // predicted velocities (reused buffers)
  std::array<SparseSpd::Vector, 3> rhs_, x_;   // each component's system
  SparseSpd::Vector phi_;
};

}  // namespace wetbed

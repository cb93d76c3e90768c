#include "engine/gas/gas_solver.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>

namespace wetbed {

namespace {
// Up to this, refactoring LDL^T every step beats Jacobi-preconditioned CG (BM_GasSolve: 864
// cells, band LDL^T 0.35 ms the step; 6912 cells (24 x 6 x 48, half band 144) 12.5 ms with
// the band LDL^T, 12.9 ms with CG).
constexpr int direct_solver_max_cells = 3000;
}  // namespace

GasSolver::GasSolver(const GasGrid& grid, const Gas& gas, const Vec3& gravity)
    : grid_(grid), gas_(gas), gravity_(gravity) {
  const std::size_t cells = static_cast<std::size_t>(grid_.cell_count());
  eps.assign(cells, 1.0);
  eps_old.assign(cells, 1.0);
  p.assign(cells, 0.0);
  for (int a = 0; a < 3; ++a) {
    const std::size_t faces = static_cast<std::size_t>(grid_.face_count(a));
    u[a].assign(faces, 0.0);
    drag_a[a].assign(faces, 0.0);
    drag_b[a].assign(faces, 0.0);
    grad_p[a].assign(faces, 0.0);
    momentum_diag_[a].assign(faces, 0.0);
    eps_face_[a].assign(faces, 1.0);
    const std::array<int, 3> st = grid_.face_strides(a);
    for (int b = 0; b < 3; ++b) face_stride_[a][b] = static_cast<std::size_t>(st[b]);
  }
  direct_ = gas_.solver == GasSolverKind::Cholesky ||
            (gas_.solver == GasSolverKind::Auto && grid_.cell_count() <= direct_solver_max_cells);
  build_patterns();
}

void GasSolver::build_patterns() {
  for (int a = 0; a < 3; ++a) {
    row_of_face_[a].assign(static_cast<std::size_t>(grid_.face_count(a)), -1);
    face_of_row_[a].clear();
    grid_.for_each_face(a, [&](const std::array<int, 3>& idx, int f) {
      if (!grid_.free_face(a, idx[a])) return;
      row_of_face_[a][static_cast<std::size_t>(f)] = static_cast<int>(face_of_row_[a].size());
      face_of_row_[a].push_back(f);
    });
    std::vector<std::pair<int, int>> edges;
    grid_.for_each_face(a, [&](const std::array<int, 3>& idx, int f) {
      const int r = row_of_face_[a][static_cast<std::size_t>(f)];
      if (r < 0) return;
      for (int b = 0; b < 3; ++b) {
        std::array<int, 3> nb = idx;
        ++nb[b];
        const bool exists = b == a ? nb[a] <= grid_.last_free(a) : nb[b] < grid_.n[b];
        if (exists)
          edges.emplace_back(r,
                             row_of_face_[a][static_cast<std::size_t>(grid_.face(a, nb[0], nb[1], nb[2]))]);
      }
    });
    // The velocity rows are dominated by rho eps/dt + A: Jacobi-preconditioned CG needs a
    // handful of iterations, far cheaper than a factorisation (forced by solver = cholesky).
    momentum_[a].set_pattern(static_cast<int>(face_of_row_[a].size()), std::move(edges),
                             gas_.solver == GasSolverKind::Cholesky);
  }
  // Jacobi beats incomplete Cholesky here: Eigen refactors the latter every step and its
  // triangular solves cost more than the iterations they save (bench: BM_GasSolve).
  pressure_.set_pattern(grid_.cell_count(), grid_.cell_edges(), direct_);
  phi_ = SparseSpd::Vector::Zero(grid_.cell_count());
}

double GasSolver::face_eps(const std::vector<double>& e, int a, const std::array<int, 3>& idx) const {
  std::array<int, 3> lo = idx, hi = idx;
  lo[a] = std::max(idx[a] - 1, 0);
  hi[a] = std::min(idx[a], grid_.n[a] - 1);
  return 0.5 * (e[static_cast<std::size_t>(grid_.cell(lo[0], lo[1], lo[2]))] +
                e[static_cast<std::size_t>(grid_.cell(hi[0], hi[1], hi[2]))]);
}

void GasSolver::update_face_eps() {
  for (int a = 0; a < 3; ++a)
    grid_.for_each_face(a, [&](const std::array<int, 3>& idx, int f) {
      eps_face_[a][static_cast<std::size_t>(f)] = face_eps(eps, a, idx);
    });
}

void GasSolver::set_inflow(double superficial_velocity) {
  const auto dims = grid_.face_dims(2);
  for (int j = 0; j < dims[1]; ++j)
    for (int i = 0; i < dims[0]; ++i) {
      const std::size_t f = static_cast<std::size_t>(grid_.face(2, i, j, 0));
      u[2][f] = superficial_velocity / eps_face_[2][f];
    }
}

void GasSolver::start(double superficial_velocity) {
  eps_old = eps;
  update_face_eps();
  set_inflow(superficial_velocity);
  update_pressure_gradient();
}

// The velocity of component a one face away from face f (index idx) along b (s = +-1),
// with the ghost values of the boundaries: no-slip walls and the inlet plane mirror
// (-self), free-slip walls and the outlet copy (self). Fixed faces hold their fixed values.
double GasSolver::face_value(int a, const std::array<int, 3>& idx, std::size_t f, std::size_t stride, int b,
                             int s, double self) const {
  const int m = idx[b] + s;
  const int upper = b == a ? grid_.n[a] : grid_.n[b] - 1;
  if (m >= 0 && m <= upper) return u[a][s > 0 ? f + stride : f - stride];
  if (b == a) return self;  // beyond the outlet face: zero gradient
  const bool no_slip = b == 0 || (b == 1 && !gas_.free_slip_y) || (b == 2 && s < 0);
  return no_slip ? -self : self;
}

// D = rho eps/dt + A on the free faces: the part of each momentum row that is diagonal by
// nature (time and drag). The pressure correction uses it; with the viscous diagonal in it
// the correction overshoots (SIMPLE without relaxation) once dt exceeds the viscous time of
// a cell.
void GasSolver::time_and_drag_diagonal(double dt) {
  const double rho = gas_.density;
  for (int a = 0; a < 3; ++a)
    for (std::size_t f = 0; f < momentum_diag_[a].size(); ++f)
      if (row_of_face_[a][f] >= 0) momentum_diag_[a][f] = rho * eps_face_[a][f] / dt + drag_a[a][f];
}

// Convection, explicit first-order upwind, of component a at its free face f (index idx):
// the velocity of axis b there is the mean of the four b-faces around it.
double GasSolver::advection(int a, const std::array<int, 3>& idx, std::size_t f,
                            const std::array<std::size_t, 3>& stride) const {
  const auto& n = grid_.n;
  const double uf = u[a][f];
  double adv = 0.0;
  for (int b = 0; b < 3; ++b) {
    double vel = uf;
    if (b != a) {
      // The b-faces at (ca, cb), ca in {idx[a] - 1, min(idx[a], n[a] - 1)} along a and
      // cb in {idx[b], idx[b] + 1} along b, summed in that order.
      std::array<int, 3> q = idx;
      q[a] = std::max(idx[a] - 1, 0);
      const std::size_t lo = static_cast<std::size_t>(grid_.face(b, q[0], q[1], q[2]));
      const std::array<std::size_t, 3>& sb = face_stride_[b];
      const std::size_t along_a = std::min(idx[a], n[a] - 1) > q[a] ? sb[a] : 0;
      const double* ub = u[b].data();
      vel = 0.0;
      vel += 0.25 * ub[lo];
      vel += 0.25 * ub[lo + sb[b]];
      vel += 0.25 * ub[lo + along_a];
      vel += 0.25 * ub[lo + along_a + sb[b]];
    }
    if (vel > 0.0) adv += vel * (uf - face_value(a, idx, f, stride[b], b, -1, uf)) / grid_.h[b];
    else if (vel < 0.0) adv += vel * (face_value(a, idx, f, stride[b], b, +1, uf) - uf) / grid_.h[b];
  }
  return adv;
}

void GasSolver::predict(int a, double dt, LinearSolveStats& stats, bool& ok) {
  const double rho = gas_.density, mu = gas_.viscosity;
  const auto& n = grid_.n;
  const auto& h = grid_.h;
  SparseSpd& m = momentum_[a];
  std::vector<double>& diag = m.diag();
  std::vector<double>& coef = m.coef();
  const std::size_t rows = face_of_row_[a].size();
  SparseSpd::Vector& rhs_a = rhs_[a];
  SparseSpd::Vector& x_a = x_[a];
  rhs_a.resize(static_cast<Eigen::Index>(rows));
  x_a.resize(static_cast<Eigen::Index>(rows));
  const std::array<std::size_t, 3>& stride = face_stride_[a];
  const auto cell_stride_a = static_cast<std::size_t>(grid_.cell_strides()[a]);
  const double* ua = u[a].data();
  const double* efa = eps_face_[a].data();
  std::size_t e = 0;
  grid_.for_each_face(a, [&](const std::array<int, 3>& idx, int fi) {
    const int r = row_of_face_[a][static_cast<std::size_t>(fi)];
    if (r < 0) return;
    const std::size_t f = static_cast<std::size_t>(fi);
    const double ef = efa[f];
    const double uf = ua[f];
    double d = momentum_diag_[a][f];
    double rhs = rho * ef * uf / dt + drag_b[a][f] + ef * rho * gravity_[a] - ef * grad_p[a][f];
    rhs -= rho * ef * advection(a, idx, f, stride);

    // Viscous term mu div(eps grad u), implicit. The cells on either side of the face
    // along a: below (idx[a] - 1) and above (idx[a]; none above the outlet face).
    // (The flat index of idx as a cell: one past the last at the outlet face.)
    const std::size_t cell_below =
        static_cast<std::size_t>(grid_.cell(idx[0], idx[1], idx[2])) - cell_stride_a;
    for (int s : {+1, -1})
      for (int b = 0; b < 3; ++b) {
        const int nb = idx[b] + s;
        const std::size_t f_nb = s > 0 ? f + stride[b] : f - stride[b];
        const double h2 = h[b] * h[b];
        if (b == a) {
          if (nb > n[a]) continue;  // beyond the outlet: zero gradient
          const std::size_t c = s > 0 ? cell_below + cell_stride_a : cell_below;
          const double k = mu * eps[c] / h2;
          d += k;
          if (grid_.free_face(a, nb)) {
            if (s > 0) coef[e++] = k;
          } else {
            rhs += k * ua[f_nb];
          }
        } else if (nb >= 0 && nb < n[b]) {
          const double k = mu * 0.5 * (ef + efa[f_nb]) / h2;
          d += k;
          if (s > 0) coef[e++] = k;
        } else {
          const bool no_slip = b == 0 || (b == 1 && !gas_.free_slip_y) || (b == 2 && s < 0);
          if (no_slip) d += 2.0 * mu * ef / h2;
        }
      }
    diag[static_cast<std::size_t>(r)] = d;
    rhs_a[r] = rhs;
    x_a[r] = uf;
  });
  ok = m.solve(rhs_a, x_a, gas_.tolerance, gas_.max_iterations, stats) && ok;
  u_star_[a] = u[a];  // fixed faces keep their values
  for (std::size_t r = 0; r < rows; ++r)
    u_star_[a][static_cast<std::size_t>(face_of_row_[a][r])] = x_a[static_cast<Eigen::Index>(r)];
}

std::vector<double> GasSolver::continuity_residual(double dt, double superficial_velocity) const {
  return residual(dt, superficial_velocity,
                  [&](int a, const std::array<int, 3>& q, std::size_t) { return face_eps(eps, a, q); });
}

template <class FaceEps>
std::vector<double> GasSolver::residual(double dt, double superficial_velocity, const FaceEps& ef) const {
  std::vector<double> res(static_cast<std::size_t>(grid_.cell_count()));
  grid_.for_each_cell([&](const std::array<int, 3>& idx, int c) {
    const std::size_t cs = static_cast<std::size_t>(c);
    double r = (eps[cs] - eps_old[cs]) / dt;
    for (int a = 0; a < 3; ++a)
      for (int side : {0, 1}) {
        std::array<int, 3> q = idx;
        q[a] += side;
        double flux = 0.0;
        if (grid_.free_face(a, q[a])) {
          const std::size_t f = static_cast<std::size_t>(grid_.face(a, q[0], q[1], q[2]));
          flux = ef(a, q, f) * u[a][f];
        } else if (a == 2 && q[a] == 0) flux = superficial_velocity;
        r += (side ? flux : -flux) / grid_.h[a];
      }
    res[cs] = r;
  });
  return res;
}

// The variable-coefficient Poisson matrix, K = eps^2/D on a free face (how much the face
// flux eps u answers to grad phi), factorised.
void GasSolver::factorise_pressure() {
  const auto& n = grid_.n;
  const auto& h = grid_.h;
  std::vector<double>& diag = pressure_.diag();
  std::vector<double>& coef = pressure_.coef();
  std::size_t e = 0;
  auto conductance = [&](int a, const std::array<int, 3>& q) {
    const std::size_t f = static_cast<std::size_t>(grid_.face(a, q[0], q[1], q[2]));
    const double ef = eps_face_[a][f];
    return ef * ef / momentum_diag_[a][f];
  };
  grid_.for_each_cell([&](const std::array<int, 3>& idx, int c) {
    double d = 0.0;
    for (int a = 0; a < 3; ++a) {
      std::array<int, 3> up = idx;
      ++up[a];
      if (grid_.free_face(a, up[a])) {
        const double k = conductance(a, up) / (h[a] * h[a]);
        if (up[a] < n[a]) {
          d += k;
          coef[e++] = k;
        } else {
          d += 2.0 * k;  // the outlet: phi = 0 half a cell away
        }
      }
      if (grid_.free_face(a, idx[a])) d += conductance(a, idx) / (h[a] * h[a]);
    }
    diag[static_cast<std::size_t>(c)] = d;
  });
  pressure_.factorise();  // a failure shows in project()'s solve
}

void GasSolver::project(double dt, double superficial_velocity, LinearSolveStats& stats, bool& ok) {
  const auto& n = grid_.n;
  const auto& h = grid_.h;
  const std::vector<double> div = residual(dt, superficial_velocity, cached_face_eps());
  SparseSpd::Vector rhs(grid_.cell_count());
  for (std::size_t c = 0; c < div.size(); ++c) rhs[static_cast<Eigen::Index>(c)] = -div[c];
  phi_.setZero();
  ok = pressure_.solve_factorised(rhs, phi_, gas_.tolerance, gas_.max_iterations, stats) && ok;
  for (int a = 0; a < 3; ++a)
    grid_.for_each_face(a, [&](const std::array<int, 3>& idx, int f) {
      if (!grid_.free_face(a, idx[a])) return;
      std::array<int, 3> lo = idx;
      --lo[a];
      const double phi_lo = phi_[grid_.cell(lo[0], lo[1], lo[2])];
      const double grad =
          idx[a] < n[a] ? (phi_[grid_.cell(idx[0], idx[1], idx[2])] - phi_lo) / h[a] : -phi_lo / (0.5 * h[a]);
      const std::size_t fs = static_cast<std::size_t>(f);
      u[a][fs] -= eps_face_[a][fs] / momentum_diag_[a][fs] * grad;
    });
  for (std::size_t c = 0; c < p.size(); ++c) p[c] += phi_[static_cast<Eigen::Index>(c)];
}

void GasSolver::update_pressure_gradient() {
  const auto& n = grid_.n;
  for (int a = 0; a < 3; ++a)
    grid_.for_each_face(a, [&](const std::array<int, 3>& idx, int f) {
      if (!grid_.free_face(a, idx[a])) return;
      std::array<int, 3> lo = idx;
      --lo[a];
      const double p_lo = p[static_cast<std::size_t>(grid_.cell(lo[0], lo[1], lo[2]))];
      grad_p[a][static_cast<std::size_t>(f)] =
          idx[a] < n[a]
              ? (p[static_cast<std::size_t>(grid_.cell(idx[0], idx[1], idx[2]))] - p_lo) / grid_.h[a]
              : -p_lo / (0.5 * grid_.h[a]);
    });
}

GasStepStats GasSolver::step(double dt, double superficial_velocity) {
  GasStepStats st;
  update_face_eps();
  set_inflow(superficial_velocity);
  // Every component's convection sees u^n: the predictions go to u_star_ and replace u
  // once all three are solved.
  time_and_drag_diagonal(dt);
  std::array<LinearSolveStats, 3> ms;
  std::array<bool, 3> predicted{true, true, true};
  tbb::parallel_invoke([&] { predict(0, dt, ms[0], predicted[0]); },
                       [&] { predict(1, dt, ms[1], predicted[1]); },
                       [&] { predict(2, dt, ms[2], predicted[2]); }, [&] { factorise_pressure(); });
  for (int a = 0; a < 3; ++a) {
    st.converged = st.converged && predicted[static_cast<std::size_t>(a)];
    st.momentum_iterations += ms[static_cast<std::size_t>(a)].iterations;
    st.momentum_residual = std::max(st.momentum_residual, ms[static_cast<std::size_t>(a)].residual);
  }
  for (int a = 0; a < 3; ++a) u[a].swap(u_star_[a]);
  LinearSolveStats ls;
  project(dt, superficial_velocity, ls, st.converged);
  st.pressure_iterations = ls.iterations;
  st.pressure_residual = ls.residual;
  update_pressure_gradient();
  const std::vector<double> res = residual(dt, superficial_velocity, cached_face_eps());
  for (const double r : res) st.mass_residual = std::max(st.mass_residual, std::abs(r) * grid_.h[2]);
  for (int a = 0; a < 3; ++a)
    for (std::size_t f = 0; f < u[a].size(); ++f)
      st.cfl = std::max(st.cfl, std::abs(u[a][f]) * dt / grid_.h[a]);
  return st;
}

double GasSolver::pressure_drop() const {
  const int layer = grid_.n[0] * grid_.n[1];
  double bottom = 0.0, top = 0.0;
  const std::size_t top_start = static_cast<std::size_t>(grid_.cell_count() - layer);
  for (int c = 0; c < layer; ++c) {
    bottom += p[static_cast<std::size_t>(c)];
    top += p[top_start + static_cast<std::size_t>(c)];
  }
  return (bottom - top) / layer;
}

double GasSolver::face_pressure_drop() const {
  const std::size_t layer = static_cast<std::size_t>(grid_.n[0]) * static_cast<std::size_t>(grid_.n[1]);
  if (grid_.n[2] < 2 || p.size() < 2 * layer) return 0.0;
  double face = 0.0;
  for (std::size_t c = 0; c < layer; ++c) face += 1.5 * p[c] - 0.5 * p[layer + c];
  return face / static_cast<double>(layer);
}

}  // namespace wetbed

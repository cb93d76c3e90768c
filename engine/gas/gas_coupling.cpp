#include "engine/gas/gas_coupling.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/parallel.hpp"
#include "kernels/cic.hpp"
#include "kernels/drag.hpp"

namespace wetbed {

namespace {
constexpr std::size_t particle_block = 512;

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }
}  // namespace

GasCoupling::GasCoupling(const Scene& scene, std::size_t particle_count)
    : scene_(scene),
      grid_(scene.box, scene.gas.cells),
      solver_(grid_, scene.gas, scene.gravity),
      centroid_(scene.gas.void_fraction == VoidFraction::Centroid) {
  c_p_.assign(particle_count, 0.0);
  eps_p_.assign(particle_count, 1.0);
  solid_volume_.assign(static_cast<std::size_t>(grid_.cell_count()), 0.0);
  block_drag_.assign(block_count(particle_count, particle_block), Vec3::Zero());
  for (int a = 0; a < 3; ++a) {
    face_stride_[a] = grid_.face_strides(a);
    inv_h_[a] = 1.0 / grid_.h[a];
  }
}

inline GasCoupling::Stencil GasCoupling::stencil(double x, double y, double z) const {
  const double q[3] = {x, y, z};
  Stencil s;
  for (int b = 0; b < 3; ++b) {
    const double u = q[b] * inv_h_[b];
    s.cell[b] = kernels::axis_weights(u, 0.5, 0, grid_.n[b] - 1);
    s.face[b] = kernels::axis_weights(u, 0.0, grid_.first_free(b), grid_.last_free(b));
  }
  return s;
}

inline GasCoupling::Nearest GasCoupling::nearest(double x, double y, double z) const {
  const double q[3] = {x, y, z};
  Nearest e;
  for (int b = 0; b < 3; ++b) e[b] = kernels::nearest_weights(q[b] * inv_h_[b], 0.5, 0, grid_.n[b] - 1);
  return e;
}

// The faces of component a around the point: its own axis on the free faces, the other
// two at cell centres. The weights sum to 1.
template <class F>
[[gnu::always_inline]] inline void GasCoupling::for_faces(const Stencil& s, int a, F&& f, int layer) const {
  const kernels::AxisWeights* w[3];
  for (int b = 0; b < 3; ++b) w[b] = b == a ? &s.face[b] : &s.cell[b];
  const std::array<int, 3>& st = face_stride_[a];
  for (int k = 0; k < 2; ++k) {
    const int mk = k ? w[2]->m1 : w[2]->m0;
    if (layer >= 0 && mk != layer) continue;
    const int fk = mk * st[2];
    const double wk = k ? w[2]->w1 : w[2]->w0;
    for (int j = 0; j < 2; ++j) {
      const int fj = fk + (j ? w[1]->m1 : w[1]->m0) * st[1];
      const double wj = wk * (j ? w[1]->w1 : w[1]->w0);
      f(fj + w[0]->m0 * st[0], wj * w[0]->w0);
      f(fj + w[0]->m1 * st[0], wj * w[0]->w1);
    }
  }
}

template <class F>
void GasCoupling::for_cells(const kernels::AxisWeights* e, F&& f, int layer) const {
  const int nx = grid_.n[0], nxy = grid_.n[0] * grid_.n[1];
  for (int k = 0; k < 2; ++k) {
    const int mk = k ? e[2].m1 : e[2].m0;
    if (layer >= 0 && mk != layer) continue;
    const int ck = mk * nxy;
    const double wk = k ? e[2].w1 : e[2].w0;
    for (int j = 0; j < 2; ++j) {
      const int cj = ck + (j ? e[1].m1 : e[1].m0) * nx;
      const double wj = wk * (j ? e[1].w1 : e[1].w0);
      f(cj + e[0].m0, wj * e[0].w0);
      f(cj + e[0].m1, wj * e[0].w1);
    }
  }
}

void GasCoupling::sort_by_layers() {
  const std::size_t n = stencils_.size();
  // One stable counting sort, keyed by the z layer of particle i's lower corner, key(i).
  auto sort_one = [&](LayerLists& l, std::vector<std::uint32_t>& cursor, int layer_count, auto key) {
    const auto layers = static_cast<std::size_t>(layer_count);
    l.start.assign(layers + 1, 0);
    // Each particle into the lists of its lower corner's layer and the next one.
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(key(i));
      ++l.start[k + 1];
      l.start[std::min(k + 2, layers)] += static_cast<std::uint32_t>(k + 1 < layers);
    }
    for (std::size_t k = 1; k < l.start.size(); ++k) l.start[k] += l.start[k - 1];
    l.index.resize(l.start[layers]);
    cursor.assign(l.start.begin(), l.start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(key(i));
      l.index[cursor[k]++] = static_cast<std::uint32_t>(i);
      if (k + 1 < layers) l.index[cursor[k + 1]++] = static_cast<std::uint32_t>(i);
    }
  };
  const int nz = grid_.n[2];
  auto cells = [&] {
    sort_one(cell_layers_, cursor_[1], nz, [&](std::size_t i) { return stencils_[i].cell[2].m0; });
  };
  auto faces = [&] {
    sort_one(face_layers_, cursor_[2], grid_.face_dims(2)[2],
             [&](std::size_t i) { return stencils_[i].face[2].m0; });
  };
  // The sorts write apart: one task each. With trilinear weights the void fraction's
  // cells are the cell-centred rows', and so are their lists (eps_lists()).
  if (centroid_)
    tbb::parallel_invoke(
        [&] { sort_one(eps_layers_, cursor_[0], nz, [&](std::size_t i) { return nearest_[i][2].m0; }); },
        cells, faces);
  else tbb::parallel_invoke(cells, faces);
}

// Layer k's list: the particles whose lower corner is in layer k - 1 or k, in index order.
template <class F>
void GasCoupling::for_layer_particles(const LayerLists& l, int layer, F&& f) {
  const auto k = static_cast<std::size_t>(layer);
  const std::uint32_t* const end = l.index.data() + l.start[k + 1];
  for (const std::uint32_t* i = l.index.data() + l.start[k]; i != end; ++i) f(*i);
}

void GasCoupling::deposit_void_fraction() {
  const int nz = grid_.n[2];
  const auto layer_cells = static_cast<std::size_t>(grid_.n[0]) * static_cast<std::size_t>(grid_.n[1]);
  for_each_block(static_cast<std::size_t>(nz), 1, [&](std::size_t k, std::size_t, std::size_t) {
    std::fill_n(solid_volume_.begin() + static_cast<std::ptrdiff_t>(k * layer_cells), layer_cells, 0.0);
    const int layer = static_cast<int>(k);
    for_layer_particles(eps_lists(), layer, [&](std::uint32_t i) {
      const double v = volume_[i];
      for_cells(
          eps_axes(i), [&](int c, double w) { solid_volume_[static_cast<std::size_t>(c)] += w * v; }, layer);
    });
  });
  const double vc = grid_.cell_volume();
  std::vector<double>& eps = solver_.eps;
  report_.min_eps = 1.0;
  report_.max_eps = 0.0;
  for (std::size_t c = 0; c < eps.size(); ++c) {
    eps[c] = 1.0 - solid_volume_[c] / vc;
    if (eps[c] < scene_.gas.eps_min) {
      eps[c] = scene_.gas.eps_min;
      ++report_.eps_clamps;
    }
    report_.min_eps = std::min(report_.min_eps, eps[c]);
    report_.max_eps = std::max(report_.max_eps, eps[c]);
  }
}

void GasCoupling::step(ParticleStore& p, double t, double dt) {
  const double u_in = scene_.gas.superficial_velocity(t);
  solver_.eps_old = solver_.eps;
  const std::size_t n = p.size();
  stencils_.resize(n);
  volume_.resize(n);
  if (centroid_) nearest_.resize(n);
  for_each_block(n, particle_block, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      stencils_[i] = stencil(p.x[i], p.y[i], p.z[i]);
      if (centroid_) nearest_[i] = nearest(p.x[i], p.y[i], p.z[i]);
      volume_[i] = sphere_volume(p.radius[i]);
    }
  });
  sort_by_layers();
  deposit_void_fraction();
  if (!started_) {
    solver_.start(u_in);  // eps_old = eps: the particles were not moving before t = 0
    started_ = true;
  }
  drag_coefficients(p);
  assemble_drag(p);
  // 4. The gas step.
  const FaceFields* u_felt = nullptr;
  const FaceFields* gp_felt = nullptr;
  solve(t, dt, u_felt, gp_felt);
  report_.time = t;
  report_.superficial_velocity = u_in;
  report_.pressure_drop = solver_.pressure_drop();
  report_.face_pressure_drop = solver_.face_pressure_drop();
  ++report_.steps;
  particle_forces(p, *u_felt, *gp_felt);
}

void GasCoupling::drag_coefficients(const ParticleStore& p) {
  const Gas& gas = scene_.gas;
  const std::size_t n = p.size();
  // 2. eps, slip and drag coefficient of each particle with the current gas field.
  const auto& uf = solver_.u;
  const std::vector<double>& eps = solver_.eps;
  const bool blend = gas.drag == DragLaw::Blend;
  for_each_block(n, particle_block, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      const Stencil& st = stencils_[i];
      double e = 0.0;
      for_cells(eps_axes(i), [&](int c, double w) { e += w * eps[static_cast<std::size_t>(c)]; });
      e = std::clamp(e, gas.eps_min, 1.0 - 1e-12);
      Vec3 ug = Vec3::Zero();
      for (int a = 0; a < 3; ++a)
        for_faces(st, a, [&](int f, double w) { ug[a] += w * uf[a][static_cast<std::size_t>(f)]; });
      const double slip = (ug - p.velocity(i)).norm();
      const double d = 2.0 * p.radius[i];
      const double beta = blend ? kernels::beta_blend(gas.density, gas.viscosity, e, d, slip)
                                : kernels::beta_paper(gas.density, gas.viscosity, e, d, slip);
      eps_p_[i] = e;
      c_p_[i] = volume_[i] * beta / (1.0 - e);
    }
  });
}

void GasCoupling::assemble_drag(const ParticleStore& p) {
  // 3. The drag as A u - B on the faces, one task per z layer: of the x and y faces
  // together (their particles are the same list, the cell-centred rows'), then of the z
  // faces. A task zeroes its faces, adds the particles' terms in particle order and
  // divides by the faces' volumes.
  const std::size_t xy_layers = static_cast<std::size_t>(grid_.n[2]);
  const std::size_t z_layers = static_cast<std::size_t>(grid_.face_dims(2)[2]);
  auto start_layer = [&](int a, int layer) {
    const auto layer_faces = static_cast<std::size_t>(face_stride_[a][2]);
    std::fill_n(solver_.drag_a[a].data() + static_cast<std::size_t>(layer) * layer_faces, layer_faces, 0.0);
    std::fill_n(solver_.drag_b[a].data() + static_cast<std::size_t>(layer) * layer_faces, layer_faces, 0.0);
  };
  auto finish_layer = [&](int a, int layer) {
    const std::array<int, 3> d = grid_.face_dims(a);
    double* da = solver_.drag_a[a].data();
    double* db = solver_.drag_b[a].data();
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const int m = a == 0 ? i : a == 1 ? j : layer;
        const double inv_v = grid_.free_face(a, m) ? 1.0 / grid_.face_volume(a, m) : 0.0;
        const auto f = static_cast<std::size_t>(grid_.face(a, i, j, layer));
        da[f] *= inv_v;
        db[f] *= inv_v;
      }
  };
  // One particle's terms on the faces of component a in the layer: w c into A, w c v_a into B.
  auto add_faces = [&](const Stencil& st, int a, int layer, double c, double cv, double* da, double* db) {
    for_faces(
        st, a,
        [&](int f, double w) {
          da[f] += w * c;
          db[f] += w * cv;
        },
        layer);
  };
  for_each_block(xy_layers + z_layers, 1, [&](std::size_t task, std::size_t, std::size_t) {
    if (task < xy_layers) {
      const int layer = static_cast<int>(task);
      start_layer(0, layer);
      start_layer(1, layer);
      double* ax = solver_.drag_a[0].data();
      double* bx = solver_.drag_b[0].data();
      double* ay = solver_.drag_a[1].data();
      double* by = solver_.drag_b[1].data();
      for_layer_particles(cell_layers_, layer, [&](std::uint32_t i) {
        const double c = c_p_[i];
        const double cvx = c * p.vx[i], cvy = c * p.vy[i];
        const Stencil& st = stencils_[i];
        add_faces(st, 0, layer, c, cvx, ax, bx);
        add_faces(st, 1, layer, c, cvy, ay, by);
      });
      finish_layer(0, layer);
      finish_layer(1, layer);
      return;
    }
    const int layer = static_cast<int>(task - xy_layers);
    start_layer(2, layer);
    double* az = solver_.drag_a[2].data();
    double* bz = solver_.drag_b[2].data();
    for_layer_particles(face_layers_, layer, [&](std::uint32_t i) {
      const double c = c_p_[i];
      add_faces(stencils_[i], 2, layer, c, c * p.vz[i], az, bz);
    });
    finish_layer(2, layer);
  });
}

void GasCoupling::particle_forces(ParticleStore& p, const FaceFields& ufelt, const FaceFields& gp) {
  const std::size_t n = p.size();
  // 5. The gas force on each particle, fixed until the next gas step.
  for_each_block(n, particle_block, [&](std::size_t begin, std::size_t end, std::size_t b) {
    Vec3 drag_sum = Vec3::Zero();
    for (std::size_t i = begin; i < end; ++i) {
      const Stencil& st = stencils_[i];
      Vec3 ug = Vec3::Zero(), grad = Vec3::Zero();
      for (int a = 0; a < 3; ++a)
        for_faces(st, a, [&](int f, double w) {
          ug[a] += w * ufelt[a][static_cast<std::size_t>(f)];
          grad[a] += w * gp[a][static_cast<std::size_t>(f)];
        });
      const Vec3 drag = c_p_[i] * (ug - p.velocity(i));
      const Vec3 force = drag - volume_[i] * grad;
      drag_sum += drag;
      p.gas_fx[i] = force.x();
      p.gas_fy[i] = force.y();
      p.gas_fz[i] = force.z();
    }
    block_drag_[b] = drag_sum;
  });
  report_.drag_on_particles = Vec3::Zero();
  for (const Vec3& d : block_drag_) report_.drag_on_particles += d;
  report_.drag_on_gas = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    double sum = 0.0;
    grid_.for_each_face(a, [&](const std::array<int, 3>& idx, int f) {
      if (!grid_.free_face(a, idx[a])) return;
      const std::size_t fs = static_cast<std::size_t>(f);
      sum += grid_.face_volume(a, idx[a]) * (solver_.drag_a[a][fs] * ufelt[a][fs] - solver_.drag_b[a][fs]);
    });
    report_.drag_on_gas[a] = sum;
  }
}

void GasCoupling::solve(double t, double dt, const FaceFields*& u, const FaceFields*& grad_p) {
  GasSolver& g = solver_;
  u = &g.u;
  grad_p = &g.grad_p;
  // The CFL number this step would take with the velocities it starts from (the inflow
  // face is among them, so a first step at rest sees U / eps there).
  const double limit = scene_.gas.max_cfl;
  int n = 1;
  if (limit > 0.0) {
    double cfl = 0.0;
    for (int a = 0; a < 3; ++a)
      for (const double v : g.u[a]) cfl = std::max(cfl, std::abs(v) * dt / grid_.h[a]);
    if (cfl > limit) n = static_cast<int>(std::min(std::ceil(cfl / limit), 1000.0));
  }
  report_.last_substeps = n;
  report_.solves += n;
  const Gas& gas = scene_.gas;
  if (n == 1) {
    report_.solve = g.step(dt, gas.superficial_velocity(t));
    return;
  }
  ++report_.cfl_substepped;
  eps_start_ = g.eps_old;
  eps_end_ = g.eps;
  for (int a = 0; a < 3; ++a) {
    u_mean_[a].assign(g.u[a].size(), 0.0);
    grad_p_mean_[a].assign(g.grad_p[a].size(), 0.0);
  }
  const double h = dt / n;
  GasStepStats total;
  for (int k = 0; k < n; ++k) {
    const double s0 = static_cast<double>(k) / n, s1 = static_cast<double>(k + 1) / n;
    for (std::size_t c = 0; c < eps_end_.size(); ++c) {
      const double de = eps_end_[c] - eps_start_[c];
      g.eps_old[c] = k == 0 ? eps_start_[c] : eps_start_[c] + s0 * de;
      g.eps[c] = k + 1 == n ? eps_end_[c] : eps_start_[c] + s1 * de;
    }
    const GasStepStats st = g.step(h, gas.superficial_velocity(t + k * h));
    total.converged = total.converged && st.converged;
    total.momentum_iterations += st.momentum_iterations;
    total.pressure_iterations += st.pressure_iterations;
    total.momentum_residual = std::max(total.momentum_residual, st.momentum_residual);
    total.pressure_residual = std::max(total.pressure_residual, st.pressure_residual);
    total.mass_residual = std::max(total.mass_residual, st.mass_residual);
    total.cfl = std::max(total.cfl, st.cfl);
    for (int a = 0; a < 3; ++a) {
      for (std::size_t f = 0; f < g.u[a].size(); ++f) u_mean_[a][f] += g.u[a][f];
      for (std::size_t f = 0; f < g.grad_p[a].size(); ++f) grad_p_mean_[a][f] += g.grad_p[a][f];
    }
  }
  // eps_old back to the step's start: the solver's state is as after one step of dt.
  g.eps_old = eps_start_;
  const double inv = 1.0 / n;
  for (int a = 0; a < 3; ++a) {
    for (double& v : u_mean_[a]) v *= inv;
    for (double& v : grad_p_mean_[a]) v *= inv;
  }
  report_.solve = total;
  u = &u_mean_;
  grad_p = &grad_p_mean_;
}

Vec3 GasCoupling::gas_velocity_at(const Vec3& x) const {
  Vec3 u = Vec3::Zero();
  for (int a = 0; a < 3; ++a)
    for_faces(stencil(x.x(), x.y(), x.z()), a,
              [&](int f, double w) { u[a] += w * solver_.u[a][static_cast<std::size_t>(f)]; });
  return u;
}

Vec3 GasCoupling::pressure_gradient_at(const Vec3& x) const {
  Vec3 g = Vec3::Zero();
  for (int a = 0; a < 3; ++a)
    for_faces(stencil(x.x(), x.y(), x.z()), a,
              [&](int f, double w) { g[a] += w * solver_.grad_p[a][static_cast<std::size_t>(f)]; });
  return g;
}

double GasCoupling::void_fraction_at(const Vec3& x) const {
  double e = 0.0;
  const Stencil s = stencil(x.x(), x.y(), x.z());
  const Nearest c = centroid_ ? nearest(x.x(), x.y(), x.z()) : Nearest{};
  for_cells(centroid_ ? c.data() : s.cell,
            [&](int k, double w) { e += w * solver_.eps[static_cast<std::size_t>(k)]; });
  return e;
}

}  // namespace wetbed

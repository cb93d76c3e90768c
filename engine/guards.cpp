#include "engine/guards.hpp"

#include <sstream>
#include <string>

#include "engine/errors.hpp"

namespace wetbed {

void check_inside_box(const ParticleStore& p, const Vec3& box, std::int64_t step) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 r = p.position(i);
    const bool finite = r.allFinite() && p.velocity(i).allFinite();
    const bool inside = finite && (r.array() >= 0.0).all() && (r.array() <= box.array()).all();
    if (inside) continue;
    std::ostringstream msg;
    msg.precision(6);
    if (!finite)
      msg << "particle " << p.id[i] << " has a non-finite position or velocity (position " << r.transpose()
          << ", velocity " << p.velocity(i).transpose() << ")";
    else
      msg << "particle " << p.id[i] << " left the box: position " << r.transpose() << " m, velocity "
          << p.velocity(i).transpose() << " m/s (box 0.." << box.transpose() << " m)";
    throw SimulationError(step, msg.str());
  }
}

void check_overlap_limit(const std::vector<WorstOverlap>& pair_blocks,
                         const std::vector<WorstOverlap>& wall_blocks, double limit, const ParticleStore& p,
                         const PairList& pairs, std::int64_t step) {
  if (!(limit > 0.0)) return;
  auto worst_of = [](const std::vector<WorstOverlap>& blocks) {
    WorstOverlap w;
    for (const WorstOverlap& b : blocks)
      if (b.fraction > w.fraction) w = b;
    return w;
  };
  const WorstOverlap pw = worst_of(pair_blocks), ww = worst_of(wall_blocks);
  if (pw.fraction <= limit && ww.fraction <= limit) return;
  std::ostringstream msg;
  msg.precision(4);
  if (pw.fraction >= ww.fraction) {
    const auto k = static_cast<std::size_t>(pw.where);
    const std::int32_t i = pairs.first[k], j = pairs.second[k];
    const double rel = (p.velocity(i) - p.velocity(j)).norm();
    msg << "particles " << p.id[i] << " and " << p.id[j] << " overlap by " << 100.0 * pw.fraction
        << " % of the smaller radius (limit " << 100.0 * limit << " %, max_overlap); relative speed " << rel
        << " m/s. The contact is too soft for "
        << "this impact or dt too large: raise material.normal_stiffness, lower run.dt, or "
        << "raise guards.max_overlap";
  } else {
    const auto i = static_cast<std::size_t>(ww.where / 3);
    const int a = static_cast<int>(ww.where % 3);
    msg << "particle " << p.id[i] << " overlaps the "
        << "xyz"[a] << " wall by " << 100.0 * ww.fraction << " % of its radius (limit " << 100.0 * limit
        << " %, max_overlap); velocity " << p.velocity(i).transpose() << " m/s. Raise "
        << "walls.normal_stiffness, lower run.dt, or raise guards.max_overlap";
  }
  throw SimulationError(step, msg.str());
}

void check_gas_fields(const GasSolver& g, std::int64_t step) {
  const GasGrid& grid = g.grid();
  auto cell_name = [&](std::size_t c) {
    const int n0 = grid.n[0], n1 = grid.n[1];
    const int ci = static_cast<int>(c);
    std::ostringstream s;
    s << "cell (" << ci % n0 << ", " << (ci / n0) % n1 << ", " << ci / (n0 * n1) << ")";
    return s.str();
  };
  for (std::size_t c = 0; c < g.p.size(); ++c)
    if (!std::isfinite(g.p[c]) || !std::isfinite(g.eps[c]))
      throw SimulationError(step, "the gas " +
                                      std::string(std::isfinite(g.p[c]) ? "void fraction" : "pressure") +
                                      " is not finite in " + cell_name(c));
  for (int a = 0; a < 3; ++a)
    for (std::size_t f = 0; f < g.u[a].size(); ++f)
      if (!std::isfinite(g.u[a][f])) {
        std::ostringstream s;
        s << "the gas velocity component "
          << "xyz"[a] << " is not finite on face " << f << " of that component";
        throw SimulationError(step, s.str());
      }
}

}  // namespace wetbed

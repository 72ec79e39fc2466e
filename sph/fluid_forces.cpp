#include "fluid_forces.h"
#include "parallel.h"

#include "kernel.h"

#include <cmath>
#include <omp.h>

namespace magchain::sph {

template <typename Kernel>
FluidRateSummary compute_fluid_rates(ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                                     const ViscousModel& viscous, double body_force_x,
                                     double body_force_y) {
  const std::size_t n = p.size();
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* volume = p.current_volume.data();
  const double* pressure = p.pressure.data();
  const double* ux = p.velocity_x.data();
  const double* uy = p.velocity_y.data();
  const double* wx = p.viscous_vx.data();
  const double* wy = p.viscous_vy.data();
  // 1/K_j for fluid neighbours, 0 for boundary ones (they take 1/K_i, see the header).
  const double* kappa = p.inverse_viscous_moment.data();
  const bool corrected = viscous.corrected;
  const double two_eta = 2.0 * viscous.viscosity;
  const double regularisation = 0.01 * viscous.smoothing_length * viscous.smoothing_length;
  const double support_squared = kernel.support_squared;
  double max_a2 = 0, max_v2 = 0;
  bool finite = true;
  std::size_t first_bad = 0;

#pragma omp parallel for schedule(static) if (n >= parallel_threshold) reduction(max               \
                                                                                 : max_a2, max_v2)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i)) {
      p.ax[i] = p.ay[i] = p.drho_dt[i] = 0.0;
      p.inverse_viscous_moment_next[i] = 0.0;
      continue;
    }
    const double xi = x[i], yi = y[i];
    const double p_i = pressure[i];
    const double ux_i = ux[i], uy_i = uy[i];
    const double wx_i = wx[i], wy_i = wy[i];
    const double kappa_i = corrected ? kappa[i] : 1.0;
    double ax = 0, ay = 0, div = 0, moment_sum = 0;
    const std::uint32_t cell = cells.cell_of_particle(i);
    const CellList::NeighbourSpan* spans = cells.neighbour_spans(cell);
    for (int k = 0; k < cells.neighbour_span_count(cell); ++k) {
      const double xs = xi - spans[k].shift_x;
      const std::uint32_t jend = cells.span_end(spans[k]);
      // Branch-free pair loop over a contiguous span: particles beyond the support get
      // f = 0, and j = i adds nothing (dx = dy = r = 0), so the loop vectorises.
#pragma omp simd simdlen(4) reduction(+ : ax, ay, div, moment_sum)
      for (std::uint32_t j = cells.span_begin(spans[k]); j < jend; ++j) {
        const double dx = xs - x[j];
        const double dy = yi - y[j];
        const double r2 = dx * dx + dy * dy;
        const double f =
            r2 < support_squared ? kernel.gradient_factor_branchless(std::sqrt(r2)) : 0.0;
        const double v_j = volume[j];
        // continuity: V_j (v_i - v_j) . grad W, grad W = (dx, dy) f
        div += v_j * ((ux_i - ux[j]) * dx + (uy_i - uy[j]) * dy) * f;
        // pressure and Morris viscosity, both times V_j / rho_i (applied after the loop)
        const double pressure_term = -(p_i + pressure[j]) * f;
        const double g = r2 * f / (r2 + regularisation); // r.grad W / (r^2 + 0.01 h^2)
        moment_sum += v_j * r2 * g;
        const double kappa_j = corrected ? (kappa[j] > 0.0 ? kappa[j] : kappa_i) : 1.0;
        const double viscous_term = two_eta * g * 0.5 * (kappa_i + kappa_j);
        ax += v_j * (pressure_term * dx + viscous_term * (wx_i - wx[j]));
        ay += v_j * (pressure_term * dy + viscous_term * (wy_i - wy[j]));
      }
    }
    const double rho_i = p.density[i];
    ax = ax / rho_i + body_force_x;
    ay = ay / rho_i + body_force_y;
    p.ax[i] = ax;
    p.ay[i] = ay;
    p.drho_dt[i] = rho_i * div;
    // 1/K_i with K_i = -moment_sum/2 (a particle without neighbours keeps K = 1)
    p.inverse_viscous_moment_next[i] = moment_sum < 0.0 ? -2.0 / moment_sum : 1.0;
    const double a2 = ax * ax + ay * ay;
    max_a2 = a2 > max_a2 ? a2 : max_a2;
    const double v2 = ux_i * ux_i + uy_i * uy_i;
    max_v2 = v2 > max_v2 ? v2 : max_v2;
  }
  FluidRateSummary summary;
  summary.max_acceleration = std::sqrt(max_a2);
  summary.max_speed = std::sqrt(max_v2);
  if (!std::isfinite(max_a2) || !std::isfinite(max_v2)) {
    finite = false;
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(p.ax[i]) || !std::isfinite(p.ay[i]) || !std::isfinite(p.drho_dt[i])) {
        first_bad = i;
        break;
      }
  }
  summary.finite = finite;
  summary.first_bad = first_bad;
  return summary;
}

template <typename Kernel>
void compute_boundary_loads(const ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                            const ViscousModel& viscous, const std::vector<RigidMotion>& motions,
                            std::vector<BodyLoad>& loads, std::vector<BodyLoad>& scratch) {
  const std::size_t n = p.size();
  const std::size_t bodies = loads.size();
  const int threads = omp_get_max_threads();
  scratch.assign(bodies * threads, BodyLoad{});
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double two_eta = 2.0 * viscous.viscosity;
  const double regularisation = 0.01 * viscous.smoothing_length * viscous.smoothing_length;
  const double length = cells.length();

#pragma omp parallel if (n >= parallel_threshold)
  {
    BodyLoad* mine = &scratch[bodies * omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t j = 0; j < n; ++j) {
      if (p.is_fluid(j))
        continue;
      // Force on boundary particle j = - sum over fluid i of m_i a_i(from j).
      double fx = 0, fy = 0;
      const double rho_j = p.density[j], p_j = p.pressure[j];
      const double wx_j = p.viscous_vx[j], wy_j = p.viscous_vy[j];
      cells.for_each_neighbour(
          x[j], y[j], cells.cell_of_particle(j), kernel.support_squared, x, y, j,
          [&](std::size_t i, double dx, double dy, double r2) {
            if (!p.is_fluid(i))
              return;
            // (dx, dy) = r_j - r_i = -r_ij, so grad_i W_ij = -(dx, dy) f.
            const double f = kernel.gradient_factor(std::sqrt(r2));
            const double common =
                p.mass[i] * p.current_volume[j] / p.density[i]; // m_i m_j/(rho_i rho_j)
            const double pressure_term = -(p.pressure[i] + p_j) * f;
            const double correction = viscous.corrected ? p.inverse_viscous_moment[i] : 1.0;
            const double viscous_term = two_eta * r2 * f / (r2 + regularisation) * correction;
            // m_i a_i(from j) = common * (pressure_term * (-dx) + viscous_term * (w_i - w_j))
            fx -= common * (-pressure_term * dx + viscous_term * (p.viscous_vx[i] - wx_j));
            fy -= common * (-pressure_term * dy + viscous_term * (p.viscous_vy[i] - wy_j));
          });
      const RigidMotion& m = motions[p.body[j]];
      double rx = x[j] - m.centre_x;
      rx -= length * std::round(rx / length);
      const double ry = y[j] - m.centre_y;
      BodyLoad& load = mine[p.body[j]];
      load.force_x += fx;
      load.force_y += fy;
      load.torque += rx * fy - ry * fx;
    }
  }
  for (std::size_t b = 0; b < bodies; ++b) {
    loads[b] = BodyLoad{};
    for (int t = 0; t < threads; ++t) {
      loads[b].force_x += scratch[bodies * t + b].force_x;
      loads[b].force_y += scratch[bodies * t + b].force_y;
      loads[b].torque += scratch[bodies * t + b].torque;
    }
  }
}

#define MAGCHAIN_INSTANTIATE(K)                                                                    \
  template FluidRateSummary compute_fluid_rates<K>(ParticleArrays&, const CellList&, const K&,     \
                                                   const ViscousModel&, double, double);           \
  template void compute_boundary_loads<K>(const ParticleArrays&, const CellList&, const K&,        \
                                          const ViscousModel&, const std::vector<RigidMotion>&,    \
                                          std::vector<BodyLoad>&, std::vector<BodyLoad>&);
MAGCHAIN_INSTANTIATE(WendlandC2)
MAGCHAIN_INSTANTIATE(QuinticSpline)
#undef MAGCHAIN_INSTANTIATE

} // namespace magchain::sph

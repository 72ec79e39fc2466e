#include "fluid_forces.h"
#include "parallel.h"
#include "periodic.h"

#include "kernel.h"
#include "pair_terms.h"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace magchain::sph {

namespace {
// loads[b] = sum over threads t of scratch[bodies * t + b].
void sum_thread_loads(const std::vector<BodyLoad>& scratch, int threads,
                      std::vector<BodyLoad>& loads) {
  std::fill(loads.begin(), loads.end(), BodyLoad{});
  add_thread_loads(scratch, threads, loads);
}
} // namespace

template <typename Kernel>
FluidRateSummary compute_fluid_rates(ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                                     const ViscousModel& viscous, double body_force_x,
                                     double body_force_y, const TransportVelocity& transport) {
  const std::size_t n = p.size();
  const double* sx = p.shift_vx.data(); // dv~ (zero for boundary particles)
  const double* sy = p.shift_vy.data();
  const double* density = p.density.data();
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* volume = p.current_volume.data();
  const double* pressures = p.pressure.data();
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
      p.transport_ax[i] = p.transport_ay[i] = 0.0;
      continue;
    }
    const double xi = x[i], yi = y[i];
    const double sx_i = sx[i], sy_i = sy[i], rho_i_now = density[i];
    const double p_i = pressures[i];
    const double ux_i = ux[i], uy_i = uy[i];
    const double wx_i = wx[i], wy_i = wy[i];
    const double kappa_i = corrected ? kappa[i] : 1.0;
    double ax = 0, ay = 0, div = 0, moment_sum = 0, background_x = 0, background_y = 0;
    const std::uint32_t cell = cells.cell_of_particle(i);
    const CellList::NeighbourSpan* spans = cells.neighbour_spans(cell);
    for (int k = 0; k < cells.neighbour_span_count(cell); ++k) {
      const double xs = xi - spans[k].shift_x;
      const std::uint32_t jend = cells.span_end(spans[k]);
      // Branch-free pair loop over a contiguous span: particles beyond the support get
      // f = 0, and j = i adds nothing (dx = dy = r = 0), so the loop vectorises.
#pragma omp simd simdlen(4) reduction(+ : ax, ay, div, moment_sum, background_x, background_y)
      for (std::uint32_t j = cells.span_begin(spans[k]); j < jend; ++j) {
        const double dx = xs - x[j];
        const double dy = yi - y[j];
        const double r2 = dx * dx + dy * dy;
        const double f =
            r2 < support_squared ? kernel.gradient_factor_branchless(std::sqrt(r2)) : 0.0;
        const double v_j = volume[j];
        // continuity: V_j (v_i - v_j) . grad W, grad W = (dx, dy) f, plus the convective
        // term of the motion with v~: dv~_i . grad rho_i / rho_i, grad rho = sum V_j (rho_j -
        // rho_i) grad W
        div += v_j * velocity_divergence_term(ux_i - ux[j], uy_i - uy[j], dx, dy, f) +
               v_j * (density[j] - rho_i_now) / rho_i_now * (sx_i * dx + sy_i * dy) * f;
        // (A_i + A_j) . grad W with A = rho v (x) dv~
        const double shift_i = transport_flux(rho_i_now, sx_i, sy_i, dx, dy) * f;
        const double shift_j = transport_flux(density[j], sx[j], sy[j], dx, dy) * f;
        background_x += v_j * dx * f;
        background_y += v_j * dy * f;
        // pressure and Morris viscosity, both times V_j / rho_i (applied after the loop)
        const double pressure_ij = pressure_term(p_i, pressures[j], f);
        const double g = morris_factor(r2, f, regularisation);
        moment_sum += v_j * r2 * g;
        const double viscous_ij =
            viscous_term(two_eta, g, viscous_correction(corrected, kappa_i, kappa[j]));
        ax += v_j *
              (pressure_ij * dx + viscous_ij * (wx_i - wx[j]) + ux_i * shift_i + ux[j] * shift_j);
        ay += v_j *
              (pressure_ij * dy + viscous_ij * (wy_i - wy[j]) + uy_i * shift_i + uy[j] * shift_j);
      }
    }
    const double rho_i = p.density[i];
    // b_i = -(2 p_t / rho_i) sum_j V_j grad W
    p.transport_ax[i] =
        transport.enabled() ? -2.0 * transport.background_pressure * background_x / rho_i : 0.0;
    p.transport_ay[i] =
        transport.enabled() ? -2.0 * transport.background_pressure * background_y / rho_i : 0.0;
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
                            std::vector<BodyLoad>& loads, std::vector<BodyLoad>& scratch,
                            const TransportVelocity&) {
  const std::size_t n = p.size();
  const std::size_t bodies = loads.size();
  const int threads = omp_get_max_threads();
  scratch.assign(bodies * threads, BodyLoad{});
  const double* x = p.x.data();
  const double* y = p.y.data();
  const bool corrected = viscous.corrected;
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
      double fx = 0, fy = 0, lever = 0;
      const double p_j = p.pressure[j];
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
            const double pressure_ij = pressure_term(p.pressure[i], p_j, f);
            const double viscous_ij =
                viscous_term(two_eta, morris_factor(r2, f, regularisation),
                             viscous_correction(corrected, p.inverse_viscous_moment[i], 0.0));
            // A_i . grad_i W_ij (A_j = 0 on a boundary particle), zero without dv~
            const double shift_i =
                -transport_flux(p.density[i], p.shift_vx[i], p.shift_vy[i], dx, dy) * f;
            // m_i a_i(from j) = common (pressure_ij (-dx) + viscous_ij (w_i - w_j) + v_i shift_i)
            const double pair_fx =
                -common * (-pressure_ij * dx + viscous_ij * (p.viscous_vx[i] - wx_j) +
                           p.velocity_x[i] * shift_i);
            const double pair_fy =
                -common * (-pressure_ij * dy + viscous_ij * (p.viscous_vy[i] - wy_j) +
                           p.velocity_y[i] * shift_i);
            fx += pair_fx;
            fy += pair_fy;
            // midpoint lever arm (fluid_forces.h): (r_m - r_j) x F_j, r_m - r_j = (r_i - r_j)/2
            lever += 0.5 * (-dx * pair_fy + dy * pair_fx);
          });
      const RigidMotion& m = motions[p.body[j]];
      double rx = x[j] - m.center_x;
      rx = nearest_image(rx, length);
      const double ry = y[j] - m.center_y;
      BodyLoad& load = mine[p.body[j]];
      load.force_x += fx;
      load.force_y += fy;
      load.torque += rx * fy - ry * fx + lever;
    }
  }
  sum_thread_loads(scratch, threads, loads);
}

namespace {
// Pair sums of the symmetric evaluation: force_x/y, continuity_sum, moment_sum, lever_torque
// and (Transport) the background-pressure sums in transport_ax/y.
template <bool Transport, typename Kernel>
void symmetric_pair_sums(ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                         const ViscousModel& viscous) {
  const std::size_t n = p.size();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict volume = p.current_volume.data();
  const double* __restrict pressure = p.pressure.data();
  const double* __restrict ux = p.velocity_x.data();
  const double* __restrict uy = p.velocity_y.data();
  const double* __restrict wx = p.viscous_vx.data();
  const double* __restrict wy = p.viscous_vy.data();
  const double* __restrict kappa = p.inverse_viscous_moment.data(); // 0 for boundary particles
  const std::uint8_t* __restrict kind = p.kind.data();
  double* __restrict force_x = p.force_x.data();
  double* __restrict force_y = p.force_y.data();
  double* __restrict continuity = p.continuity_sum.data();
  double* __restrict moment = p.moment_sum.data();
  double* __restrict lever = p.lever_torque.data();
  const double* __restrict sx = p.shift_vx.data(); // dv~, zero for boundary particles
  const double* __restrict sy = p.shift_vy.data();
  const double* __restrict density = p.density.data();
  double* __restrict background_x = p.transport_ax.data(); // sum V_i V_j grad W (scaled later)
  double* __restrict background_y = p.transport_ay.data();
  double* __restrict coupling = p.viscous_coupling.data();
  const bool corrected = viscous.corrected;
  const double two_eta = 2.0 * viscous.viscosity;
  const double regularisation = 0.01 * viscous.smoothing_length * viscous.smoothing_length;
  const double support_squared = kernel.support_squared;
  const bool parallel = n >= parallel_threshold;

#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t i = 0; i < n; ++i)
    force_x[i] = force_y[i] = continuity[i] = moment[i] = lever[i] = background_x[i] =
        background_y[i] = coupling[i] = 0.0;

  // Pairs of cells in rows cy..cy+reach are touched from row cy: strips of `reach`
  // rows, even strips first, then odd ones, never write to the same particle at once.
  const long reach = CellList::subdivisions;
  const long strips = (cells.cells_y() + reach - 1) / reach;
  for (int colour = 0; colour < 2; ++colour) {
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
    for (long strip = colour; strip < strips; strip += 2) {
      const long row_end = std::min(cells.cells_y(), (strip + 1) * reach);
      const std::uint32_t i_begin = cells.row_begin(strip * reach);
      const std::uint32_t i_end = cells.row_begin(row_end);
      for (std::uint32_t i = i_begin; i < i_end; ++i) {
        const double xi = x[i], yi = y[i];
        const double p_i = pressure[i], v_i = volume[i];
        const double ux_i = ux[i], uy_i = uy[i];
        const double wx_i = wx[i], wy_i = wy[i];
        const double kappa_i = kappa[i];
        const double sx_i = Transport ? sx[i] : 0.0, sy_i = Transport ? sy[i] : 0.0;
        const double rho_i = Transport ? density[i] : 0.0;
        const double fluid_i = kind[i] == 0 ? 1.0 : 0.0;
        double fx_i = 0, fy_i = 0, continuity_i = 0, moment_i = 0, lever_i = 0;
        double background_x_i = 0, background_y_i = 0, coupling_i = 0;
        const double boundary_i = 1.0 - fluid_i;
        const std::uint32_t cell = cells.cell_of_particle(i);
        const CellList::NeighbourSpan* spans = cells.forward_spans(cell);
        for (int k = 0; k < cells.forward_span_count(cell); ++k) {
          const double xs = xi - spans[k].shift_x;
          const std::uint32_t j_begin = k == 0 ? i + 1 : cells.span_begin(spans[k]);
          const std::uint32_t j_end = cells.span_end(spans[k]);
#pragma omp simd simdlen(4) reduction(+ : fx_i, fy_i, continuity_i, moment_i, lever_i,          \
                                               background_x_i, background_y_i, coupling_i)
          for (std::uint32_t j = j_begin; j < j_end; ++j) {
            const double dx = xs - x[j];
            const double dy = yi - y[j];
            const double r2 = dx * dx + dy * dy;
            const double fluid_j = kind[j] == 0 ? 1.0 : 0.0;
            // Boundary-boundary pairs do not interact.
            const bool interacting = r2 < support_squared && fluid_i + fluid_j > 0.0;
            const double f = interacting ? kernel.gradient_factor_branchless(std::sqrt(r2)) : 0.0;
            const double v_j = volume[j];
            // continuity: (v_i - v_j) . grad_i W_ij, weighted by V_j for i and V_i for j
            const double velocity_divergence =
                velocity_divergence_term(ux_i - ux[j], uy_i - uy[j], dx, dy, f);
            continuity_i += v_j * velocity_divergence;
            continuity[j] += v_i * velocity_divergence;
            if constexpr (Transport) {
              // convective term of the motion with v~: dv~ . grad rho / rho for i and j
              const double density_difference = density[j] - rho_i;
              continuity_i += v_j * density_difference / rho_i * (sx_i * dx + sy_i * dy) * f;
              continuity[j] +=
                  v_i * density_difference / density[j] * (sx[j] * dx + sy[j] * dy) * f;
            }
            const double g = morris_factor(r2, f, regularisation);
            moment_i += v_j * r2 * g;
            moment[j] += v_i * r2 * g;
            // Pair force on i (and minus it on j): V_i V_j [-(p_i + p_j) grad W + 2 eta G c v~_ij]
            const double pressure_ij = pressure_term(p_i, pressure[j], f);
            const double viscous_ij =
                viscous_term(two_eta, g, viscous_correction(corrected, kappa_i, kappa[j]));
            const double pair = v_i * v_j;
            double pair_fx = pair * (pressure_ij * dx + viscous_ij * (wx_i - wx[j]));
            double pair_fy = pair * (pressure_ij * dy + viscous_ij * (wy_i - wy[j]));
            if constexpr (Transport) {
              // V_i V_j (A_i + A_j) . grad W, (A . grad W)_a = rho v_a (dv~ . grad W)
              const double shift_i = transport_flux(rho_i, sx_i, sy_i, dx, dy);
              const double shift_j = transport_flux(density[j], sx[j], sy[j], dx, dy);
              pair_fx += pair * f * (ux_i * shift_i + ux[j] * shift_j);
              pair_fy += pair * f * (uy_i * shift_i + uy[j] * shift_j);
              // background-pressure sum, antisymmetric like the pressure force
              background_x_i += pair * f * dx;
              background_y_i += pair * f * dy;
              background_x[j] -= pair * f * dx;
              background_y[j] -= pair * f * dy;
            }
            // viscous pair coefficient (BodyLoad::viscous_coupling for boundary particles;
            // FluidRateSummary::max_viscous_rate for fluid ones, where a boundary neighbour
            // counts twice: its no-slip ghost velocity moves against the fluid's)
            coupling_i -= (1.0 + fluid_i * (1.0 - fluid_j)) * pair * viscous_ij;
            coupling[j] -= (1.0 + fluid_j * (1.0 - fluid_i)) * pair * viscous_ij;
            fx_i += pair_fx;
            fy_i += pair_fy;
            force_x[j] -= pair_fx;
            force_y[j] -= pair_fy;
            // A body's torque takes the pair's midpoint as the lever arm (see fluid_forces.h,
            // "Torque on a body"): (r_m - r_b) x F_b = -(r_i - r_j) x F_i / 2 for either order.
            const double cross = dx * pair_fy - dy * pair_fx;
            lever_i -= 0.5 * boundary_i * cross;
            lever[j] -= 0.5 * (1.0 - fluid_j) * cross;
          }
        }
        force_x[i] += fx_i;
        force_y[i] += fy_i;
        continuity[i] += continuity_i;
        moment[i] += moment_i;
        lever[i] += lever_i;
        background_x[i] += background_x_i;
        background_y[i] += background_y_i;
        coupling[i] += coupling_i;
      }
    }
  }
}
} // namespace

template <typename Kernel>
FluidRateSummary
compute_fluid_rates_symmetric(ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                              const ViscousModel& viscous, double body_force_x, double body_force_y,
                              const std::vector<RigidMotion>& motions, std::vector<BodyLoad>& loads,
                              std::vector<BodyLoad>& scratch, const TransportVelocity& transport) {
  const std::size_t n = p.size();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict ux = p.velocity_x.data();
  const double* __restrict uy = p.velocity_y.data();
  double* __restrict force_x = p.force_x.data();
  double* __restrict force_y = p.force_y.data();
  double* __restrict continuity = p.continuity_sum.data();
  double* __restrict moment = p.moment_sum.data();
  double* __restrict lever = p.lever_torque.data();
  const bool parallel = n >= parallel_threshold;
  if (transport.enabled())
    symmetric_pair_sums<true>(p, cells, kernel, viscous);
  else
    symmetric_pair_sums<false>(p, cells, kernel, viscous);

  // Rates of the fluid particles and loads of the bodies.
  const int threads = parallel ? omp_get_max_threads() : 1;
  const std::size_t bodies = loads.size();
  scratch.assign(bodies * threads, BodyLoad{});
  const double length = cells.length();
  double max_a2 = 0, max_v2 = 0, max_viscous_rate = 0;
#pragma omp parallel if (parallel) reduction(max : max_a2, max_v2, max_viscous_rate)
  {
    BodyLoad* mine = &scratch[bodies * omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (p.is_fluid(i)) {
        const double ax = force_x[i] / p.mass[i] + body_force_x;
        const double ay = force_y[i] / p.mass[i] + body_force_y;
        p.ax[i] = ax;
        p.ay[i] = ay;
        p.drho_dt[i] = p.density[i] * continuity[i];
        // 1/K_i with K_i = -moment_sum/2 (a particle without neighbours keeps K = 1)
        p.inverse_viscous_moment_next[i] = moment[i] < 0.0 ? -2.0 / moment[i] : 1.0;
        // b_i = -(2 p_t / m_i) sum_j V_i V_j grad W (the pair sums are in transport_a)
        const double transport_scale = -2.0 * transport.background_pressure / p.mass[i];
        p.transport_ax[i] = transport.enabled() ? transport_scale * p.transport_ax[i] : 0.0;
        p.transport_ay[i] = transport.enabled() ? transport_scale * p.transport_ay[i] : 0.0;
        const double a2 = ax * ax + ay * ay, v2 = ux[i] * ux[i] + uy[i] * uy[i];
        max_viscous_rate = std::max(max_viscous_rate, p.viscous_coupling[i] / p.mass[i]);
        max_a2 = a2 > max_a2 ? a2 : max_a2;
        max_v2 = v2 > max_v2 ? v2 : max_v2;
      } else {
        p.ax[i] = p.ay[i] = p.drho_dt[i] = 0.0;
        p.inverse_viscous_moment_next[i] = 0.0;
        p.transport_ax[i] = p.transport_ay[i] = 0.0;
        const RigidMotion& m = motions[p.body[i]];
        double rx = x[i] - m.center_x;
        rx = nearest_image(rx, length);
        const double ry = y[i] - m.center_y;
        BodyLoad& load = mine[p.body[i]];
        load.force_x += force_x[i];
        load.force_y += force_y[i];
        load.torque += rx * force_y[i] - ry * force_x[i] + lever[i];
        load.viscous_coupling += p.viscous_coupling[i];
      }
    }
  }
  sum_thread_loads(scratch, threads, loads);
  FluidRateSummary summary;
  summary.max_acceleration = std::sqrt(max_a2);
  summary.max_speed = std::sqrt(max_v2);
  summary.max_viscous_rate = max_viscous_rate;
  if (!std::isfinite(max_a2) || !std::isfinite(max_v2)) {
    summary.finite = false;
    for (std::size_t i = 0; i < n; ++i)
      if (p.is_fluid(i) &&
          (!std::isfinite(p.ax[i]) || !std::isfinite(p.ay[i]) || !std::isfinite(p.drho_dt[i]))) {
        summary.first_bad = i;
        break;
      }
  }
  return summary;
}

#define MAGCHAIN_INSTANTIATE(K)                                                                    \
  template FluidRateSummary compute_fluid_rates<K>(ParticleArrays&, const CellList&, const K&,     \
                                                   const ViscousModel&, double, double,            \
                                                   const TransportVelocity&);                      \
  template void compute_boundary_loads<K>(const ParticleArrays&, const CellList&, const K&,        \
                                          const ViscousModel&, const std::vector<RigidMotion>&,    \
                                          std::vector<BodyLoad>&, std::vector<BodyLoad>&,          \
                                          const TransportVelocity&);                               \
  template FluidRateSummary compute_fluid_rates_symmetric<K>(                                      \
      ParticleArrays&, const CellList&, const K&, const ViscousModel&, double, double,             \
      const std::vector<RigidMotion>&, std::vector<BodyLoad>&, std::vector<BodyLoad>&,             \
      const TransportVelocity&);
MAGCHAIN_INSTANTIATE(WendlandC2)
MAGCHAIN_INSTANTIATE(QuinticSpline)
#undef MAGCHAIN_INSTANTIATE

} // namespace magchain::sph

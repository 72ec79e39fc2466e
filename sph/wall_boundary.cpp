#include "wall_boundary.h"
#include "parallel.h"
#include "periodic.h"

#include "kernel.h"

#include <cmath>

namespace magchain::sph {

template <typename Kernel>
void extrapolate_boundary_state(ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                                const LinearEquationOfState& eos,
                                const std::vector<RigidMotion>& motions, double body_force_x,
                                double body_force_y) {
  const std::size_t n = p.size();
  const double length = cells.length();
  const double* x = p.x.data();
  const double* y = p.y.data();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t w = 0; w < n; ++w) {
    if (p.is_fluid(w))
      continue;
    const RigidMotion& m = motions[p.body[w]];
    // Position relative to the body centre, nearest periodic image in x.
    double rx = x[w] - m.center_x;
    rx = nearest_image(rx, length);
    const double ry = y[w] - m.center_y;
    // Rigid-body velocity and acceleration at the particle.
    const double vbx = m.velocity_x - m.angular_velocity * ry;
    const double vby = m.velocity_y + m.angular_velocity * rx;
    const double omega2 = m.angular_velocity * m.angular_velocity;
    const double abx = m.acceleration_x - m.angular_acceleration * ry - omega2 * rx;
    const double aby = m.acceleration_y + m.angular_acceleration * rx - omega2 * ry;
    p.velocity_x[w] = vbx;
    p.velocity_y[w] = vby;

    // Adami et al. (2012) no-slip, applied to the fluid's deviation from the body's rigid
    // velocity field V + omega x (r - c): the ghost velocity is the rigid velocity at the
    // particle minus the Shepard average of the deviation, w = v_b(r_w) - <v_f - v_b(r_f)>.
    // For a translating wall this is Adami's 2 v_w - <v_f>; for a rotating body it makes
    // a fluid co-rotating with the body exactly force-free (the plain form does not: the
    // neighbours' centroid is not the mirror point, and bodies then over-rotate in shear).
    double sum_w = 0, sum_dev_x = 0, sum_dev_y = 0, sum_p = 0, sum_rho_rx = 0, sum_rho_ry = 0;
    const double omega = m.angular_velocity;
    cells.for_each_neighbour(x[w], y[w], cells.cell_of_particle(w), kernel.support_squared, x, y, w,
                             [&](std::size_t f, double dx, double dy, double r2) {
                               if (!p.is_fluid(f))
                                 return;
                               const double wf = kernel.value(std::sqrt(r2));
                               sum_w += wf;
                               // v_b(r_f) = v_b(r_w) + omega x (r_f - r_w), r_f - r_w = -(dx, dy)
                               sum_dev_x += (p.velocity_x[f] - (vbx + omega * dy)) * wf;
                               sum_dev_y += (p.velocity_y[f] - (vby - omega * dx)) * wf;
                               sum_p += p.pressure[f] * wf;
                               sum_rho_rx += p.density[f] * dx * wf; // dx = x_w - x_f
                               sum_rho_ry += p.density[f] * dy * wf;
                             });
    double pressure, viscous_vx, viscous_vy;
    if (sum_w > 0) {
      pressure =
          (sum_p + (body_force_x - abx) * sum_rho_rx + (body_force_y - aby) * sum_rho_ry) / sum_w;
      viscous_vx = vbx - sum_dev_x / sum_w;
      viscous_vy = vby - sum_dev_y / sum_w;
    } else {
      pressure = eos.background_pressure;
      viscous_vx = vbx;
      viscous_vy = vby;
    }
    p.pressure[w] = pressure;
    p.density[w] = eos.density(pressure);
    p.mass[w] = p.density[w] * p.volume[w];
    p.current_volume[w] = p.volume[w];
    p.viscous_vx[w] = viscous_vx;
    p.viscous_vy[w] = viscous_vy;
  }
}

template void extrapolate_boundary_state<WendlandC2>(ParticleArrays&, const CellList&,
                                                     const WendlandC2&,
                                                     const LinearEquationOfState&,
                                                     const std::vector<RigidMotion>&, double,
                                                     double);
template void extrapolate_boundary_state<QuinticSpline>(ParticleArrays&, const CellList&,
                                                        const QuinticSpline&,
                                                        const LinearEquationOfState&,
                                                        const std::vector<RigidMotion>&, double,
                                                        double);

} // namespace magchain::sph

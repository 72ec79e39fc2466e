#include "implicit_viscosity.h"
#include "parallel.h"

#include "kernel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <omp.h>

namespace magchain::sph {

template <typename Kernel>
bool ImplicitViscousStep::assemble(const ParticleArrays& p, const CellList& cells,
                                   const Kernel& kernel, const ViscousModel& viscous) {
  const std::size_t n = p.size();
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* volume = p.current_volume.data();
  const double* kappa = p.inverse_viscous_moment.data(); // 0 for boundary particles
  const bool corrected = viscous.corrected;
  const double two_eta = 2.0 * viscous.viscosity;
  const double regularisation = 0.01 * viscous.smoothing_length * viscous.smoothing_length;
  const double support_squared = kernel.support_squared;
  const std::size_t stride = stride_;
  bool overflow = false;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold) reduction(|| : overflow)
  for (std::size_t i = 0; i < n; ++i) {
    const bool fluid_i = p.is_fluid(i);
    const double xi = x[i], yi = y[i], v_i = volume[i];
    const double kappa_i = corrected && fluid_i ? kappa[i] : 1.0;
    std::uint32_t* columns = &column_[i * stride];
    double* coefficients = &coefficient_[i * stride];
    std::uint32_t slots = 0;
    double sum = 0, doubled_sum = 0;
    const std::uint32_t cell = cells.cell_of_particle(i);
    const CellList::NeighbourSpan* spans = cells.neighbour_spans(cell);
    for (int k = 0; k < cells.neighbour_span_count(cell) && !overflow; ++k) {
      const double xs = xi - spans[k].shift_x;
      const std::uint32_t j_end = cells.span_end(spans[k]);
      for (std::uint32_t j = cells.span_begin(spans[k]); j < j_end; ++j) {
        const double dx = xs - x[j], dy = yi - y[j];
        const double r2 = dx * dx + dy * dy;
        const bool fluid_j = p.is_fluid(j);
        if (j == i || !(r2 < support_squared) || !(fluid_i || fluid_j))
          continue;
        double c;
        if (fluid_i) {
          // the same pair coefficient as the explicit form (fluid_forces.cpp)
          const double f = kernel.gradient_factor_branchless(std::sqrt(r2));
          const double g = r2 * f / (r2 + regularisation);
          const double correction =
              corrected ? (fluid_j ? 0.5 * (kappa_i + kappa[j]) : kappa_i) : 1.0;
          c = -v_i * volume[j] * two_eta * g * correction;
          if (!(c > 0))
            continue;
          sum += c;
          doubled_sum += fluid_j ? c : 2.0 * c;
        } else {
          c = kernel.value(std::sqrt(r2)); // Shepard weight, normalised below
          if (!(c > 0))
            continue;
          sum += c;
        }
        if (slots == stride) {
          overflow = true;
          break;
        }
        columns[slots] = j;
        coefficients[slots] = c;
        ++slots;
      }
    }
    count_[i] = slots;
    if (fluid_i) {
      diagonal_[i] = sum; // m_i / k and the ghosts' share added by apply()
      coupling_sum_[i] = doubled_sum;
    } else {
      for (std::uint32_t s = 0; s < slots; ++s)
        coefficients[s] /= sum; // beta_jf
      diagonal_[i] = 1.0;
      coupling_sum_[i] = 0.0;
    }
  }
  return !overflow;
}

void ImplicitViscousStep::ghost_linear_part(const ParticleArrays& p, const std::vector<double>& u,
                                            std::vector<double>& out) const {
  const std::size_t n = p.size();
  const std::size_t stride = stride_;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t j = 0; j < n; ++j) {
    if (p.is_fluid(j))
      continue;
    double sum_x = 0, sum_y = 0;
    const std::uint32_t* columns = &column_[j * stride];
    const double* beta = &coefficient_[j * stride];
    for (std::uint32_t s = 0; s < count_[j]; ++s) {
      sum_x += beta[s] * u[2 * columns[s]];
      sum_y += beta[s] * u[2 * columns[s] + 1];
    }
    out[2 * j] = -sum_x;
    out[2 * j + 1] = -sum_y;
  }
}

void ImplicitViscousStep::apply_matrix(const ParticleArrays& p, const std::vector<double>& u,
                                       std::vector<double>& out, double mass_scale,
                                       double viscous_scale) {
  // u, out: both velocity components interleaved, u[2 i] (x) and u[2 i + 1] (y)
  const std::size_t n = p.size();
  const bool parallel = n >= parallel_threshold;
  const std::size_t stride = stride_;
  ghost_linear_part(p, u, ghost_work_);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i)) {
      out[2 * i] = out[2 * i + 1] = 0.0;
      continue;
    }
    const std::uint32_t* columns = &column_[i * stride];
    const double* c = &coefficient_[i * stride];
    double sum_x = 0, sum_y = 0, row = 0;
    for (std::uint32_t s = 0; s < count_[i]; ++s) {
      const std::uint32_t j = columns[s];
      const double* other = p.is_fluid(j) ? &u[2 * j] : &ghost_work_[2 * j];
      row += c[s];
      sum_x += c[s] * other[0];
      sum_y += c[s] * other[1];
    }
    const double mass = mass_scale * p.mass[i] * inverse_kick_;
    out[2 * i] = mass * u[2 * i] + viscous_scale * (row * u[2 * i] - sum_x);
    out[2 * i + 1] = mass * u[2 * i + 1] + viscous_scale * (row * u[2 * i + 1] - sum_y);
  }
}

unsigned int ImplicitViscousStep::solve(const ParticleArrays& p, const std::vector<double>& b,
                                        std::vector<double>& u, double tolerance,
                                        unsigned int max_iterations, double& relative_residual,
                                        bool& converged) {
  // Jacobi-preconditioned BiCGSTAB (van der Vorst 1992) for both velocity components at
  // once: interleaved vectors, one matrix pass for the two, each component with its own
  // scalars, frozen once converged. Boundary entries of every vector stay 0.
  const std::size_t n = p.size();
  const bool parallel = n >= parallel_threshold;
  using Pair = std::array<double, 2>;
  auto dot = [&](const std::vector<double>& a, const std::vector<double>& c) {
    double sum_x = 0, sum_y = 0;
#pragma omp parallel for schedule(static) if (parallel) reduction(+ : sum_x, sum_y)
    for (std::size_t i = 0; i < n; ++i) {
      sum_x += a[2 * i] * c[2 * i];
      sum_y += a[2 * i + 1] * c[2 * i + 1];
    }
    return Pair{{sum_x, sum_y}};
  };
  apply_matrix(p, u, t_, 1.0, theta_);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t k = 0; k < 2 * n; ++k) {
    r_[k] = p.is_fluid(k / 2) ? b[k] - t_[k] : 0.0;
    r0_[k] = r_[k];
    p_[k] = v_[k] = 0.0;
  }
  const Pair b2 = dot(b, b);
  Pair r2 = dot(r_, r_), target{};
  bool done[2];
  for (int c = 0; c < 2; ++c) {
    target[c] = tolerance * tolerance * b2[c];
    done[c] = r2[c] <= target[c];
  }
  auto residual = [&](const Pair& squares) {
    return std::max(b2[0] > 0 ? std::sqrt(squares[0] / b2[0]) : 0.0,
                    b2[1] > 0 ? std::sqrt(squares[1] / b2[1]) : 0.0);
  };
  relative_residual = residual(r2);
  Pair rho{{1, 1}}, alpha{{1, 1}}, omega{{1, 1}};
  bool breakdown = false;
  unsigned int it = 0;
  while (!(done[0] && done[1]) && !breakdown && it < max_iterations) {
    ++it;
    const Pair rho_new = dot(r0_, r_);
    Pair beta{};
    for (int c = 0; c < 2; ++c) {
      if (done[c])
        continue;
      if (rho_new[c] == 0 || omega[c] == 0) {
        breakdown = true;
        continue;
      }
      beta[c] = (rho_new[c] / rho[c]) * (alpha[c] / omega[c]);
      rho[c] = rho_new[c];
    }
    if (breakdown)
      break;
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < 2 * n; ++k) {
      const int c = k & 1;
      p_[k] = done[c] ? 0.0 : r_[k] + beta[c] * (p_[k] - omega[c] * v_[k]);
      y_[k] = p_[k] / diagonal_[k / 2];
    }
    apply_matrix(p, y_, v_, 1.0, theta_);
    const Pair r0v = dot(r0_, v_);
    for (int c = 0; c < 2; ++c)
      alpha[c] = done[c] || r0v[c] == 0 ? 0.0 : rho[c] / r0v[c];
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < 2 * n; ++k) {
      const int c = k & 1;
      s_[k] = r_[k] - alpha[c] * v_[k];
      z_[k] = s_[k] / diagonal_[k / 2];
    }
    const Pair s2 = dot(s_, s_);
    bool half[2]; // converged at the half step: u += alpha y only
    for (int c = 0; c < 2; ++c)
      half[c] = !done[c] && s2[c] <= target[c];
    apply_matrix(p, z_, t_, 1.0, theta_);
    const Pair tt = dot(t_, t_), ts = dot(t_, s_);
    for (int c = 0; c < 2; ++c)
      omega[c] = done[c] || half[c] || !(tt[c] > 0) ? 0.0 : ts[c] / tt[c];
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < 2 * n; ++k) {
      const int c = k & 1;
      if (done[c])
        continue;
      u[k] += alpha[c] * y_[k] + omega[c] * z_[k];
      r_[k] = s_[k] - omega[c] * t_[k];
    }
    r2 = dot(r_, r_);
    for (int c = 0; c < 2; ++c) {
      if (half[c])
        r2[c] = s2[c];
      done[c] = done[c] || half[c] || r2[c] <= target[c];
    }
    relative_residual = residual(r2);
  }
  converged = done[0] && done[1];
  return it;
}

template <typename Kernel>
ImplicitViscousSummary
ImplicitViscousStep::apply(ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                           const ViscousModel& viscous, double kick, double theta,
                           const std::vector<RigidMotion>& motions, std::vector<BodyLoad>& loads,
                           double tolerance, unsigned int max_iterations) {
  const std::size_t n = p.size();
  const bool parallel = n >= parallel_threshold;
  for (std::vector<double>* v : {&diagonal_, &coupling_sum_, &ghost_x_, &ghost_y_})
    if (v->size() < n)
      v->resize(n);
  for (std::vector<double>* v : {&ghost_work_, &u_, &b_, &r_, &r0_, &p_, &v_, &s_, &t_, &y_, &z_})
    if (v->size() < 2 * n)
      v->resize(2 * n);
  if (count_.size() < n)
    count_.resize(n);
  for (;;) {
    if (column_.size() < n * stride_) {
      column_.resize(n * stride_);
      coefficient_.resize(n * stride_);
    }
    if (assemble(p, cells, kernel, viscous))
      break;
    stride_ *= 2; // a particle with more neighbours than slots: rare, once
  }
  inverse_kick_ = 1.0 / kick;
  theta_ = theta;
  const std::size_t stride = stride_;

  // The ghosts' rigid part g_j = w_j + sum_f beta_jf v_f^n (w_j: wall_boundary.cpp at v^n).
  const double* wx = p.viscous_vx.data();
  const double* wy = p.viscous_vy.data();
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t j = 0; j < n; ++j) {
    if (p.is_fluid(j))
      continue;
    double gx = wx[j], gy = wy[j];
    const std::uint32_t* columns = &column_[j * stride];
    const double* beta = &coefficient_[j * stride];
    for (std::uint32_t s = 0; s < count_[j]; ++s) {
      gx += beta[s] * p.velocity_x[columns[s]];
      gy += beta[s] * p.velocity_y[columns[s]];
    }
    ghost_x_[j] = gx;
    ghost_y_[j] = gy;
  }
  // The old velocity's viscous part V(v^{n-1/2}) (in t_), for theta < 1.
  const bool old_part = theta < 1.0;
  if (old_part) {
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t i = 0; i < n; ++i) {
      const bool fluid = p.is_fluid(i);
      r_[2 * i] = fluid ? p.vx[i] : 0.0;
      r_[2 * i + 1] = fluid ? p.vy[i] : 0.0;
    }
    apply_matrix(p, r_, t_, 0.0, 1.0);
  }
  // Right-hand side, first guess, the Jacobi diagonal.
  double max_rate = 0;
#pragma omp parallel for schedule(static) if (parallel) reduction(max : max_rate)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i)) {
      u_[2 * i] = u_[2 * i + 1] = b_[2 * i] = b_[2 * i + 1] = 0.0;
      continue;
    }
    const double m_over_k = p.mass[i] / kick;
    max_rate = std::max(max_rate, coupling_sum_[i] / p.mass[i]);
    double bx = m_over_k * (p.vx[i] + kick * p.ax[i]);
    double by = m_over_k * (p.vy[i] + kick * p.ay[i]);
    double ghost_share = 0; // sum_j c_ij beta_ji
    const std::uint32_t* columns = &column_[i * stride];
    const double* c = &coefficient_[i * stride];
    for (std::uint32_t s = 0; s < count_[i]; ++s) {
      const std::uint32_t j = columns[s];
      if (p.is_fluid(j))
        continue;
      bx += c[s] * ghost_x_[j];
      by += c[s] * ghost_y_[j];
      const std::uint32_t* ghost_columns = &column_[j * stride];
      for (std::uint32_t q = 0; q < count_[j]; ++q)
        if (ghost_columns[q] == i) {
          ghost_share += c[s] * coefficient_[j * stride + q];
          break;
        }
    }
    diagonal_[i] = m_over_k + theta * (diagonal_[i] + ghost_share);
    if (old_part) {
      bx -= (1.0 - theta) * t_[2 * i];
      by -= (1.0 - theta) * t_[2 * i + 1];
    }
    b_[2 * i] = bx;
    b_[2 * i + 1] = by;
    // first guess v^{n-1/2} + dt a^{n-1} = 2 v^n - v^{n-1/2} (the last step's acceleration)
    u_[2 * i] = 2.0 * p.velocity_x[i] - p.vx[i];
    u_[2 * i + 1] = 2.0 * p.velocity_y[i] - p.vy[i];
  }

  ImplicitViscousSummary summary;
  summary.max_viscous_rate = max_rate;
  summary.iterations =
      solve(p, b_, u_, tolerance, max_iterations, summary.relative_residual, summary.converged);

  // ubar = theta u + (1 - theta) v^{n-1/2}, its ghost velocities, then the viscous
  // accelerations and body loads from the pair terms at ubar.
  if (old_part) {
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t i = 0; i < n; ++i)
      if (p.is_fluid(i)) {
        u_[2 * i] = theta * u_[2 * i] + (1.0 - theta) * p.vx[i];
        u_[2 * i + 1] = theta * u_[2 * i + 1] + (1.0 - theta) * p.vy[i];
      }
  }
  ghost_linear_part(p, u_, ghost_work_);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t j = 0; j < n; ++j)
    if (!p.is_fluid(j)) {
      p.viscous_vx[j] = ghost_x_[j] + ghost_work_[2 * j];
      p.viscous_vy[j] = ghost_y_[j] + ghost_work_[2 * j + 1];
    }
  const int threads = parallel ? omp_get_max_threads() : 1;
  const std::size_t bodies = loads.size();
  scratch_.assign(bodies * threads, BodyLoad{});
  const double length = cells.length();
  double max_a2 = 0;
#pragma omp parallel if (parallel) reduction(max : max_a2)
  {
    BodyLoad* mine = &scratch_[bodies * omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.is_fluid(i))
        continue;
      double fx = 0, fy = 0;
      const std::uint32_t* columns = &column_[i * stride];
      const double* coefficients = &coefficient_[i * stride];
      for (std::uint32_t s = 0; s < count_[i]; ++s) {
        const std::uint32_t j = columns[s];
        const double c = coefficients[s];
        if (p.is_fluid(j)) {
          fx += c * (u_[2 * j] - u_[2 * i]);
          fy += c * (u_[2 * j + 1] - u_[2 * i + 1]);
          continue;
        }
        // fluid-boundary pair: force c (w_j - u_i) on i, its reaction on the body of j
        const double pair_fx = c * (wx[j] - u_[2 * i]), pair_fy = c * (wy[j] - u_[2 * i + 1]);
        fx += pair_fx;
        fy += pair_fy;
        const RigidMotion& m = motions[p.body[j]];
        double dx = p.x[i] - p.x[j];
        dx -= length * std::round(dx / length);
        const double dy = p.y[i] - p.y[j];
        double rx = p.x[j] - m.centre_x;
        rx -= length * std::round(rx / length);
        // lever: the pair midpoint, (r_j - c) + (r_i - r_j)/2
        const double lever_x = rx + 0.5 * dx, lever_y = p.y[j] - m.centre_y + 0.5 * dy;
        BodyLoad& load = mine[p.body[j]];
        load.force_x -= pair_fx;
        load.force_y -= pair_fy;
        load.torque -= lever_x * pair_fy - lever_y * pair_fx;
        load.viscous_coupling += c;
      }
      p.ax[i] += fx / p.mass[i];
      p.ay[i] += fy / p.mass[i];
      max_a2 = std::max(max_a2, p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i]);
    }
  }
  for (std::size_t b = 0; b < bodies; ++b)
    for (int t = 0; t < threads; ++t) {
      const BodyLoad& s = scratch_[bodies * t + b];
      loads[b].force_x += s.force_x;
      loads[b].force_y += s.force_y;
      loads[b].torque += s.torque;
      loads[b].viscous_coupling += s.viscous_coupling;
    }
  summary.max_acceleration = std::sqrt(max_a2);
  return summary;
}

#define MAGCHAIN_INSTANTIATE(K)                                                                    \
  template ImplicitViscousSummary ImplicitViscousStep::apply<K>(                                   \
      ParticleArrays&, const CellList&, const K&, const ViscousModel&, double, double,             \
      const std::vector<RigidMotion>&, std::vector<BodyLoad>&, double, unsigned int);
MAGCHAIN_INSTANTIATE(WendlandC2)
MAGCHAIN_INSTANTIATE(QuinticSpline)
#undef MAGCHAIN_INSTANTIATE

} // namespace magchain::sph

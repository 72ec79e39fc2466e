#include "implicit_viscosity.h"
#include "parallel.h"
#include "periodic.h"

#include "kernel.h"
#include "pair_terms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <omp.h>
#include <stdexcept>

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
    float* coefficients = &coefficient_[i * stride];
    std::uint32_t slots = 0;
    double sum = 0, doubled_sum = 0;
    auto add_neighbour = [&](std::uint32_t j, double, double, double r2) {
      const bool fluid_j = p.is_fluid(j);
      if (!(fluid_i || fluid_j))
        return;
      double c;
      if (fluid_i) {
        // the same pair coefficient as the explicit form (fluid_forces.cpp)
        const double f = kernel.gradient_factor_branchless(std::sqrt(r2));
        const double g = morris_factor(r2, f, regularisation);
        const double correction = viscous_correction(corrected, kappa_i, kappa[j]);
        c = -v_i * volume[j] * two_eta * g * correction;
        c = static_cast<float>(c); // stored in single precision; sums use the stored value
        if (!(c > 0))
          return;
        sum += c;
        doubled_sum += fluid_j ? c : 2.0 * c;
      } else {
        c = static_cast<float>(kernel.value(std::sqrt(r2))); // Shepard weight, normalised below
        if (!(c > 0))
          return;
        sum += c;
      }
      if (slots == stride) {
        overflow = true;
        return;
      }
      columns[slots] = j;
      coefficients[slots] = c;
      ++slots;
    };
    cells.for_each_neighbour(xi, yi, cells.cell_of_particle(i), support_squared, x, y, i,
                             add_neighbour);
    count_[i] = slots;
    if (fluid_i) {
      row_sum_[i] = sum;
      diagonal_[i] = sum; // m_i / k and the ghosts' share added by apply()
      coupling_sum_[i] = doubled_sum;
    } else {
      for (std::uint32_t s = 0; s < slots; ++s)
        coefficients[s] /= sum; // beta_jf
      row_sum_[i] = 0.0;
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
    if (p.is_fluid(j)) {
      out[2 * j] = u[2 * j];
      out[2 * j + 1] = u[2 * j + 1];
      continue;
    }
    double sum_x = 0, sum_y = 0;
    const std::uint32_t* columns = &column_[j * stride];
    const float* beta = &coefficient_[j * stride];
    for (std::uint32_t s = 0; s < count_[j]; ++s) {
      sum_x += beta[s] * u[2 * columns[s]];
      sum_y += beta[s] * u[2 * columns[s] + 1];
    }
    double ghost_x = -sum_x, ghost_y = -sum_y;
    if (body_count_ > 0 && body_slot_[j] >= 0) {
      // g_j = (1 + sum beta) V + omega x rho_j, unknowns (V, a omega) of the body's slot
      const std::int32_t slot = body_slot_[j];
      const double* q = &u[particle_entries_ + 3 * slot];
      const double omega = q[2] / bodies_->bodies[slot].radius;
      ghost_x += translation_factor_[j] * q[0] - omega * arm_y_[j];
      ghost_y += translation_factor_[j] * q[1] + omega * arm_x_[j];
    }
    out[2 * j] = ghost_x;
    out[2 * j + 1] = ghost_y;
  }
}

std::array<double, 2> ImplicitViscousStep::pair_lever(const ParticleArrays& p, std::size_t i,
                                                      std::size_t j) const {
  double dx = p.x[i] - p.x[j];
  dx = nearest_image(dx, length_);
  return {{lever_x_[j] + 0.5 * dx, lever_y_[j] + 0.5 * (p.y[i] - p.y[j])}};
}

void ImplicitViscousStep::setup_bodies(const ParticleArrays& p,
                                       const std::vector<RigidMotion>& motions,
                                       const ImplicitBodySystem& bodies) {
  const std::size_t n = p.size();
  slot_of_body_.assign(motions.size(), -1);
  for (std::size_t s = 0; s < body_count_; ++s) {
    const ImplicitBody& body = bodies.bodies[s];
    if (body.body >= motions.size() || !(body.radius > 0))
      throw std::invalid_argument("ImplicitViscousStep: a solved body needs a valid index and "
                                  "radius > 0");
    slot_of_body_[body.body] = static_cast<std::int32_t>(s);
  }
  for (std::vector<double>* v : {&translation_factor_, &lever_x_, &lever_y_, &arm_x_, &arm_y_})
    if (v->size() < n)
      v->resize(n);
  if (body_slot_.size() < n)
    body_slot_.resize(n);
  const std::size_t stride = stride_;
  const double length = length_;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t j = 0; j < n; ++j) {
    body_slot_[j] = p.is_fluid(j) ? -1 : slot_of_body_[p.body[j]];
    if (body_slot_[j] < 0)
      continue;
    const RigidMotion& m = motions[p.body[j]];
    double rx = p.x[j] - m.center_x;
    rx = nearest_image(rx, length);
    const double ry = p.y[j] - m.center_y;
    // rho_j = (r_j - c) + sum_f beta_jf (r_f - c), r_f - c = (r_j - c) - (r_j - r_f)
    double arm_x = rx, arm_y = ry, beta_sum = 0;
    const std::uint32_t* columns = &column_[j * stride];
    const float* beta = &coefficient_[j * stride];
    for (std::uint32_t s = 0; s < count_[j]; ++s) {
      double dx = p.x[j] - p.x[columns[s]];
      dx = nearest_image(dx, length);
      arm_x += beta[s] * (rx - dx);
      arm_y += beta[s] * (ry - (p.y[j] - p.y[columns[s]]));
      beta_sum += beta[s];
    }
    lever_x_[j] = rx;
    lever_y_[j] = ry;
    arm_x_[j] = arm_x;
    arm_y_[j] = arm_y;
    translation_factor_[j] = 1.0 + beta_sum;
  }
  // The fluid rows with a body particle among their neighbours: only they add pair terms to
  // the body rows in apply_matrix.
  if (touches_body_.size() < n)
    touches_body_.resize(n);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    bool touches = false;
    const std::uint32_t* columns = &column_[i * stride];
    for (std::uint32_t s = 0; p.is_fluid(i) && !touches && s < count_[i]; ++s)
      touches = body_slot_[columns[s]] >= 0;
    touches_body_[i] = touches;
  }
}

void ImplicitViscousStep::apply_matrix(const ParticleArrays& p, const std::vector<double>& u,
                                       std::vector<double>& out, double mass_scale,
                                       double viscous_scale) {
  // u, out: both velocity components interleaved, u[2 i] (x) and u[2 i + 1] (y)
  const std::size_t n = p.size();
  const bool parallel = n >= parallel_threshold;
  const std::size_t stride = stride_;
  const std::size_t bodies = body_count_;
  const int threads = parallel ? omp_get_max_threads() : 1;
  if (bodies > 0)
    std::fill(body_scratch_.begin(), body_scratch_.begin() + 3 * bodies * threads, 0.0);
  // w = u at fluid particles, the ghosts' linear part at boundary ones: the row loop
  // below then needs no branch on the neighbour's kind (the body rows' pair terms aside).
  const std::vector<double>& w = ghost_work_;
  ghost_linear_part(p, u, ghost_work_);
#pragma omp parallel if (parallel)
  {
    double* body_sum = bodies > 0 ? &body_scratch_[3 * bodies * omp_get_thread_num()] : nullptr;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.is_fluid(i)) {
        out[2 * i] = out[2 * i + 1] = 0.0;
        continue;
      }
      const std::uint32_t* columns = &column_[i * stride];
      const float* c = &coefficient_[i * stride];
      const std::uint32_t count = count_[i];
      double sum_x = 0, sum_y = 0;
      for (std::uint32_t s = 0; s < count; ++s) {
        const std::uint32_t j = columns[s];
        sum_x += c[s] * w[2 * j];
        sum_y += c[s] * w[2 * j + 1];
      }
      for (std::uint32_t s = 0; body_sum && touches_body_[i] && s < count; ++s) {
        const std::uint32_t j = columns[s];
        const double* other = &w[2 * j];
        if (!p.is_fluid(j) && body_slot_[j] >= 0) {
          // the body row's pair term c (w_j - u_i), as force and torque / a
          const std::int32_t slot = body_slot_[j];
          const double fx = c[s] * (other[0] - u[2 * i]), fy = c[s] * (other[1] - u[2 * i + 1]);
          const auto [lever_x, lever_y] = pair_lever(p, i, j);
          double* sum = body_sum + 3 * slot;
          sum[0] += fx;
          sum[1] += fy;
          sum[2] += (lever_x * fy - lever_y * fx) / bodies_->bodies[slot].radius;
        }
      }
      const double mass = mass_scale * p.mass[i] * inverse_kick_, row = row_sum_[i];
      out[2 * i] = mass * u[2 * i] + viscous_scale * (row * u[2 * i] - sum_x);
      out[2 * i + 1] = mass * u[2 * i + 1] + viscous_scale * (row * u[2 * i + 1] - sum_y);
    }
  }
  // Body rows: (M/k + R) q + scale (pair terms + D omega), rotation scaled by a.
  const std::size_t unknowns = 3 * bodies;
  for (std::size_t row = 0; row < unknowns; ++row) {
    const ImplicitBody& body = bodies_->bodies[row / 3];
    const int component = static_cast<int>(row % 3);
    const std::size_t k = particle_entries_ + row;
    if (!body.free[component]) {
      out[k] = u[k];
      continue;
    }
    double pair_sum = 0;
    for (int t = 0; t < threads; ++t)
      pair_sum += body_scratch_[unknowns * t + row];
    double resistance = 0;
    for (std::size_t column = 0; column < unknowns; ++column)
      resistance += body_resistance_[row * unknowns + column] * u[particle_entries_ + column];
    const double damping =
        component == 2 ? body.rotational_damping / (body.radius * body.radius) * u[k] : 0.0;
    out[k] =
        mass_scale * (body_mass_[row] * u[k] + resistance) + viscous_scale * (pair_sum + damping);
  }
}

unsigned int ImplicitViscousStep::solve(const ParticleArrays& p, const std::vector<double>& b,
                                        std::vector<double>& u, double tolerance,
                                        unsigned int max_iterations, double& relative_residual,
                                        bool& converged) {
  // Jacobi-preconditioned BiCGSTAB (van der Vorst 1992) for both velocity components at
  // once: interleaved vectors, one matrix pass for the two, each component with its own
  // scalars, frozen once converged. Boundary entries of every vector stay 0.
  // With solved bodies the components are coupled (rotation): the two then share every
  // scalar (the dot products summed over all unknowns), which is one BiCGSTAB.
  const std::size_t n = p.size();
  const bool parallel = n >= parallel_threshold;
  const std::size_t total = particle_entries_ + 3 * body_count_;
  const bool coupled = body_count_ > 0;
  using Pair = std::array<double, 2>;
  auto dot = [&](const std::vector<double>& a, const std::vector<double>& c) {
    double sum_x = 0, sum_y = 0;
#pragma omp parallel for schedule(static) if (parallel) reduction(+ : sum_x, sum_y)
    for (std::size_t i = 0; i < n; ++i) {
      sum_x += a[2 * i] * c[2 * i];
      sum_y += a[2 * i + 1] * c[2 * i + 1];
    }
    if (!coupled)
      return Pair{{sum_x, sum_y}};
    double sum = sum_x + sum_y;
    for (std::size_t k = particle_entries_; k < total; ++k)
      sum += a[k] * c[k];
    return Pair{{sum, sum}};
  };
  apply_matrix(p, u, t_, 1.0, theta_);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t k = 0; k < total; ++k) {
    r_[k] = b[k] - t_[k]; // 0 at boundary particles (b and A u are)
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
    for (std::size_t k = 0; k < total; ++k) {
      const int c = k & 1;
      p_[k] = done[c] ? 0.0 : r_[k] + beta[c] * (p_[k] - omega[c] * v_[k]);
      y_[k] = p_[k] / jacobi_[k];
    }
    if (two_level_)
      coarse_.add_correction(p_.data(), y_.data(), 2);
    apply_matrix(p, y_, v_, 1.0, theta_);
    const Pair r0v = dot(r0_, v_);
    for (int c = 0; c < 2; ++c)
      alpha[c] = done[c] || r0v[c] == 0 ? 0.0 : rho[c] / r0v[c];
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < total; ++k) {
      const int c = k & 1;
      s_[k] = r_[k] - alpha[c] * v_[k];
      z_[k] = s_[k] / jacobi_[k];
    }
    if (two_level_)
      coarse_.add_correction(s_.data(), z_.data(), 2);
    const Pair s2 = dot(s_, s_);
    bool half[2]; // converged at the half step: u += alpha y only
    for (int c = 0; c < 2; ++c)
      half[c] = !done[c] && s2[c] <= target[c];
    apply_matrix(p, z_, t_, 1.0, theta_);
    const Pair tt = dot(t_, t_), ts = dot(t_, s_);
    for (int c = 0; c < 2; ++c)
      omega[c] = done[c] || half[c] || !(tt[c] > 0) ? 0.0 : ts[c] / tt[c];
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < total; ++k) {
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

// The coarse correction's aggregates (the fluid particles by cell) and A_c = P^T A P of the
// fluid rows of A: the diagonal, -theta c_ij to a fluid j and, through a boundary j's ghost
// w_j = -sum_f beta_jf u_f, +theta c_ij beta_jf to its fluid f, lumped (the bodies' unknowns
// aside: Jacobi alone).
void ImplicitViscousStep::setup_coarse_correction(const ParticleArrays& p) {
  const std::size_t n = p.size();
  if (!coarse_.has_grid())
    coarse_.set_grid(p, length_, aggregate_spacings_, support_);
  coarse_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    if (p.is_fluid(i))
      coarse_.assign(i, p.x[i], p.y[i]);
  const std::size_t stride = stride_;
  const double theta = theta_;
  coarse_.build([&](std::size_t i, const auto& emit) {
    emit(i, p.mass[i] * inverse_kick_ + theta * row_sum_[i]);
    for (std::uint32_t s = 0; s < count_[i]; ++s) {
      const std::uint32_t j = column_[i * stride + s];
      const double c = theta * coefficient_[i * stride + s];
      if (p.is_fluid(j)) {
        emit(j, -c);
        continue;
      }
      // the ghost's -sum_f beta_jf u_f lumped onto i (sum_f beta_jf = 1): its fluid f lie
      // within a support of j, and the coarse stencil keeps the kernel's reach
      emit(i, c);
    }
  });
}

// l_c of a body unknown: 1 for V, a for omega (the rotation unknown is a omega).
double ImplicitViscousStep::unknown_scale(std::size_t row) const {
  return row % 3 == 2 ? bodies_->bodies[row / 3].radius : 1.0;
}

bool ImplicitViscousStep::unknown_is_free(std::size_t row) const {
  return bodies_->bodies[row / 3].free[row % 3];
}

// The bodies' old unknowns (V, a omega)^{n-1/2}, 0 where prescribed.
double ImplicitViscousStep::old_body_unknown(std::size_t row) const {
  return unknown_is_free(row) ? unknown_scale(row) * bodies_->bodies[row / 3].velocity[row % 3]
                              : 0.0;
}

template <typename Kernel>
void ImplicitViscousStep::size_and_assemble(const ParticleArrays& p, const CellList& cells,
                                            const Kernel& kernel, const ViscousModel& viscous) {
  const std::size_t n = p.size();
  const std::size_t total = particle_entries_ + 3 * body_count_;
  for (std::vector<double>* v : {&row_sum_, &diagonal_, &coupling_sum_, &ghost_x_, &ghost_y_})
    if (v->size() < n)
      v->resize(n);
  for (std::vector<double>* v :
       {&ghost_work_, &u_, &b_, &r_, &r0_, &p_, &v_, &s_, &t_, &y_, &z_, &jacobi_})
    if (v->size() < total)
      v->resize(total);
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
}

// Solved bodies: the ghosts' rigid basis, the scaled inertia M/(l^2 k) and resistance.
void ImplicitViscousStep::setup_body_unknowns(const ParticleArrays& p,
                                              const std::vector<RigidMotion>& motions, double kick,
                                              int threads) {
  const std::size_t body_unknowns = 3 * body_count_;
  const ImplicitBodySystem& bodies = *bodies_;
  if (bodies.resistance && (bodies.resistance->resistance.size() != body_unknowns * body_unknowns ||
                            bodies.resistance->drive.size() != body_unknowns))
    throw std::invalid_argument("ImplicitViscousStep: the bodies' resistance needs 3N x 3N "
                                "entries");
  setup_bodies(p, motions, bodies);
  body_mass_.resize(body_unknowns);
  body_resistance_.assign(body_unknowns * body_unknowns, 0.0);
  if (body_scratch_.size() < 6 * body_unknowns * threads)
    body_scratch_.resize(6 * body_unknowns * threads);
  for (std::size_t row = 0; row < body_unknowns; ++row) {
    const double l = unknown_scale(row);
    body_mass_[row] = bodies.bodies[row / 3].inertia[row % 3] / (l * l * kick);
    if (bodies.resistance && unknown_is_free(row))
      for (std::size_t column = 0; column < body_unknowns; ++column)
        if (unknown_is_free(column))
          body_resistance_[row * body_unknowns + column] =
              bodies.resistance->resistance[row * body_unknowns + column] /
              (l * unknown_scale(column));
  }
}

// The ghosts' rigid part g_j = w_j + sum_f beta_jf v_f^n (w_j: wall_boundary.cpp at v^n); for
// a solved body only its prescribed part (the rest is in the unknowns).
void ImplicitViscousStep::rigid_ghost_parts(const ParticleArrays& p,
                                            const std::vector<RigidMotion>& motions) {
  const std::size_t n = p.size(), stride = stride_;
  const double* wx = p.viscous_vx.data();
  const double* wy = p.viscous_vy.data();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t j = 0; j < n; ++j) {
    if (p.is_fluid(j))
      continue;
    double gx = wx[j], gy = wy[j];
    const std::uint32_t* columns = &column_[j * stride];
    const float* beta = &coefficient_[j * stride];
    for (std::uint32_t s = 0; s < count_[j]; ++s) {
      gx += beta[s] * p.velocity_x[columns[s]];
      gy += beta[s] * p.velocity_y[columns[s]];
    }
    if (body_count_ > 0 && body_slot_[j] >= 0) {
      const ImplicitBody& body = bodies_->bodies[body_slot_[j]];
      const RigidMotion& m = motions[p.body[j]];
      if (body.free[0])
        gx -= translation_factor_[j] * m.velocity_x;
      if (body.free[1])
        gy -= translation_factor_[j] * m.velocity_y;
      if (body.free[2]) {
        gx += m.angular_velocity * arm_y_[j];
        gy -= m.angular_velocity * arm_x_[j];
      }
    }
    ghost_x_[j] = gx;
    ghost_y_[j] = gy;
  }
}

// The old velocity's viscous part V(v^{n-1/2}) into t_ (for theta < 1).
void ImplicitViscousStep::old_viscous_part(const ParticleArrays& p) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    const bool fluid = p.is_fluid(i);
    r_[2 * i] = fluid ? p.vx[i] : 0.0;
    r_[2 * i + 1] = fluid ? p.vy[i] : 0.0;
  }
  for (std::size_t row = 0; row < 3 * body_count_; ++row)
    r_[particle_entries_ + row] = old_body_unknown(row);
  apply_matrix(p, r_, t_, 0.0, 1.0);
}

// The fluid rows: right-hand side, first guess and the Jacobi diagonal; returns the largest
// viscous rate sum_j c_ij / m_i.
double ImplicitViscousStep::fluid_rows(const ParticleArrays& p, double kick, double theta,
                                       bool old_part) {
  const std::size_t n = p.size(), stride = stride_;
  double max_rate = 0;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold) reduction(max : max_rate)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i)) {
      u_[2 * i] = u_[2 * i + 1] = b_[2 * i] = b_[2 * i + 1] = 0.0;
      jacobi_[2 * i] = jacobi_[2 * i + 1] = 1.0;
      continue;
    }
    const double m_over_k = p.mass[i] / kick;
    max_rate = std::max(max_rate, coupling_sum_[i] / p.mass[i]);
    double bx = m_over_k * (p.vx[i] + kick * p.ax[i]);
    double by = m_over_k * (p.vy[i] + kick * p.ay[i]);
    double ghost_share = 0; // sum_j c_ij beta_ji
    const std::uint32_t* columns = &column_[i * stride];
    const float* c = &coefficient_[i * stride];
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
    jacobi_[2 * i] = jacobi_[2 * i + 1] = diagonal_[i];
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
  return max_rate;
}

// The body rows: sum over their pairs of c g_j (the prescribed ghost part, to the right-hand
// side) and of the diagonal's share c dw_j/dq_c . L_c; the loads; the first guess.
void ImplicitViscousStep::body_rows(const ParticleArrays& p,
                                    const std::vector<RigidMotion>& motions,
                                    const std::vector<BodyLoad>& loads, double theta, bool old_part,
                                    int threads) {
  const std::size_t n = p.size(), stride = stride_, body_unknowns = 3 * body_count_;
  const ImplicitBodySystem& bodies = *bodies_;
  std::fill(body_scratch_.begin(), body_scratch_.begin() + 6 * body_count_ * threads, 0.0);
#pragma omp parallel if (n >= parallel_threshold)
  {
    double* sums = &body_scratch_[6 * body_count_ * omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.is_fluid(i))
        continue;
      const std::uint32_t* columns = &column_[i * stride];
      const float* c = &coefficient_[i * stride];
      for (std::uint32_t s = 0; s < count_[i]; ++s) {
        const std::uint32_t j = columns[s];
        if (p.is_fluid(j) || body_slot_[j] < 0)
          continue;
        const std::int32_t slot = body_slot_[j];
        const double a = bodies.bodies[slot].radius;
        const auto [lever_x, lever_y] = pair_lever(p, i, j);
        double* sum = sums + 6 * slot;
        sum[0] += c[s] * ghost_x_[j];
        sum[1] += c[s] * ghost_y_[j];
        sum[2] += c[s] * (lever_x * ghost_y_[j] - lever_y * ghost_x_[j]) / a;
        sum[3] += c[s] * translation_factor_[j];
        sum[4] += c[s] * translation_factor_[j];
        sum[5] += c[s] * (arm_x_[j] * lever_x + arm_y_[j] * lever_y) / (a * a);
      }
    }
  }
  for (std::size_t row = 0; row < body_unknowns; ++row) {
    const std::size_t k = particle_entries_ + row, slot = row / 3;
    const int component = static_cast<int>(row % 3);
    const ImplicitBody& body = bodies.bodies[slot];
    if (!body.free[component]) {
      b_[k] = u_[k] = 0.0;
      jacobi_[k] = 1.0;
      continue;
    }
    double prescribed_ghosts = 0, diagonal_share = 0;
    for (int t = 0; t < threads; ++t) {
      prescribed_ghosts += body_scratch_[6 * body_count_ * t + 6 * slot + component];
      diagonal_share += body_scratch_[6 * body_count_ * t + 6 * slot + 3 + component];
    }
    const BodyLoad& pressure = loads[body.body]; // the fluid's load so far: no viscous part
    const double fluid_load[3] = {pressure.force_x, pressure.force_y, pressure.torque};
    double load = body.external_load[component] + fluid_load[component];
    if (bodies.resistance) {
      load += bodies.resistance->drive[row];
      for (std::size_t column = 0; column < body_unknowns; ++column)
        if (!unknown_is_free(column))
          load -= bodies.resistance->resistance[row * body_unknowns + column] *
                  bodies.bodies[column / 3].velocity[column % 3];
    }
    const double l = unknown_scale(row);
    const double damping =
        component == 2 ? body.rotational_damping / (body.radius * body.radius) : 0.0;
    b_[k] = body_mass_[row] * old_body_unknown(row) + load / l - prescribed_ghosts;
    if (old_part)
      b_[k] -= (1.0 - theta) * t_[k];
    jacobi_[k] = body_mass_[row] + body_resistance_[row * body_unknowns + row] +
                 theta * (diagonal_share + damping);
    // first guess: q^{n-1/2} + dt A^{n-1}, as for the fluid
    const RigidMotion& m = motions[body.body];
    const double predicted[3] = {m.velocity_x, m.velocity_y, m.angular_velocity};
    u_[k] = 2.0 * l * predicted[component] - old_body_unknown(row);
  }
}

// ubar = theta u + (1 - theta) v^{n-1/2} (qbar likewise) in u_, then the boundary particles'
// ghost velocities w(ubar).
void ImplicitViscousStep::theta_velocities(ParticleArrays& p, double theta, bool old_part) {
  const std::size_t n = p.size();
  const bool parallel = n >= parallel_threshold;
  if (old_part) {
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t i = 0; i < n; ++i)
      if (p.is_fluid(i)) {
        u_[2 * i] = theta * u_[2 * i] + (1.0 - theta) * p.vx[i];
        u_[2 * i + 1] = theta * u_[2 * i + 1] + (1.0 - theta) * p.vy[i];
      }
    for (std::size_t row = 0; row < 3 * body_count_; ++row) {
      const std::size_t k = particle_entries_ + row;
      u_[k] = theta * u_[k] + (1.0 - theta) * old_body_unknown(row);
    }
  }
  ghost_linear_part(p, u_, ghost_work_);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t j = 0; j < n; ++j)
    if (!p.is_fluid(j)) {
      p.viscous_vx[j] = ghost_x_[j] + ghost_work_[2 * j];
      p.viscous_vy[j] = ghost_y_[j] + ghost_work_[2 * j + 1];
    }
}

// The viscous accelerations and body loads from the pair terms at ubar (fluid pairs conserve
// momentum; the body loads are the exact reaction of the fluid-boundary pairs). Returns the
// largest |a_i|^2.
double ImplicitViscousStep::viscous_pair_forces(ParticleArrays& p,
                                                const std::vector<RigidMotion>& motions,
                                                std::vector<BodyLoad>& loads, int threads) {
  const std::size_t n = p.size(), stride = stride_;
  const double length = length_;
  const double* wx = p.viscous_vx.data();
  const double* wy = p.viscous_vy.data();
  const std::size_t load_count = loads.size();
  scratch_.assign(load_count * threads, BodyLoad{});
  double max_a2 = 0;
#pragma omp parallel if (n >= parallel_threshold) reduction(max : max_a2)
  {
    BodyLoad* mine = &scratch_[load_count * omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.is_fluid(i))
        continue;
      double fx = 0, fy = 0;
      const std::uint32_t* columns = &column_[i * stride];
      const float* coefficients = &coefficient_[i * stride];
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
        dx = nearest_image(dx, length);
        const double dy = p.y[i] - p.y[j];
        double rx = p.x[j] - m.center_x;
        rx = nearest_image(rx, length);
        // lever: the pair midpoint, (r_j - c) + (r_i - r_j)/2
        const double lever_x = rx + 0.5 * dx, lever_y = p.y[j] - m.center_y + 0.5 * dy;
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
  add_thread_loads(scratch_, threads, loads);
  return max_a2;
}

template <typename Kernel>
ImplicitViscousSummary
ImplicitViscousStep::apply(ParticleArrays& p, const CellList& cells, const Kernel& kernel,
                           const ViscousModel& viscous, double kick, double theta,
                           const std::vector<RigidMotion>& motions, std::vector<BodyLoad>& loads,
                           double tolerance, unsigned int max_iterations,
                           ImplicitBodySystem* bodies) {
  const int threads = p.size() >= parallel_threshold ? omp_get_max_threads() : 1;
  particle_entries_ = 2 * p.size();
  body_count_ = bodies ? bodies->bodies.size() : 0;
  bodies_ = bodies;
  length_ = cells.length();
  support_ = kernel.support;
  size_and_assemble(p, cells, kernel, viscous);
  inverse_kick_ = 1.0 / kick;
  theta_ = theta;
  if (body_count_ > 0)
    setup_body_unknowns(p, motions, kick, threads);
  rigid_ghost_parts(p, motions);
  const bool old_part = theta < 1.0;
  if (old_part)
    old_viscous_part(p);
  ImplicitViscousSummary summary;
  summary.max_viscous_rate = fluid_rows(p, kick, theta, old_part);
  if (body_count_ > 0)
    body_rows(p, motions, loads, theta, old_part, threads);
  if (two_level_)
    setup_coarse_correction(p);
  summary.iterations =
      solve(p, b_, u_, tolerance, max_iterations, summary.relative_residual, summary.converged);
  if (body_count_ > 0) {
    bodies->new_velocity.resize(3 * body_count_);
    for (std::size_t row = 0; row < 3 * body_count_; ++row)
      bodies->new_velocity[row] = unknown_is_free(row)
                                      ? u_[particle_entries_ + row] / unknown_scale(row)
                                      : bodies->bodies[row / 3].velocity[row % 3];
  }
  theta_velocities(p, theta, old_part);
  summary.max_acceleration = std::sqrt(viscous_pair_forces(p, motions, loads, threads));
  return summary;
}

#define MAGCHAIN_INSTANTIATE(K)                                                                    \
  template ImplicitViscousSummary ImplicitViscousStep::apply<K>(                                   \
      ParticleArrays&, const CellList&, const K&, const ViscousModel&, double, double,             \
      const std::vector<RigidMotion>&, std::vector<BodyLoad>&, double, unsigned int,               \
      ImplicitBodySystem*);
MAGCHAIN_INSTANTIATE(WendlandC2)
MAGCHAIN_INSTANTIATE(QuinticSpline)
#undef MAGCHAIN_INSTANTIATE

} // namespace magchain::sph

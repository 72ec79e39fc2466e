#include "projection_step.h"
#include "pair_terms.h"
#include "parallel.h"
#include "periodic.h"

#include "kernel.h"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace magchain::sph {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using MappedMatrix = Eigen::Map<const RowMatrix>;

// The fluid-fluid Laplacian in compressed rows (unknowns: the fluid particles in order), the
// bodies' coupling rows, and the conjugate-gradient vectors (see solve()).
struct PressureProjection::Linear {
  std::vector<int> outer, inner;
  std::vector<double> values, diagonal;
  std::vector<double> rhs, solution, residual, preconditioned, direction, product;
  // coupling: per entry its unknown, body slot and V_i G_is (3); per slot the free inverse
  // inertia (0 where prescribed) and the sums G^T x
  std::vector<int> coupling_row, coupling_slot;
  // mobility: (M + k (R + D))^-1 over the free components (3 slots x 3 slots, row-major)
  std::vector<double> coupling_weight, mobility, body_sum, body_change;
  Eigen::MatrixXd body_matrix, body_inverse; // M + k (R + D) and its inverse
  Eigen::LDLT<Eigen::MatrixXd> body_ldlt;
  std::vector<char> body_free;
  double coupling_scale = 0; // 2 rho0
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>> cholesky;
  Eigen::VectorXd cholesky_in, cholesky_out;
  CoarseCorrection coarse; // two-level: the aggregates' correction (coarse_correction.h)

  // connected components of the fluid-fluid graph (pockets enclosed between bodies): each
  // has its own constant null vector, so every vector is kept mean-free per component
  std::vector<int> component;
  std::vector<double> component_sum, component_count;

  std::size_t size() const { return outer.empty() ? 0 : outer.size() - 1; }
  void label_components() {
    const std::size_t m = size();
    component.assign(m, -1);
    component_count.clear();
    std::vector<int>& stack = queue;
    for (std::size_t seed = 0; seed < m; ++seed) {
      if (component[seed] >= 0)
        continue;
      const int id = static_cast<int>(component_count.size());
      component_count.push_back(0.0);
      stack.assign(1, static_cast<int>(seed));
      component[seed] = id;
      while (!stack.empty()) {
        const int k = stack.back();
        stack.pop_back();
        component_count[id] += 1.0;
        for (int e = outer[k]; e < outer[k + 1]; ++e)
          if (component[inner[e]] < 0) {
            component[inner[e]] = id;
            stack.push_back(inner[e]);
          }
      }
    }
    component_sum.resize(component_count.size());
  }
  void remove_means(std::vector<double>& v) {
    std::fill(component_sum.begin(), component_sum.end(), 0.0);
    const std::size_t m = size();
    for (std::size_t k = 0; k < m; ++k)
      component_sum[component[k]] += v[k];
    for (std::size_t c = 0; c < component_sum.size(); ++c)
      component_sum[c] /= component_count[c];
#pragma omp parallel for schedule(static) if (m >= parallel_threshold)
    for (std::size_t k = 0; k < m; ++k)
      v[k] -= component_sum[component[k]];
  }
  std::vector<int> queue;
  // body_sum = W^T x (per slot: sum_i V_i G_is x_i), body_change = scale B body_sum
  void body_response(const std::vector<double>& x, double scale) {
    std::fill(body_sum.begin(), body_sum.end(), 0.0);
    for (std::size_t e = 0; e < coupling_row.size(); ++e)
      for (int c = 0; c < 3; ++c)
        body_sum[3 * coupling_slot[e] + c] += coupling_weight[3 * e + c] * x[coupling_row[e]];
    const std::size_t unknowns = body_sum.size();
    for (std::size_t r = 0; r < unknowns; ++r) {
      double v = 0;
      for (std::size_t c = 0; c < unknowns; ++c)
        v += mobility[r * unknowns + c] * body_sum[c];
      body_change[r] = scale * v;
    }
  }
  // y = P (A + 2 rho0 W B W^T) x, P the mean-free projection, B the bodies' mobility
  void apply(const std::vector<double>& x, std::vector<double>& y) {
    const std::size_t m = size();
    const bool parallel = m >= parallel_threshold;
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < m; ++k) {
      double v = 0;
      for (int e = outer[k]; e < outer[k + 1]; ++e)
        v += values[e] * x[inner[e]];
      y[k] = v;
    }
    if (!coupling_row.empty()) {
      body_response(x, coupling_scale);
      for (std::size_t e = 0; e < coupling_row.size(); ++e) {
        double v = 0;
        for (int c = 0; c < 3; ++c)
          v += coupling_weight[3 * e + c] * body_change[3 * coupling_slot[e] + c];
        y[coupling_row[e]] += v;
      }
    }
    remove_means(y);
  }
  // z = P M^-1 r (Jacobi, Jacobi with the coarse correction, or the incomplete Cholesky
  // factor of A)
  void precondition(const std::vector<double>& r, std::vector<double>& z,
                    PressurePreconditioner kind) {
    const std::size_t m = size();
    const bool parallel = m >= parallel_threshold;
    if (kind == PressurePreconditioner::incomplete_cholesky) {
      cholesky_in = Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(m));
      cholesky_out = cholesky.solve(cholesky_in);
      std::copy(cholesky_out.data(), cholesky_out.data() + m, z.begin());
    } else {
#pragma omp parallel for schedule(static) if (parallel)
      for (std::size_t k = 0; k < m; ++k)
        z[k] = r[k] / diagonal[k];
      if (kind == PressurePreconditioner::two_level)
        coarse.add_correction(r.data(), z.data(), 1);
    }
    remove_means(z);
  }
  double dot(const std::vector<double>& a, const std::vector<double>& b) const {
    const std::size_t m = size();
    double sum = 0;
#pragma omp parallel for schedule(static) if (m >= parallel_threshold) reduction(+ : sum)
    for (std::size_t k = 0; k < m; ++k)
      sum += a[k] * b[k];
    return sum;
  }
  // Preconditioned conjugate gradients on the mean-free subspace, from `solution`.
  ProjectionSummary solve(double tolerance, unsigned int max_iterations,
                          PressurePreconditioner kind) {
    const std::size_t m = size();
    const bool parallel = m >= parallel_threshold;
    for (std::vector<double>* v : {&residual, &preconditioned, &direction, &product})
      v->resize(m);
    ProjectionSummary summary;
    apply(solution, product);
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < m; ++k)
      residual[k] = rhs[k] - product[k];
    const double target = tolerance * tolerance * dot(rhs, rhs);
    double r2 = dot(residual, residual);
    precondition(residual, preconditioned, kind);
    direction = preconditioned;
    double rz = dot(residual, preconditioned);
    unsigned int it = 0;
    for (; it < max_iterations && r2 > target; ++it) {
      apply(direction, product);
      const double curvature = dot(direction, product);
      if (!(curvature > 0))
        break;
      const double alpha = rz / curvature;
#pragma omp parallel for schedule(static) if (parallel)
      for (std::size_t k = 0; k < m; ++k) {
        solution[k] += alpha * direction[k];
        residual[k] -= alpha * product[k];
      }
      r2 = dot(residual, residual);
      precondition(residual, preconditioned, kind);
      const double rz_next = dot(residual, preconditioned);
      const double beta = rz_next / rz;
      rz = rz_next;
#pragma omp parallel for schedule(static) if (parallel)
      for (std::size_t k = 0; k < m; ++k)
        direction[k] = preconditioned[k] + beta * direction[k];
    }
    const double b2 = dot(rhs, rhs);
    summary.iterations = it;
    summary.relative_residual = b2 > 0 ? std::sqrt(r2 / b2) : 0.0;
    summary.converged = r2 <= target;
    return summary;
  }
};

PressureProjection::PressureProjection() : linear_(std::make_unique<Linear>()) {}
PressureProjection::~PressureProjection() = default;
PressureProjection::PressureProjection(PressureProjection&&) noexcept = default;
PressureProjection& PressureProjection::operator=(PressureProjection&&) noexcept = default;

void PressureProjection::reorder(const std::vector<std::uint32_t>& order) {
  const std::size_t n = order.size();
  for (std::vector<double>* v : {&pressure_, &increment_}) {
    if (v->size() != n) {
      v->assign(n, 0.0);
      continue;
    }
    scratch_.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      scratch_[k] = (*v)[order[k]];
    v->swap(scratch_);
  }
}

template <typename Kernel>
void PressureProjection::assemble(const ParticleArrays& p, const CellList& cells,
                                  const Kernel& kernel, bool corrected) {
  const std::size_t n = p.size();
  const double* volume = p.current_volume.data();
  length_ = cells.length();
  support_ = kernel.support;
  if (pressure_.size() != n) {
    pressure_.assign(n, 0.0);
    increment_.assign(n, 0.0);
  }
  count_.resize(n);
  number_density_.resize(n);
  if (!(lattice_density_ > 0)) {
    // sum_j V_j W_ij on the square lattice of the first fluid particle's volume
    for (std::size_t i = 0; i < n && !(lattice_density_ > 0); ++i)
      if (p.is_fluid(i)) {
        const double spacing = std::sqrt(volume[i]);
        const int reach = static_cast<int>(std::ceil(kernel.support / spacing));
        for (int a = -reach; a <= reach; ++a)
          for (int b = -reach; b <= reach; ++b)
            lattice_density_ += volume[i] * kernel.value(spacing * std::hypot(a, b));
      }
  }
  gather_pairs(p, cells, kernel, corrected);
  scale_by_first_moment(p);
  build_laplacian(p);
}

// The pair rows: a fluid particle's gradient weights V_j grad_i W_ij and Laplacian
// coefficients c_ij; a boundary particle's Shepard weights.
template <typename Kernel>
void PressureProjection::gather_pairs(const ParticleArrays& p, const CellList& cells,
                                      const Kernel& kernel, bool corrected) {
  const std::size_t n = p.size();
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* volume = p.current_volume.data();
  const double* kappa = p.inverse_viscous_moment.data();
  const double regularisation = 0.01 * kernel.h * kernel.h;
  for (;;) {
    const std::size_t stride = stride_;
    column_.resize(n * stride);
    weight_x_.resize(n * stride);
    weight_y_.resize(n * stride);
    laplacian_.resize(n * stride);
    bool overflow = false;
#pragma omp parallel for schedule(static) if (n >= parallel_threshold) reduction(|| : overflow)
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t slots = 0;
      if (!p.is_fluid(i)) {
        // a boundary particle's Shepard weights beta_if = W_if / sum_f W_if over its fluid
        // neighbours, in laplacian_ (its pressure in the gradient, wall_boundary.h); its own
        // span loop: through for_each_neighbour GCC fuses the other product of r2 into the FMA
        // (-march=native), and the weights would change in the last bit
        double sum = 0;
        const std::uint32_t cell = cells.cell_of_particle(i);
        const CellList::NeighbourSpan* spans = cells.neighbour_spans(cell);
        for (int k = 0; k < cells.neighbour_span_count(cell) && !overflow; ++k) {
          const double xs = x[i] - spans[k].shift_x;
          const std::uint32_t j_end = cells.span_end(spans[k]);
          for (std::uint32_t j = cells.span_begin(spans[k]); j < j_end; ++j) {
            const double dx = xs - x[j], dy = y[i] - y[j];
            const double r2 = dx * dx + dy * dy;
            if (!p.is_fluid(j) || !(r2 < kernel.support_squared))
              continue;
            if (slots == stride) {
              overflow = true;
              break;
            }
            const double w = kernel.value(std::sqrt(r2));
            column_[i * stride + slots] = j;
            laplacian_[i * stride + slots] = w;
            sum += w;
            ++slots;
          }
        }
        for (std::uint32_t s = 0; s < slots && sum > 0; ++s)
          laplacian_[i * stride + s] /= sum;
      } else {
        const double xi = x[i], yi = y[i], v_i = volume[i];
        const double kappa_i = corrected ? kappa[i] : 1.0;
        double number_density = v_i * kernel.value(0.0);
        auto add_neighbour = [&](std::uint32_t j, double dx, double dy, double r2) {
          if (slots == stride) {
            overflow = true;
            return;
          }
          const double f = kernel.gradient_factor(std::sqrt(r2)); // grad_i W = r_ij f
          number_density += volume[j] * kernel.value(std::sqrt(r2));
          const std::size_t s = i * stride + slots;
          column_[s] = j;
          weight_x_[s] = volume[j] * f * dx;
          weight_y_[s] = volume[j] * f * dy;
          double c = 0;
          if (p.is_fluid(j)) {
            c = -v_i * volume[j] * 2.0 * morris_factor(r2, f, regularisation) *
                viscous_correction(corrected, kappa_i, kappa[j]);
          }
          laplacian_[s] = c;
          ++slots;
        };
        cells.for_each_neighbour(xi, yi, cells.cell_of_particle(i), kernel.support_squared, x, y, i,
                                 add_neighbour);
        number_density_[i] = number_density;
      }
      count_[i] = slots;
    }
    if (!overflow)
      break;
    stride_ *= 2; // a particle with more neighbours than slots: rare, once
  }
}

void PressureProjection::scale_by_first_moment(const ParticleArrays& p) {
  const std::size_t n = p.size();
  const double* x = p.x.data();
  const double* y = p.y.data();
  // The gradient's first moment M_i = -1/2 sum_j V_j r_ij . grad_i W_ij (1 for the continuous
  // kernel, about 3 % off on the lattice at h = 1.3 dp), and the weights scaled by
  // (1/M_i + 1/M_j)/2 (1/M_i towards a boundary particle): the isotropic form of the
  // gradient's renormalisation, symmetric in the pair, so that momentum stays conserved.
  const std::size_t stride = stride_;
  first_moment_.resize(n);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    double moment = 0;
    if (p.is_fluid(i))
      for (std::uint32_t s = 0; s < count_[i]; ++s) {
        const std::size_t slot = i * stride + s;
        const std::uint32_t j = column_[slot];
        double dx = x[i] - x[j];
        dx = nearest_image(dx, length_);
        moment -= 0.5 * (dx * weight_x_[slot] + (y[i] - y[j]) * weight_y_[slot]);
      }
    first_moment_[i] = moment > 0 ? 1.0 / moment : 1.0; // stored inverted
  }
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i))
      continue;
    for (std::uint32_t s = 0; s < count_[i]; ++s) {
      const std::size_t slot = i * stride + s;
      const std::uint32_t j = column_[slot];
      const double scale =
          p.is_fluid(j) ? 0.5 * (first_moment_[i] + first_moment_[j]) : first_moment_[i];
      weight_x_[slot] *= scale;
      weight_y_[slot] *= scale;
    }
  }
}

void PressureProjection::build_laplacian(const ParticleArrays& p) {
  const std::size_t n = p.size(), stride = stride_;
  // Unknowns: the fluid particles in order; the Laplacian's compressed rows, sorted by column.
  fluid_index_.resize(n);
  std::int64_t unknowns = 0;
  for (std::size_t i = 0; i < n; ++i)
    fluid_index_[i] = p.is_fluid(i) ? unknowns++ : -1;
  Linear& l = *linear_;
  l.outer.assign(unknowns + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (fluid_index_[i] < 0)
      continue;
    int entries = 1;
    for (std::uint32_t s = 0; s < count_[i]; ++s)
      entries += p.is_fluid(column_[i * stride_ + s]) ? 1 : 0;
    l.outer[fluid_index_[i] + 1] = entries;
  }
  for (std::int64_t k = 0; k < unknowns; ++k)
    l.outer[k + 1] += l.outer[k];
  l.diagonal.resize(unknowns);
  row_diagonal_.resize(unknowns);
  l.inner.resize(l.outer[unknowns]);
  l.values.resize(l.outer[unknowns]);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    if (fluid_index_[i] < 0)
      continue;
    const int begin = l.outer[fluid_index_[i]];
    int end = begin;
    double diagonal = 0;
    for (std::uint32_t s = 0; s < count_[i]; ++s) {
      const std::uint32_t j = column_[i * stride + s];
      if (fluid_index_[j] < 0)
        continue;
      const double c = laplacian_[i * stride + s];
      diagonal += c;
      l.inner[end] = static_cast<int>(fluid_index_[j]);
      l.values[end] = -c;
      ++end;
    }
    // a fluid particle without fluid neighbours (alone in a gap between bodies) has no
    // Laplacian row: dp_i = 0 (identity row, zero right-hand side); with its empty row the
    // system is inconsistent and the iteration diverges (held Table 1 chain, a/dp = 18.75)
    if (!(diagonal > 0))
      diagonal = 1.0;
    l.inner[end] = static_cast<int>(fluid_index_[i]);
    l.values[end] = diagonal;
    l.diagonal[fluid_index_[i]] = diagonal; // Jacobi (coupling added later)
    row_diagonal_[fluid_index_[i]] = diagonal;
    ++end;
    for (int a = begin + 1; a < end; ++a) // insertion sort by column (about 20 entries)
      for (int b = a; b > begin && l.inner[b - 1] > l.inner[b]; --b) {
        std::swap(l.inner[b - 1], l.inner[b]);
        std::swap(l.values[b - 1], l.values[b]);
      }
  }
  l.label_components();
}

double PressureProjection::add_gradient(ParticleArrays& p, const std::vector<double>& field,
                                        const std::vector<RigidMotion>& motions,
                                        std::vector<BodyLoad>& loads) const {
  const std::size_t n = p.size();
  const bool parallel = n >= parallel_threshold;
  const int threads = parallel ? omp_get_max_threads() : 1;
  const std::size_t load_count = loads.size();
  load_scratch_.assign(load_count * threads, BodyLoad{});
  const std::size_t stride = stride_;
  const double length = length_;
  // the boundary particles' pressure: the Shepard average of their fluid neighbours'
  boundary_field_.resize(n);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t w = 0; w < n; ++w) {
    if (p.is_fluid(w))
      continue;
    double sum = 0;
    for (std::uint32_t s = 0; s < count_[w]; ++s)
      sum += laplacian_[w * stride + s] * field[column_[w * stride + s]];
    boundary_field_[w] = sum;
  }
  double max_a2 = 0;
#pragma omp parallel if (parallel) reduction(max : max_a2)
  {
    BodyLoad* mine = &load_scratch_[load_count * omp_get_thread_num()];
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (!p.is_fluid(i))
        continue;
      const double p_i = field[i], v_i = p.current_volume[i];
      double fx = 0, fy = 0;
      for (std::uint32_t s = 0; s < count_[i]; ++s) {
        const std::size_t slot = i * stride + s;
        const std::uint32_t j = column_[slot];
        if (p.is_fluid(j)) {
          const double sum = p_i + field[j];
          fx -= v_i * sum * weight_x_[slot];
          fy -= v_i * sum * weight_y_[slot];
          continue;
        }
        // boundary pair: force on i, its reaction on the body
        const double sum = p_i + boundary_field_[j];
        const double pair_fx = -v_i * sum * weight_x_[slot];
        const double pair_fy = -v_i * sum * weight_y_[slot];
        fx += pair_fx;
        fy += pair_fy;
        const RigidMotion& m = motions[p.body[j]];
        double dx = p.x[i] - p.x[j];
        dx -= length * std::round(dx / length);
        const double dy = p.y[i] - p.y[j];
        double rx = p.x[j] - m.center_x;
        rx -= length * std::round(rx / length);
        const double lever_x = rx + 0.5 * dx, lever_y = p.y[j] - m.center_y + 0.5 * dy;
        BodyLoad& load = mine[p.body[j]];
        load.force_x -= pair_fx;
        load.force_y -= pair_fy;
        load.torque -= lever_x * pair_fy - lever_y * pair_fx;
      }
      p.ax[i] += fx / p.mass[i];
      p.ay[i] += fy / p.mass[i];
      max_a2 = std::max(max_a2, p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i]);
    }
  }
  add_thread_loads(load_scratch_, threads, loads);
  return max_a2;
}

void PressureProjection::add_old_pressure_gradient(ParticleArrays& p,
                                                   const std::vector<RigidMotion>& motions,
                                                   std::vector<BodyLoad>& loads) const {
  add_gradient(p, pressure_, motions, loads);
}

void PressureProjection::setup_body_coupling(const ParticleArrays& p,
                                             const std::vector<RigidMotion>& motions,
                                             const ImplicitBodySystem* bodies, double rest_density,
                                             double kick) {
  Linear& l = *linear_;
  l.coupling_row.clear();
  l.coupling_slot.clear();
  l.coupling_weight.clear();
  const std::size_t slots = bodies ? bodies->bodies.size() : 0;
  l.body_sum.assign(3 * slots, 0.0);
  l.body_change.assign(3 * slots, 0.0);
  l.coupling_scale = 2.0 * rest_density;
  slot_of_body_.assign(motions.size(), -1);
  bool any = false;
  for (std::size_t s = 0; s < slots; ++s)
    for (int c = 0; c < 3; ++c)
      if (bodies->bodies[s].free[c] && bodies->bodies[s].inertia[c] > 0) {
        slot_of_body_[bodies->bodies[s].body] = static_cast<std::int32_t>(s);
        any = true;
      }
  if (!any)
    return;
  set_body_mobility(*bodies, kick);
  // V_i G_is: the divergence at i of body s's unit rigid velocities (V_x, V_y, omega), and
  // (times 2 dp_i) the mirrored pressure's force and torque about the centre on it
  const std::size_t n = p.size(), stride = stride_;
  const double length = length_;
  for (std::size_t i = 0; i < n; ++i) {
    if (!p.is_fluid(i))
      continue;
    const std::size_t first = l.coupling_row.size();
    for (std::uint32_t s = 0; s < count_[i]; ++s) {
      const std::size_t slot = i * stride + s;
      const std::uint32_t j = column_[slot];
      if (p.is_fluid(j) || slot_of_body_[p.body[j]] < 0)
        continue;
      const int body_slot = slot_of_body_[p.body[j]];
      std::size_t e = first;
      while (e < l.coupling_row.size() && l.coupling_slot[e] != body_slot)
        ++e;
      if (e == l.coupling_row.size()) {
        l.coupling_row.push_back(static_cast<int>(fluid_index_[i]));
        l.coupling_slot.push_back(body_slot);
        l.coupling_weight.insert(l.coupling_weight.end(), {0.0, 0.0, 0.0});
      }
      const RigidMotion& m = motions[p.body[j]];
      double rx = p.x[j] - m.center_x;
      rx -= length * std::round(rx / length);
      const double ry = p.y[j] - m.center_y;
      const double v_i = p.current_volume[i];
      l.coupling_weight[3 * e] += v_i * weight_x_[slot];
      l.coupling_weight[3 * e + 1] += v_i * weight_y_[slot];
      l.coupling_weight[3 * e + 2] += v_i * (rx * weight_y_[slot] - ry * weight_x_[slot]);
    }
  }
  for (std::size_t e = 0; e < l.coupling_row.size(); ++e)
    for (int c = 0; c < 3; ++c)
      l.diagonal[l.coupling_row[e]] += l.coupling_scale *
                                       l.mobility[(3 * l.coupling_slot[e] + c) * (3 * slots + 1)] *
                                       l.coupling_weight[3 * e + c] * l.coupling_weight[3 * e + c];
}

// B = (M + k (R + D))^-1 over the free components (0 elsewhere): a body's velocity change
// dQ = k B F under a load F, at the backward-Euler contact and film resistance R of the
// viscous solve's body rows and the traction correction D, so that the pressure's push on a
// body meets the contact's resistance within the step (with M^-1 alone the contact acted on
// it only a step later).
void PressureProjection::set_body_mobility(const ImplicitBodySystem& bodies, double kick) {
  Linear& l = *linear_;
  const std::size_t unknowns = 3 * bodies.bodies.size();
  Eigen::MatrixXd& matrix = l.body_matrix; // kept: no allocation per step
  matrix.setZero(unknowns, unknowns);
  std::vector<char>& free = l.body_free;
  free.assign(unknowns, 0);
  for (std::size_t row = 0; row < unknowns; ++row) {
    const ImplicitBody& body = bodies.bodies[row / 3];
    free[row] = body.free[row % 3] && body.inertia[row % 3] > 0;
    matrix(row, row) = body.inertia[row % 3] + (row % 3 == 2 ? kick * body.rotational_damping : 0);
  }
  if (bodies.resistance && bodies.resistance->resistance.size() == unknowns * unknowns)
    for (std::size_t r = 0; r < unknowns; ++r)
      for (std::size_t c = 0; c < unknowns; ++c)
        matrix(r, c) += kick * bodies.resistance->resistance[r * unknowns + c];
  for (std::size_t r = 0; r < unknowns; ++r) // prescribed components: no response
    for (std::size_t c = 0; c < unknowns; ++c)
      if (!free[r] || !free[c])
        matrix(r, c) = r == c ? 1.0 : 0.0;
  l.body_ldlt.compute(matrix);
  l.body_inverse.setIdentity(unknowns, unknowns);
  l.body_ldlt.solveInPlace(l.body_inverse);
  l.mobility.assign(unknowns * unknowns, 0.0);
  for (std::size_t r = 0; r < unknowns; ++r)
    for (std::size_t c = 0; c < unknowns; ++c)
      if (free[r] && free[c])
        l.mobility[r * unknowns + c] = l.body_inverse(r, c);
}

// The two-level preconditioner's aggregates (cells of the fluid's extent) and A_c = P^T A P.
void PressureProjection::setup_coarse_correction(const ParticleArrays& p) {
  Linear& l = *linear_;
  const std::size_t n = p.size();
  if (!l.coarse.has_grid())
    l.coarse.set_grid(p, length_, aggregate_spacings_, support_);
  l.coarse.resize(l.size());
  for (std::size_t i = 0; i < n; ++i)
    if (fluid_index_[i] >= 0)
      l.coarse.assign(static_cast<std::size_t>(fluid_index_[i]), p.x[i], p.y[i]);
  l.coarse.build([&l](std::size_t k, const auto& emit) {
    for (int e = l.outer[k]; e < l.outer[k + 1]; ++e)
      emit(static_cast<std::size_t>(l.inner[e]), l.values[e]);
  });
}

ProjectionSummary PressureProjection::project(ParticleArrays& p, double kick, double rest_density,
                                              const std::vector<RigidMotion>& motions,
                                              ImplicitBodySystem* bodies,
                                              std::vector<BodyLoad>& loads, double tolerance,
                                              unsigned int max_iterations) {
  const std::size_t n = p.size();
  const bool parallel = n >= parallel_threshold;
  const double length = length_;
  // The bodies' velocities in the divergence: solved (monolithic) or prescribed.
  std::vector<RigidMotion>& body_velocity = body_velocity_;
  body_velocity = motions; // a few bodies: no allocation after the first step
  if (bodies)
    for (std::size_t s = 0; s < bodies->bodies.size() && 3 * s + 2 < bodies->new_velocity.size();
         ++s) {
      RigidMotion& m = body_velocity[bodies->bodies[s].body];
      m.velocity_x = bodies->new_velocity[3 * s];
      m.velocity_y = bodies->new_velocity[3 * s + 1];
      m.angular_velocity = bodies->new_velocity[3 * s + 2];
    }
  boundary_vx_.resize(n);
  boundary_vy_.resize(n);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t j = 0; j < n; ++j) {
    if (p.is_fluid(j)) { // u* = v + k a
      boundary_vx_[j] = p.vx[j] + kick * p.ax[j];
      boundary_vy_[j] = p.vy[j] + kick * p.ay[j];
      continue;
    }
    const RigidMotion& m = body_velocity[p.body[j]];
    double rx = p.x[j] - m.center_x;
    rx -= length * std::round(rx / length);
    const double ry = p.y[j] - m.center_y;
    boundary_vx_[j] = m.velocity_x - m.angular_velocity * ry;
    boundary_vy_[j] = m.velocity_y + m.angular_velocity * rx;
  }
  // Right-hand side -rho0 V_i div(u*)_i / k, made mean-free.
  Linear& l = *linear_;
  const std::int64_t unknowns = static_cast<std::int64_t>(l.outer.size()) - 1;
  l.rhs.resize(unknowns);
  l.solution.resize(unknowns);
  const std::size_t stride = stride_;
  double rhs_sum = 0, max_divergence = 0;
#pragma omp parallel for schedule(static) if (parallel) reduction(+ : rhs_sum)                    \
    reduction(max : max_divergence)
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t k = fluid_index_[i];
    if (k < 0)
      continue;
    double divergence = 0;
    for (std::uint32_t s = 0; s < count_[i]; ++s) {
      const std::size_t slot = i * stride + s;
      const std::uint32_t j = column_[slot];
      divergence += (boundary_vx_[j] - boundary_vx_[i]) * weight_x_[slot] +
                    (boundary_vy_[j] - boundary_vy_[i]) * weight_y_[slot];
    }
    max_divergence = std::max(max_divergence, std::abs(divergence) * kick);
    // density invariance: the divergence the particle's volume error asks for
    const double compression = density_relaxation_ * (number_density_[i] / lattice_density_ - 1);
    const bool isolated = l.outer[k + 1] - l.outer[k] == 1;
    if (compressibility_speed_ > 0 && !isolated) {
      // the implicit equation of state, V_i dp_i / (c^2 k^2) (see the top of this file)
      const double shift =
          p.current_volume[i] / (compressibility_speed_ * compressibility_speed_ * kick * kick);
      for (int e = l.outer[k]; e < l.outer[k + 1]; ++e)
        if (l.inner[e] == k)
          l.values[e] = row_diagonal_[k] + shift;
      l.diagonal[k] = row_diagonal_[k] + shift;
    }
    l.rhs[k] = isolated
                   ? 0.0
                   : -rest_density * p.current_volume[i] * (divergence - compression / kick) / kick;
    rhs_sum += l.rhs[k];
    l.solution[k] = increment_[i];
  }
  l.remove_means(l.rhs);
  l.remove_means(l.solution);
  setup_body_coupling(p, motions, bodies, rest_density, kick);
  const bool incomplete = preconditioner_ == PressurePreconditioner::incomplete_cholesky;
  if (incomplete) {
    const MappedMatrix matrix(unknowns, unknowns, static_cast<Eigen::Index>(l.values.size()),
                              l.outer.data(), l.inner.data(), l.values.data());
    l.cholesky.compute(matrix);
  }
  if (preconditioner_ == PressurePreconditioner::two_level)
    setup_coarse_correction(p);
  ProjectionSummary summary = l.solve(tolerance, max_iterations, preconditioner_);
  summary.divergence_before = max_divergence;
  l.remove_means(l.solution);
  if (bodies && !l.coupling_row.empty()) {
    // the bodies' velocities after the correction, q* + k B F(dp), F = 2 W^T dp: the body
    // update evaluates R and D there (backward Euler)
    l.body_response(l.solution, 2.0 * kick);
    for (std::size_t k = 0; k < l.body_change.size() && k < bodies->new_velocity.size(); ++k)
      bodies->new_velocity[k] += l.body_change[k];
  }
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t k = fluid_index_[i];
    increment_[i] = k < 0 ? 0.0 : l.solution[k];
  }
  summary.max_acceleration = std::sqrt(add_gradient(p, increment_, motions, loads));
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t i = 0; i < n; ++i) {
    pressure_[i] = incremental_ ? pressure_[i] + increment_[i] : increment_[i];
    if (p.is_fluid(i))
      p.pressure[i] = pressure_[i];
  }
  return summary;
}

template void PressureProjection::assemble<WendlandC2>(const ParticleArrays&, const CellList&,
                                                       const WendlandC2&, bool);
template void PressureProjection::assemble<QuinticSpline>(const ParticleArrays&, const CellList&,
                                                          const QuinticSpline&, bool);

} // namespace magchain::sph

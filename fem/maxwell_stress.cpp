#include "fem/maxwell_stress.h"
#include "fem/periodic.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/fe/fe_values.h>

#include <cmath>

namespace magchain::fem {

using dealii::Point;
using dealii::Tensor;

namespace {
// C^2 step: 1 for t <= 0, 0 for t >= 1, 1 - (10 t^3 - 15 t^4 + 6 t^5) between.
double smooth_step(double t, double& derivative) {
  if (t <= 0 || t >= 1) {
    derivative = 0;
    return t <= 0 ? 1 : 0;
  }
  derivative = -30 * t * t * (1 - t) * (1 - t);
  return 1 - t * t * t * (10 - 15 * t + 6 * t * t);
}

// T n with T = mu0 (H (x) H - |H|^2/2 I)
Tensor<1, 2> stress_times(const Tensor<1, 2>& H, const Tensor<1, 2>& n, double mu0) {
  return mu0 * ((H * n) * H - 0.5 * (H * H) * n);
}
} // namespace

CutoffFunction::CutoffFunction(const std::vector<std::array<double, 2>>& centers_, double radius_,
                               double shell_width, bool periodic_, double length_, double height)
    : centers(centers_), radius(radius_), width(centers_.size(), shell_width), periodic(periodic_),
      length(length_) {
  for (std::size_t i = 0; i < centers.size(); ++i) {
    if (periodic) {
      // clear of both walls, and of its own periodic image
      const double wall = std::min(centers[i][1], height - centers[i][1]) - radius;
      width[i] = std::min({width[i], 0.9 * wall, 0.9 * (0.5 * length - radius)});
    }
    if (width[i] <= 0)
      throw FEInputError("Particles/centers: cylinder " + std::to_string(i + 1) +
                         " touches a wall; no room for the force cut-off");
  }
  neighbours.resize(centers.size());
  for (unsigned int i = 0; i < centers.size(); ++i)
    for (unsigned int k = 0; k < centers.size(); ++k) {
      Point<2> ck(centers[k][0], centers[k][1]);
      if (k == i || offset(i, ck).norm() - 2 * radius < width[i] + width[k])
        neighbours[i].push_back(k);
    }
}

Tensor<1, 2> CutoffFunction::offset(unsigned int i, const Point<2>& x) const {
  Tensor<1, 2> d;
  d[0] = x[0] - centers[i][0];
  d[1] = x[1] - centers[i][1];
  if (periodic)
    d[0] = nearest_image(d[0], length);
  return d;
}

double CutoffFunction::value(unsigned int i, const Point<2>& x, Tensor<1, 2>& gradient) const {
  gradient = 0;
  const Tensor<1, 2> di = offset(i, x);
  const double ri = di.norm();
  const double si = ri - radius;
  if (si >= width[i])
    return 0;
  double dS;
  const double S = smooth_step(si / width[i], dS);
  const Tensor<1, 2> grad_si = di / ri;
  // shared out over K_i with the weights w_k = s_k^-2
  double W = 0;
  Tensor<1, 2> grad_W;
  double wi = 0;
  Tensor<1, 2> grad_wi;
  for (const unsigned int k : neighbours[i]) {
    const Tensor<1, 2> dk = offset(k, x);
    const double rk = dk.norm();
    const double sk = std::max(rk - radius, 1e-14 * radius);
    const double wk = 1.0 / (sk * sk);
    const Tensor<1, 2> grad_wk = (-2.0 / (sk * sk * sk)) * (dk / rk);
    W += wk;
    grad_W += grad_wk;
    if (k == i) {
      wi = wk;
      grad_wi = grad_wk;
    }
  }
  const double R = wi / W;
  const Tensor<1, 2> grad_R = (grad_wi * W - wi * grad_W) / (W * W);
  gradient = (dS / width[i]) * R * grad_si + S * grad_R;
  return S * R;
}

void CutoffFunction::gradients(const Point<2>& x, const std::vector<unsigned int>& cylinders,
                               std::vector<Tensor<1, 2>>& gradients) const {
  gradients.resize(cylinders.size());
  for (std::size_t c = 0; c < cylinders.size(); ++c)
    value(cylinders[c], x, gradients[c]);
}

namespace {
// Per-thread work space of the force integration (WorkStream, deal.II's step-9 pattern).
struct ForceScratch {
  ForceScratch(const dealii::Mapping<2>& mapping, const dealii::FiniteElement<2>& fe,
               const dealii::Quadrature<2>& cell_quadrature,
               const dealii::Quadrature<1>& face_quadrature)
      : fe_values(mapping, fe, cell_quadrature,
                  dealii::update_gradients | dealii::update_quadrature_points |
                      dealii::update_JxW_values),
        fe_face_values(mapping, fe, face_quadrature,
                       dealii::update_gradients | dealii::update_quadrature_points |
                           dealii::update_normal_vectors | dealii::update_JxW_values),
        H(cell_quadrature.size()), H_face(face_quadrature.size()) {}
  ForceScratch(const ForceScratch& other)
      : ForceScratch(other.fe_values.get_mapping(), other.fe_values.get_fe(),
                     other.fe_values.get_quadrature(), other.fe_face_values.get_quadrature()) {}
  dealii::FEValues<2> fe_values;
  dealii::FEFaceValues<2> fe_face_values;
  std::vector<Tensor<1, 2>> H, H_face, grad_gs;
};

// One cell's contributions to the loads of the cylinders it touches.
struct ForceCopy {
  std::vector<std::pair<unsigned int, Load>> volume, surface;
};

// A fluid cell next to a cylinder or inside some cut-off shell, with those cylinders.
struct ForceCell {
  dealii::DoFHandler<2>::active_cell_iterator cell;
  std::vector<unsigned int> touching;
};

void add(Load& sum, const Load& part) {
  sum.force_x += part.force_x;
  sum.force_y += part.force_y;
  sum.torque += part.torque;
}
} // namespace

ForceIntegrals maxwell_stress_forces(const dealii::Mapping<2>& mapping,
                                     const dealii::DoFHandler<2>& dof_handler,
                                     const dealii::Vector<double>& solution,
                                     const CutoffFunction& cutoff, double mu0,
                                     unsigned int n_cylinders, const Tensor<1, 2>& applied_field) {
  ForceIntegrals result;
  result.volume.resize(n_cylinders);
  result.surface.resize(n_cylinders);
  const auto& fe = dof_handler.get_fe();
  // grad g_i is a rational function with a quintic step, steep where the shell is narrowed
  // (near a wall, in the gaps): degree + 3 points under-integrate it there (near-wall
  // pair 5.7e-3 against 4.0e-4 with degree + 6; verification/results/fem-forces.md).
  const dealii::QGauss<2> cell_quadrature(fe.degree + 6);
  const dealii::QGauss<1> face_quadrature(fe.degree + 2);

  // the fluid cells that contribute: a face on a circle, or inside some shell
  std::vector<ForceCell> cells;
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (cell->material_id() != 0)
      continue;
    ForceCell entry{cell, {}};
    const double diameter = cell->diameter();
    for (unsigned int i = 0; i < n_cylinders; ++i)
      if (cutoff.offset(i, cell->center()).norm() - diameter < cutoff.support_radius(i))
        entry.touching.push_back(i);
    bool on_circle = false;
    for (const unsigned int f : cell->face_indices())
      on_circle = on_circle || (!cell->at_boundary(f) && cell->neighbor(f)->material_id() != 0);
    if (on_circle || !entry.touching.empty())
      cells.push_back(std::move(entry));
  }

  auto worker = [&](const std::vector<ForceCell>::const_iterator& entry, ForceScratch& scratch,
                    ForceCopy& copy) {
    copy.volume.clear();
    copy.surface.clear();
    const auto& cell = entry->cell;
    // surface: faces shared with a cylinder, traces from this (fluid) side
    for (const unsigned int f : cell->face_indices()) {
      if (cell->at_boundary(f) || cell->neighbor(f)->material_id() == 0)
        continue;
      const unsigned int i = cell->neighbor(f)->material_id() - 1;
      scratch.fe_face_values.reinit(cell, f);
      scratch.fe_face_values.get_function_gradients(solution, scratch.H_face);
      Load load;
      for (unsigned int q = 0; q < face_quadrature.size(); ++q) {
        const Tensor<1, 2> n = -scratch.fe_face_values.normal_vector(q); // out of the cylinder
        const Tensor<1, 2> t =
            stress_times(scratch.H_face[q], n, mu0) * scratch.fe_face_values.JxW(q);
        const Tensor<1, 2> r = cutoff.offset(i, scratch.fe_face_values.quadrature_point(q));
        load.force_x += t[0];
        load.force_y += t[1];
        load.torque += r[0] * t[1] - r[1] * t[0];
      }
      copy.surface.emplace_back(i, load);
    }
    // volume: cells inside some cut-off shell
    const std::vector<unsigned int>& touching = entry->touching;
    if (touching.empty())
      return;
    scratch.fe_values.reinit(cell);
    scratch.fe_values.get_function_gradients(solution, scratch.H);
    const std::size_t first = copy.volume.size();
    for (const unsigned int i : touching)
      copy.volume.emplace_back(i, Load{});
    for (unsigned int q = 0; q < cell_quadrature.size(); ++q) {
      const Point<2>& x = scratch.fe_values.quadrature_point(q);
      cutoff.gradients(x, touching, scratch.grad_gs);
      for (std::size_t c = 0; c < touching.size(); ++c) {
        const Tensor<1, 2>& grad_g = scratch.grad_gs[c];
        if (grad_g.norm_square() == 0)
          continue;
        // force: the quadratic part T(h), h = H - H0; torque: T(H) - T(H0) (see the header)
        const double JxW = scratch.fe_values.JxW(q);
        const Tensor<1, 2> disturbance = scratch.H[q] - applied_field;
        const Tensor<1, 2> f = -stress_times(disturbance, grad_g, mu0) * JxW;
        const Tensor<1, 2> t =
            -(stress_times(scratch.H[q], grad_g, mu0) - stress_times(applied_field, grad_g, mu0)) *
            JxW;
        const Tensor<1, 2> r = cutoff.offset(touching[c], x);
        Load& load = copy.volume[first + c].second;
        load.force_x += f[0];
        load.force_y += f[1];
        load.torque += r[0] * t[1] - r[1] * t[0];
      }
    }
  };
  // the copier runs in cell order, so the sums do not depend on the thread count
  auto copier = [&](const ForceCopy& copy) {
    for (const auto& [i, load] : copy.volume)
      add(result.volume[i], load);
    for (const auto& [i, load] : copy.surface)
      add(result.surface[i], load);
  };
  dealii::WorkStream::run(cells.cbegin(), cells.cend(), worker, copier,
                          ForceScratch(mapping, fe, cell_quadrature, face_quadrature), ForceCopy());
  return result;
}

} // namespace magchain::fem

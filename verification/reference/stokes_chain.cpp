// N fixed cylinders in the periodic Couette channel: the fitted mesh of the fluid, the fixed
// and the torque-free flows, and the wall shear stress (see stokes_chain.h).
#include "verification/reference/stokes_chain.h"

#include "fem/magnetostatics.h"
#include "fem/mesh_generator.h"
#include "verification/reference/stokes_solver.h"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/full_matrix.h>

#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace magchain::reference {

using namespace dealii;

namespace {

// Boundary ids of the fluid mesh: the channel's from fem/mesh_generator.h, circle i gets
// cylinder_id_base + i.
constexpr types::boundary_id bottom_id = fem::boundary_ids::bottom, top_id = fem::boundary_ids::top,
                             left_id = fem::boundary_ids::left, right_id = fem::boundary_ids::right,
                             cylinder_id_base = 100;

// The fluid part of the fitted mesh (material 0; the discs removed), its boundary ids reset
// from the face positions and the circles' manifold ids set again (the removal keeps
// neither), then refined globally. Every vertex on a circle is checked to lie on it.
fem::FittedMesh make_fluid_mesh(const ChainChannel& channel, const StokesChainOptions& options,
                                Triangulation<2>& fluid) {
  fem::ProblemDescription problem;
  problem.geometry = fem::Geometry::channel;
  problem.length = channel.length;
  problem.height = channel.height;
  problem.radius = channel.radius;
  problem.centers = channel.centers;
  problem.susceptibility = {1}; // not used by the mesh
  fem::FEOptions mesh_options;
  mesh_options.cylinder_mesh_size = options.cylinder_mesh_size;
  mesh_options.gap_cells = options.gap_cells;
  mesh_options.max_mesh_size = options.max_mesh_size;
  try {
    fem::validate(problem, mesh_options);
  } catch (const fem::FEInputError& e) {
    throw std::invalid_argument(std::string("solve_channel_chain: ") + e.what());
  }
  Triangulation<2> with_discs;
  const fem::FittedMesh mesh = fem::generate_fitted_mesh(problem, mesh_options, with_discs);
  std::set<Triangulation<2>::active_cell_iterator> discs;
  for (const auto& cell : with_discs.active_cell_iterators())
    if (cell->material_id() != 0)
      discs.insert(cell);
  GridGenerator::create_triangulation_with_removed_cells(with_discs, discs, fluid);

  const double a = channel.radius, L = channel.length, H = channel.height;
  const double tolerance = 1e-6 * std::min(L, H);
  const double x0 = mesh.periodic_cut, slope = mesh.periodic_cut_slope;
  const double normal = 1 / std::sqrt(1 + slope * slope); // distance / horizontal offset
  for (const auto& face : fluid.active_face_iterators()) {
    if (!face->at_boundary())
      continue;
    const Point<2> m = face->center();
    if (std::abs(m[1]) < tolerance)
      face->set_boundary_id(bottom_id);
    else if (std::abs(m[1] - H) < tolerance)
      face->set_boundary_id(top_id);
    else if (std::abs(m[0] - x0 - slope * m[1]) * normal < tolerance)
      face->set_boundary_id(left_id);
    else if (std::abs(m[0] - x0 - slope * m[1] - L) * normal < tolerance)
      face->set_boundary_id(right_id);
    else {
      // a chord of circle i: the nearest centre (in the mesh's frame)
      std::size_t nearest = 0;
      double distance = 1e300;
      for (std::size_t i = 0; i < mesh.centers.size(); ++i) {
        const double d = (m - Point<2>(mesh.centers[i][0], mesh.centers[i][1])).norm();
        if (d < distance) {
          distance = d;
          nearest = i;
        }
      }
      if (std::abs(distance - a) > 0.1 * a)
        throw std::runtime_error("stokes chain mesh: a boundary face is off every circle");
      face->set_boundary_id(cylinder_id_base + nearest);
      face->set_manifold_id(nearest + 1); // fem::attach_circle_manifolds' ids
    }
  }
  fem::attach_circle_manifolds(mesh, fluid);
  fluid.refine_global(options.stokes.refinements);

  for (const auto& face : fluid.active_face_iterators())
    if (face->at_boundary() && face->boundary_id() >= cylinder_id_base) {
      const auto& c = mesh.centers[face->boundary_id() - cylinder_id_base];
      for (unsigned int v = 0; v < 2; ++v)
        if (std::abs((face->vertex(v) - Point<2>(c[0], c[1])).norm() - a) > 1e-10 * a)
          throw std::runtime_error("stokes chain mesh: a refined circle vertex is off its circle");
    }
  return mesh;
}

// The loads, wall forces, dissipation and sigma* of one flow. Rigid boundaries: cylinders
// 0 .. n-1, then the bottom (n) and the top (n + 1) wall.
ChainFlow analyse(const StokesSolver& solver, const Vector<double>& solution,
                  const ChainChannel& channel, std::vector<double> rotation_rates) {
  const std::size_t n = channel.centers.size();
  const double eta = channel.viscosity, L = channel.length, H = channel.height, gdot = 1;
  ChainFlow flow;
  flow.rotation_rates = std::move(rotation_rates);
  for (std::size_t i = 0; i < n; ++i)
    flow.cylinder_loads.push_back(solver.load(solution, i));
  flow.bottom_force_x = solver.load(solution, n).force_x;
  flow.top_force_x = solver.load(solution, n + 1).force_x;
  flow.dissipation = solver.dissipation(solution);
  // The fluid drags the top wall (moving at +U) backwards: sigma_xy = -F_top,x / L.
  flow.sigma_star = {-flow.top_force_x.boundary / (L * eta * gdot),
                     -flow.top_force_x.volume / (L * eta * gdot)};
  flow.sigma_star_dissipation = flow.dissipation / (eta * gdot * gdot * L * H);
  return flow;
}

} // namespace

std::vector<std::array<double, 2>> vertical_chain_centers(unsigned int n, double radius, double gap,
                                                          double length, double height,
                                                          double tilt) {
  std::vector<std::array<double, 2>> centers;
  for (unsigned int k = 0; k < n; ++k) {
    const double s = (k - 0.5 * (n - 1.0)) * (2 * radius + gap); // along the chain
    centers.push_back({{0.5 * length + s * std::sin(tilt), 0.5 * height + s * std::cos(tilt)}});
  }
  return centers;
}

double chain_tilt_deg(const std::vector<std::array<double, 2>>& centers) {
  double sy = 0, sx = 0, syy = 0, sxy = 0;
  for (const auto& p : centers) {
    sx += p[0];
    sy += p[1];
    syy += p[1] * p[1];
    sxy += p[0] * p[1];
  }
  const double n = centers.size();
  return std::atan((n * sxy - sx * sy) / (n * syy - sy * sy)) * 180 / M_PI;
}

StokesChainResult solve_channel_chain(const ChainChannel& channel,
                                      const StokesChainOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  StokesChainResult result;
  Triangulation<2> fluid;
  const fem::FittedMesh mesh = make_fluid_mesh(channel, options, fluid);
  result.mesh_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.coarse_cells = fluid.n_cells(0);
  result.cells = fluid.n_active_cells();

  const std::size_t n = channel.centers.size();
  std::vector<RigidBoundary> boundaries;
  for (std::size_t i = 0; i < n; ++i)
    boundaries.push_back({static_cast<types::boundary_id>(cylinder_id_base + i),
                          Point<2>(mesh.centers[i][0], mesh.centers[i][1])});
  boundaries.push_back({bottom_id, Point<2>()});
  boundaries.push_back({top_id, Point<2>()});
  StokesSolver solver(fluid, boundaries, channel.viscosity, options.stokes,
                      std::make_pair(left_id, right_id));

  // Solve 0: cylinders at rest, walls at -/+U; solve j + 1: walls at rest, cylinder j at
  // Omega = 1.
  const double gdot = 1, U = 0.5 * gdot * channel.height;
  std::vector<BoundaryMotion> motions(n + 1, BoundaryMotion{std::vector<RigidMotion>(n + 2), 0});
  motions[0].rigid[n].u_x = -U;
  motions[0].rigid[n + 1].u_x = U;
  for (std::size_t j = 0; j < n; ++j)
    motions[j + 1].rigid[j].omega = 1;
  const auto solutions = solver.solve(motions);
  result.dofs = solver.n_dofs();
  result.solver_residual = solver.relative_residual();

  result.fixed = analyse(solver, solutions[0], channel, std::vector<double>(n, 0));

  // Zero torques: M Omega = -T0 with M_ij = T_i(u_j), the volume-form torques.
  FullMatrix<double> torque_matrix(n, n);
  Vector<double> fixed_torque(n), rates(n);
  for (std::size_t i = 0; i < n; ++i)
    fixed_torque[i] = -result.fixed.cylinder_loads[i].torque.volume;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i)
      torque_matrix(i, j) = solver.load(solutions[j + 1], i).torque.volume;
  torque_matrix.gauss_jordan(); // inverts in place
  torque_matrix.vmult(rates, fixed_torque);
  Vector<double> torque_free = solutions[0];
  for (std::size_t j = 0; j < n; ++j)
    torque_free.add(rates[j], solutions[j + 1]);
  result.torque_free =
      analyse(solver, torque_free, channel, std::vector<double>(rates.begin(), rates.end()));
  if (!channel.prescribed_rotation_rates.empty()) {
    if (channel.prescribed_rotation_rates.size() != n)
      throw std::invalid_argument("solve_channel_chain: one prescribed rate per cylinder");
    Vector<double> prescribed = solutions[0];
    for (std::size_t j = 0; j < n; ++j)
      prescribed.add(channel.prescribed_rotation_rates[j], solutions[j + 1]);
    result.prescribed = analyse(solver, prescribed, channel, channel.prescribed_rotation_rates);
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

ChannelResistance solve_channel_resistance(const ChainChannel& channel,
                                           const StokesChainOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ChannelResistance result;
  Triangulation<2> fluid;
  const fem::FittedMesh mesh = make_fluid_mesh(channel, options, fluid);
  result.mesh_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.coarse_cells = fluid.n_cells(0);
  result.cells = fluid.n_active_cells();

  const std::size_t n = channel.centers.size(), m = 3 * n + 2;
  std::vector<RigidBoundary> boundaries;
  for (std::size_t i = 0; i < n; ++i)
    boundaries.push_back({static_cast<types::boundary_id>(cylinder_id_base + i),
                          Point<2>(mesh.centers[i][0], mesh.centers[i][1])});
  boundaries.push_back({bottom_id, Point<2>()});
  boundaries.push_back({top_id, Point<2>()});
  StokesSolver solver(fluid, boundaries, channel.viscosity, options.stokes,
                      std::make_pair(left_id, right_id));

  std::vector<BoundaryMotion> motions(m, BoundaryMotion{std::vector<RigidMotion>(n + 2), 0});
  for (std::size_t j = 0; j < n; ++j) {
    motions[3 * j].rigid[j].u_x = 1;
    motions[3 * j + 1].rigid[j].u_y = 1;
    motions[3 * j + 2].rigid[j].omega = 1;
  }
  motions[3 * n].rigid[n].u_x = 1;
  motions[3 * n + 1].rigid[n + 1].u_x = 1;
  const auto solutions = solver.solve(motions);
  result.dofs = solver.n_dofs();
  result.solver_residual = solver.relative_residual();

  result.volume.assign(m, std::vector<double>(m, 0.0));
  result.boundary = result.volume;
  for (std::size_t k = 0; k < m; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const StokesLoad load = solver.load(solutions[k], i);
      const StokesIntegral* parts[3] = {&load.force_x, &load.force_y, &load.torque};
      for (std::size_t c = 0; c < 3; ++c) {
        result.volume[3 * i + c][k] = -parts[c]->volume;
        result.boundary[3 * i + c][k] = -parts[c]->boundary;
      }
    }
    for (std::size_t w = 0; w < 2; ++w) {
      const StokesIntegral wall = solver.load(solutions[k], n + w).force_x;
      result.volume[3 * n + w][k] = -wall.volume;
      result.boundary[3 * n + w][k] = -wall.boundary;
    }
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

} // namespace magchain::reference

#include "src/magnetics/sph_magnetic_solver.h"

#include "sph/channel_lattice.h"
#include "sph/magnetostatics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace magchain {

SPHMagneticSolver::SPHMagneticSolver(const Scene& scene_) : scene(scene_) {
  if (scene.domain.type != DomainType::channel)
    throw InputError("Domain/type = free space: SPH magnetics needs the channel");
  if (scene.magnetics.wall_condition != "dirichlet")
    throw InputError("Magnetics/wall condition: the SPH solver supports only dirichlet");
}

MagneticForceReport SPHMagneticSolver::compute(const std::vector<std::array<double, 2>>& centers) {
  const auto start = std::chrono::steady_clock::now();
  const double dp = scene.particle_spacing();
  const double h = scene.sph.smoothing_length_factor * dp;
  const double support = sph::support_factor(scene.sph.kernel) * h;
  const double a = scene.particles.radius, mu0 = scene.magnetics.vacuum_permeability;
  const double h0 = scene.magnetics.applied_field;

  sph::ChannelLattice lattice;
  lattice.length = scene.domain.length;
  lattice.height = scene.domain.height;
  lattice.spacing = dp;
  lattice.wall_layers = static_cast<int>(std::ceil(support / dp - 1e-9));
  lattice.cylinder_centers = centers;
  lattice.cylinder_radius = a;
  sph::LatticeInfo info;
  const sph::ParticleArrays particles = sph::build_channel_particles(lattice, info);

  const std::size_t n = particles.size();
  sph::MagnetostaticParticles mp;
  mp.x = particles.x;
  mp.y = particles.y;
  mp.volume = particles.volume;
  mp.permeability.resize(n);
  mp.dirichlet.resize(n);
  mp.potential.resize(n);
  mp.region.resize(n);
  std::size_t cylinder_particles = 0, wall_particles = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int body = particles.body[i];
    const bool wall = body == 0 || body == 1;
    const bool cylinder = body >= 2;
    const double chi = cylinder ? scene.particles.susceptibility[body - 2] : 0.0;
    mp.permeability[i] = (1.0 + chi) * mu0;
    mp.dirichlet[i] = wall ? 1 : 0;
    mp.potential[i] = h0 * particles.y[i]; // walls: exact uniform-field potential; else guess
    mp.region[i] = cylinder ? body - 1 : 0;
    cylinder_particles += cylinder;
    wall_particles += wall;
  }
  sph::MagnetostaticOptions options;
  options.length = scene.domain.length;
  options.y_min = info.y_min;
  options.y_max = info.y_max;
  options.spacing = dp;
  options.smoothing_length = h;
  options.kernel = scene.sph.kernel;
  options.solver_tolerance = 1e-10;
  const bool interface = scene.magnetics.sph_formulation == SPHMagneticFormulation::interface;
  if (interface) {
    options.formulation = sph::MagnetostaticFormulation::interface;
    options.cylinders.centers = centers;
    options.cylinders.radius = a;
    options.cylinders.fluid_permeability = mu0;
    for (std::size_t k = 0; k < centers.size(); ++k)
      options.cylinders.permeability.push_back((1.0 + scene.particles.susceptibility[k]) * mu0);
  }

  MagneticForceReport report;
  report.method = interface ? "sph-interface" : "sph-ring";
  std::vector<sph::CylinderMaxwellLoad> loads;
  try {
    sph::MagnetostaticSolver solver(mp, options);
    const sph::MagnetostaticSolution& s = solver.solve();
    std::vector<double> beta;
    for (std::size_t k = 0; k < centers.size(); ++k)
      beta.push_back(1.0 + scene.particles.susceptibility[k]);
    loads = solver.cylinder_loads(centers, a, mu0, beta, 0.0, scene.domain.height, 360);
    iterations = s.iterations;
    symmetry_defect = s.symmetry_defect;
    field.x = mp.x;
    field.y = mp.y;
    field.hx = s.hx;
    field.hy = s.hy;
    field.region.assign(mp.region.begin(), mp.region.end());
    field.wall = mp.dirichlet;
    report.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // H at the requested points (after the timing: not part of the solve): MLS fit (M4) of the
    // particles of each point's region
    field_samples_ = {};
    for (std::size_t k = 0; k < field_points_.size(); ++k) {
      const int region = k < field_regions_.size() ? field_regions_[k] : 0;
      double hx = std::nan(""), hy = std::nan("");
      const bool ok = solver.field_at(field_points_[k][0], field_points_[k][1], region, hx, hy);
      field_samples_.hx.push_back(ok ? hx : std::nan(""));
      field_samples_.hy.push_back(ok ? hy : std::nan(""));
      field_samples_.region.push_back(ok ? region : -1);
    }
    std::ostringstream err;
    err << "sph: " << n << " particles (" << n - cylinder_particles - wall_particles << " fluid, "
        << cylinder_particles << " cylinder, " << wall_particles
        << " wall), a/dp = " << std::setprecision(4) << a / dp << ", h/dp = " << h / dp << ", "
        << s.unknowns << " unknowns, " << s.nonzeros
        << " nonzeros, max |A - A^T| / max |A| = " << std::setprecision(2) << s.symmetry_defect
        << "\n";
    err << "sph: CG (diagonal) " << s.iterations << " iterations, relative residual "
        << std::setprecision(3) << s.residual << "; wall time " << report.wall_time_s
        << " s: assembly " << s.assembly_time << " solve " << s.solve_time << " gradient "
        << s.gradient_time << "\n";
    std::size_t interior = 0;
    double smallest = 0;
    for (const auto& l : loads) {
      interior += l.from_interior;
      if (!l.from_interior && (smallest == 0 || l.ring_radius < smallest))
        smallest = l.ring_radius;
    }
    if (!loads.empty() && !interface) {
      err << "sph: Maxwell stress (360 points): " << loads.size() - interior
          << " cylinders on fluid circles";
      if (smallest > 0)
        err << " (smallest a + " << std::setprecision(3) << (smallest - a) / dp << " dp)";
      err << ", " << interior
          << " on the surface from the interior field (gap below two kernel supports)\n";
    }
    if (interface)
      err << "sph: interface formulation (M6-M8), " << (loads.empty() ? 0 : loads[0].harmonic_modes)
          << " harmonic modes per cylinder, " << s.interface_corrections
          << " flux-correction passes (last change " << std::setprecision(2) << s.interface_change
          << ")\n";
    if (!interface)
      report.method = interior == 0              ? "sph-ring"
                      : interior == loads.size() ? "sph-surface"
                                                 : "sph-ring+surface";
    if (report_)
      std::cerr << err.str();
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("Particles/centers: ") + e.what());
  }
  report.loads.assign(loads.begin(), loads.end()); // the Maxwell load without its ring record
  return report;
}

} // namespace magchain

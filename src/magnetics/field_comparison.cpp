#include "src/magnetics/field_comparison.h"
#include "sph/periodic.h"

#include "src/magnetics/fe_magnetic_solver.h"
#include "src/magnetics/sph_magnetic_solver.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace magchain {

namespace {

// Distance to the nearest cylinder surface; `second`: to the second nearest (gaps).
double nearest_surface_distance(const Scene& scene, double x, double y, int& inside,
                                double& second) {
  const double a = scene.particles.radius, length = scene.domain.length;
  double best = std::numeric_limits<double>::infinity();
  second = best;
  inside = 0;
  for (std::size_t k = 0; k < scene.particles.count(); ++k) {
    double dx = x - scene.particles.centers[k][0];
    dx = sph::nearest_image(dx, length);
    const double r = std::hypot(dx, y - scene.particles.centers[k][1]);
    const double d = std::abs(r - a);
    second = std::min(second, std::max(best, d));
    best = std::min(best, d);
    if (r < a)
      inside = static_cast<int>(k) + 1;
  }
  return best;
}

// Fills fe/sph values of `samples` from the solvers' FieldSamples starting at `offset`.
void take_values(std::vector<ComparedSample>& samples, const FieldSamples& fe,
                 std::size_t fe_offset, const FieldSamples* sph, std::size_t sph_offset) {
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ComparedSample& s = samples[k];
    const std::size_t f = fe_offset + k;
    const bool fe_ok = fe.region[f] == s.region && std::isfinite(fe.hx[f]);
    s.fe_hx = fe_ok ? fe.hx[f] : 0.0;
    s.fe_hy = fe_ok ? fe.hy[f] : 0.0;
    bool sph_ok = true;
    if (sph) { // otherwise the SPH values were set from the particles
      const std::size_t q = sph_offset + k;
      sph_ok = sph->region[q] == s.region;
      s.sph_hx = sph_ok ? sph->hx[q] : 0.0;
      s.sph_hy = sph_ok ? sph->hy[q] : 0.0;
    }
    s.valid = fe_ok && sph_ok;
  }
}

std::vector<FieldDifferenceNorms> region_norms(const ComparedSampleSet& set, double support,
                                               double h0) {
  enum class Band { all, bulk, gaps }; // gaps: within one support of two surfaces
  struct Selection {
    const char* name;
    bool cylinders;
    Band band;
  };
  const Selection selections[] = {{"fluid", false, Band::all},
                                  {"cylinders", true, Band::all},
                                  {"fluid bulk", false, Band::bulk},
                                  {"cylinders bulk", true, Band::bulk},
                                  {"fluid gaps", false, Band::gaps}};
  std::vector<FieldDifferenceNorms> out;
  for (const auto& selection : selections) {
    FieldDifferenceNorms n;
    n.sample_set = set.name;
    n.region = selection.name;
    double sum[4] = {0, 0, 0, 0};
    for (const auto& s : set.samples) {
      if ((s.region > 0) != selection.cylinders)
        continue;
      if (selection.band == Band::bulk && s.surface_distance < support)
        continue;
      if (selection.band == Band::gaps && s.second_surface_distance >= support)
        continue;
      ++n.samples;
      if (!s.valid) {
        ++n.missing;
        continue;
      }
      const double dx = s.sph_hx - s.fe_hx, dy = s.sph_hy - s.fe_hy;
      const double d[4] = {std::hypot(dx, dy), dx, dy,
                           std::hypot(s.sph_hx, s.sph_hy) - std::hypot(s.fe_hx, s.fe_hy)};
      for (int c = 0; c < 4; ++c) {
        sum[c] += d[c] * d[c];
        n.max[c] = std::max(n.max[c], std::abs(d[c]) / h0);
      }
    }
    const std::size_t used = n.samples - n.missing;
    for (int c = 0; c < 4; ++c)
      n.l2[c] = used > 0 ? std::sqrt(sum[c] / used) / h0 : 0.0;
    out.push_back(n);
  }
  return out;
}

void write_csv(const ComparedSampleSet& set, const std::string& file) {
  std::ofstream out(file);
  if (!out)
    throw std::runtime_error("cannot write '" + file + "'");
  out << "x,y,region,surface_distance,fe_Hx,fe_Hy,fe_Hmag,sph_Hx,sph_Hy,sph_Hmag,dHx,dHy,dHmag,"
         "valid\n";
  out << std::setprecision(10);
  for (const auto& s : set.samples)
    out << s.x << ',' << s.y << ',' << s.region << ',' << s.surface_distance << ',' << s.fe_hx
        << ',' << s.fe_hy << ',' << std::hypot(s.fe_hx, s.fe_hy) << ',' << s.sph_hx << ','
        << s.sph_hy << ',' << std::hypot(s.sph_hx, s.sph_hy) << ',' << s.sph_hx - s.fe_hx << ','
        << s.sph_hy - s.fe_hy << ','
        << std::hypot(s.sph_hx, s.sph_hy) - std::hypot(s.fe_hx, s.fe_hy) << ',' << s.valid << '\n';
}

// ASCII VTK unstructured grid (ParaView): the grid as quads between neighbouring samples,
// particles as vertices; point data H_fe, H_sph, dH (vectors), their magnitudes, region, valid.
void write_vtu(const ComparedSampleSet& set, const std::string& file) {
  std::ofstream out(file);
  if (!out)
    throw std::runtime_error("cannot write '" + file + "'");
  const auto& s = set.samples;
  const bool grid = set.nx > 1 && set.ny > 1;
  const std::size_t cells = grid ? (set.nx - 1) * (set.ny - 1) : s.size();
  out << std::setprecision(10);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
      << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << s.size() << "\" NumberOfCells=\""
      << cells << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
      << "format=\"ascii\">\n";
  for (const auto& p : s)
    out << p.x << ' ' << p.y << " 0\n";
  out << "</DataArray>\n</Points>\n<Cells>\n"
      << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  if (grid) {
    for (std::size_t j = 0; j + 1 < set.ny; ++j)
      for (std::size_t i = 0; i + 1 < set.nx; ++i) {
        const std::size_t k = j * set.nx + i;
        out << k << ' ' << k + 1 << ' ' << k + 1 + set.nx << ' ' << k + set.nx << '\n';
      }
  } else {
    for (std::size_t k = 0; k < s.size(); ++k)
      out << k << '\n';
  }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 1; c <= cells; ++c)
    out << c * (grid ? 4 : 1) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c)
    out << (grid ? 9 : 1) << '\n';
  out << "</DataArray>\n</Cells>\n<PointData Scalars=\"dH_magnitude\" Vectors=\"dH\">\n";
  auto vector = [&](const char* name, auto hx, auto hy) {
    out << "<DataArray type=\"Float64\" Name=\"" << name
        << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& p : s)
      out << hx(p) << ' ' << hy(p) << " 0\n";
    out << "</DataArray>\n";
  };
  auto scalar = [&](const char* name, auto value) {
    out << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (const auto& p : s)
      out << value(p) << '\n';
    out << "</DataArray>\n";
  };
  vector(
      "H_fe", [](const ComparedSample& p) { return p.fe_hx; },
      [](const ComparedSample& p) { return p.fe_hy; });
  vector(
      "H_sph", [](const ComparedSample& p) { return p.sph_hx; },
      [](const ComparedSample& p) { return p.sph_hy; });
  vector(
      "dH", [](const ComparedSample& p) { return p.sph_hx - p.fe_hx; },
      [](const ComparedSample& p) { return p.sph_hy - p.fe_hy; });
  scalar("H_fe_magnitude", [](const ComparedSample& p) { return std::hypot(p.fe_hx, p.fe_hy); });
  scalar("H_sph_magnitude", [](const ComparedSample& p) { return std::hypot(p.sph_hx, p.sph_hy); });
  scalar("dH_magnitude", [](const ComparedSample& p) {
    return std::hypot(p.sph_hx - p.fe_hx, p.sph_hy - p.fe_hy);
  });
  scalar("dHmag", [](const ComparedSample& p) {
    return std::hypot(p.sph_hx, p.sph_hy) - std::hypot(p.fe_hx, p.fe_hy);
  });
  scalar("region", [](const ComparedSample& p) { return p.region; });
  scalar("surface_distance", [](const ComparedSample& p) { return p.surface_distance; });
  scalar("valid", [](const ComparedSample& p) { return p.valid ? 1 : 0; });
  out << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

} // namespace

const FieldDifferenceNorms& FieldComparison::find(const std::string& sample_set,
                                                  const std::string& region) const {
  for (const auto& n : norms)
    if (n.sample_set == sample_set && n.region == region)
      return n;
  throw std::out_of_range("FieldComparison: no norms for " + sample_set + " / " + region);
}

FieldComparison compare_fields(const Scene& scene, const FieldComparisonOptions& options) {
  if (!(options.grid_points_per_radius > 0))
    throw InputError("--grid must be > 0 (sample points per cylinder radius)");
  if (scene.magnetics.applied_field <= 0)
    throw InputError("Magnetics/applied field must be > 0 to compare fields");
  const double a = scene.particles.radius, length = scene.domain.length;
  const double height = scene.domain.height, h0 = scene.magnetics.applied_field;
  const double support = sph::support_factor(scene.sph.kernel) * scene.sph.smoothing_length_factor *
                         scene.particle_spacing();
  FieldComparison result;

  // the regular grid, cell-centred (no sample on a wall or on the periodic seam)
  ComparedSampleSet& grid = result.grid;
  grid.name = "grid";
  grid.nx = std::max<std::size_t>(2, std::lround(length / a * options.grid_points_per_radius));
  grid.ny = std::max<std::size_t>(2, std::lround(height / a * options.grid_points_per_radius));
  std::vector<std::array<double, 2>> grid_points;
  std::vector<int> grid_regions;
  for (std::size_t j = 0; j < grid.ny; ++j)
    for (std::size_t i = 0; i < grid.nx; ++i) {
      ComparedSample s;
      s.x = (i + 0.5) * length / grid.nx;
      s.y = (j + 0.5) * height / grid.ny;
      s.surface_distance =
          nearest_surface_distance(scene, s.x, s.y, s.region, s.second_surface_distance);
      grid.samples.push_back(s);
      grid_points.push_back({{s.x, s.y}});
      grid_regions.push_back(s.region);
    }

  // SPH first: its particles are sample points of the FE field too
  SPHMagneticSolver sph(scene);
  sph.set_field_points(grid_points, grid_regions);
  const MagneticForceReport sph_report = sph.compute(scene.particles.centers);
  const FieldSamples sph_grid = sph.field_samples();
  ComparedSampleSet& particles = result.particles;
  particles.name = "particles";
  std::vector<std::array<double, 2>> fe_points = grid_points;
  if (options.at_particles) {
    const auto& f = sph.last_field();
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      if (f.wall[i])
        continue;
      ComparedSample s;
      s.x = f.x[i];
      s.y = f.y[i];
      int inside = 0;
      s.surface_distance =
          nearest_surface_distance(scene, s.x, s.y, inside, s.second_surface_distance);
      s.region = f.region[i];
      s.sph_hx = f.hx[i];
      s.sph_hy = f.hy[i];
      particles.samples.push_back(s);
      fe_points.push_back({{s.x, s.y}});
    }
  }

  FEMagneticSolver fe(scene);
  fe.set_field_points(fe_points, {});
  const MagneticForceReport fe_report = fe.compute(scene.particles.centers);
  take_values(grid.samples, fe.field_samples(), 0, &sph_grid, 0);
  take_values(particles.samples, fe.field_samples(), grid_points.size(), nullptr, 0);

  result.norms = region_norms(grid, support, h0);
  if (options.at_particles)
    for (const auto& n : region_norms(particles, support, h0))
      result.norms.push_back(n);
  result.fe_loads = fe_report.loads;
  result.sph_loads = sph_report.loads;
  result.fe_wall_time_s = fe_report.wall_time_s;
  result.sph_wall_time_s = sph_report.wall_time_s;
  double scale = 0, worst = 0;
  for (std::size_t k = 0; k < fe_report.loads.size(); ++k) {
    const auto& f = fe_report.loads[k];
    const auto& s = sph_report.loads[k];
    scale = std::max(scale, std::hypot(f.force_x, f.force_y));
    worst = std::max(worst, std::hypot(s.force_x - f.force_x, s.force_y - f.force_y));
  }
  result.force_difference = scale > 0 ? worst / scale : 0.0;

  if (!options.output_directory.empty()) {
    std::filesystem::create_directories(options.output_directory);
    const std::string dir = options.output_directory + "/";
    write_vtu(grid, dir + "fields_grid.vtu");
    write_csv(grid, dir + "fields_grid.csv");
    if (options.at_particles) {
      write_vtu(particles, dir + "fields_particles.vtu");
      write_csv(particles, dir + "fields_particles.csv");
    }
  }
  return result;
}

namespace {

void print_norms(const FieldComparison& c, std::ostream& out) {
  out << "sample_set,region,samples,missing,l2_dH,max_dH,l2_dHx,max_dHx,l2_dHy,max_dHy,"
         "l2_dHmag,max_dHmag\n";
  out << std::setprecision(4);
  for (const auto& n : c.norms) {
    out << n.sample_set << ',' << n.region << ',' << n.samples << ',' << n.missing;
    for (int k = 0; k < 4; ++k)
      out << ',' << n.l2[k] << ',' << n.max[k];
    out << '\n';
  }
}

void print_forces(const Scene& scene, const FieldComparison& c, std::ostream& out) {
  out << "cylinder,x,y,fe_Fx,fe_Fy,fe_Tz,sph_Fx,sph_Fy,sph_Tz,dF_over_max_fe_F\n";
  double scale = 0;
  for (const auto& f : c.fe_loads)
    scale = std::max(scale, std::hypot(f.force_x, f.force_y));
  for (std::size_t k = 0; k < c.fe_loads.size(); ++k) {
    const auto& f = c.fe_loads[k];
    const auto& s = c.sph_loads[k];
    out << std::setprecision(10) << k + 1 << ',' << scene.particles.centers[k][0] << ','
        << scene.particles.centers[k][1] << ',' << f.force_x << ',' << f.force_y << ',' << f.torque
        << ',' << s.force_x << ',' << s.force_y << ',' << s.torque << ',' << std::setprecision(4)
        << (scale > 0 ? std::hypot(s.force_x - f.force_x, s.force_y - f.force_y) / scale : 0.0)
        << '\n';
  }
}

} // namespace

double parse_grid_option(const std::string& text) {
  return positive_option("--grid", text, "sample points per cylinder radius");
}

int fields_command(const Scene& scene, const FieldComparisonOptions& options, std::ostream& out) {
  const FieldComparison c = compare_fields(scene, options);
  std::cerr << "fields: grid " << c.grid.nx << " x " << c.grid.ny << ", "
            << c.particles.samples.size() << " SPH particles; FE " << std::setprecision(3)
            << c.fe_wall_time_s << " s, SPH " << c.sph_wall_time_s
            << " s; norms relative to H0 = " << scene.magnetics.applied_field
            << " A/m; max_i |F_sph - F_fe| / max |F_fe| = " << c.force_difference << "\n";
  print_norms(c, out);
  out << "\n";
  print_forces(scene, c, out);
  if (!options.output_directory.empty()) {
    std::ofstream norms(options.output_directory + "/field_norms.csv");
    print_norms(c, norms);
    std::ofstream forces(options.output_directory + "/force_differences.csv");
    print_forces(scene, c, forces);
    std::cerr << "fields: wrote " << options.output_directory
              << "/{fields_grid,fields_particles}.{vtu,csv}, field_norms.csv, "
                 "force_differences.csv\n";
  }
  return 0;
}

} // namespace magchain

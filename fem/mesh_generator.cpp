#include "fem/mesh_generator.h"
#include "fem/periodic.h"

#include <deal.II/base/timer.h>
#include <deal.II/grid/grid_tools.h>

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

namespace magchain::fem {

using dealii::Point;

namespace {

// gmsh keeps global state: one model per call, always finalised (also on errors), and
// one session at a time in the process (verification drivers run cases on threads).
std::mutex gmsh_mutex;
struct GmshSession {
  std::lock_guard<std::mutex> lock{gmsh_mutex};
  GmshSession() {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 1);
    gmsh::model::add("magchain");
  }
  ~GmshSession() { gmsh::finalize(); }
};

} // namespace

bool is_gmsh_number_option(const std::string& name) {
  GmshSession session;
  double value = 0;
  try {
    gmsh::option::getNumber(name, value);
    return true;
  } catch (...) { // gmsh 4.8 throws an int for an unknown option
    return false;
  }
}

namespace {

// Mesh-size slopes relative to the grading (see generate_fitted_mesh): away from the
// midpoint of a narrow gap, and the extra growth with the depth inside a cylinder.
constexpr double gap_grading_factor = 0.3, interior_grading_factor = 2.0;

// A narrow gap between two surfaces (cylinder-cylinder or cylinder-wall): the mesh size
// at its midpoint is gap / gap_cells.
struct GapPoint {
  double x, y, size;
};

std::vector<GapPoint> narrow_gaps(const ProblemDescription& p,
                                  const std::vector<std::array<double, 2>>& c, const FEOptions& o) {
  const double a = p.radius;
  const double hc = o.cylinder_mesh_size * a;
  std::vector<GapPoint> gaps;
  auto add = [&](double x, double y, double gap) {
    const double size = gap / o.gap_cells;
    if (size < hc)
      gaps.push_back({x, y, size});
  };
  for (std::size_t i = 0; i < c.size(); ++i) {
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      double dx = c[j][0] - c[i][0];
      if (p.geometry == Geometry::channel)
        dx = nearest_image(dx, p.length);
      const double dy = c[j][1] - c[i][1];
      const double d = std::hypot(dx, dy);
      const double gap = d - 2 * a;
      // the midpoint of the gap, on the line of centres
      add(c[i][0] + 0.5 * dx, c[i][1] + 0.5 * dy, gap);
    }
    if (p.geometry == Geometry::channel) {
      // the cylinder's own periodic image, and both walls
      add(c[i][0] + 0.5 * p.length, c[i][1], p.length - 2 * a);
      add(c[i][0] - 0.5 * p.length, c[i][1], p.length - 2 * a);
      add(c[i][0], 0.5 * (c[i][1] - a), c[i][1] - a);
      add(c[i][0], 0.5 * (c[i][1] + a + p.height), p.height - c[i][1] - a);
    }
  }
  return gaps;
}

} // namespace

PeriodicCut choose_periodic_cut(const ProblemDescription& p, bool force_slanted) {
  const double L = p.length, a = p.radius;
  double best = -1e300, best_x = 0;
  const int samples = 2000;
  for (int k = 0; k < samples; ++k) {
    const double x = L * k / samples;
    double clearance = 1e300;
    for (const auto& c : p.centers)
      clearance = std::min(clearance, std::abs(nearest_image(x - c[0], L)) - a);
    if (clearance > best + 1e-12 * L) {
      best = clearance;
      best_x = x;
    }
  }
  const PeriodicCut vertical{best_x, 0.0, best};
  // A vertical cut is kept while it clears every cylinder by more than the cells beside the
  // circles (0.2 a by default). Closer, those cells are squeezed between the circle and the
  // cut: a steady Mn = 0.16 Table 1 chain spans the period to within 0.021 a, and its mesh
  // with the vertical cut took 97 CG iterations, gave a force error of 5.4e-5 (against a
  // fine Q3 solution) and end-cylinder torques of 3.5e-4 F a (exactly 0); with a slanted
  // cut: 18, 3.7e-6 and 2.1e-5 F a. So the cut with more room is taken then, usually a
  // slanted one along the chain.
  if ((best >= 0.25 * a && !force_slanted) || p.centers.empty())
    return vertical;

  // Slanted cuts x = x0 + s y: centre i lies |b_i - x0| / sqrt(1 + s^2) from the cut
  // (nearest image), b_i = x_i - s y_i mod L, so the best x0 for a slope is the middle of
  // the widest gap between the sorted b_i (exact, and moves with a shift of every x_i).
  PeriodicCut slanted;
  slanted.clearance = -1e300;
  const int steps = 280; // 0.25 deg up to 70 deg, near-vertical slopes first
  std::vector<double> b(p.centers.size());
  for (int k = 1; k <= 2 * steps; ++k) {
    const double theta = (k % 2 ? 1 : -1) * ((k + 1) / 2) * (M_PI / 180) * 70.0 / steps;
    const double s = std::tan(theta);
    for (std::size_t i = 0; i < b.size(); ++i)
      b[i] = nearest_image(p.centers[i][0] - s * p.centers[i][1], L);
    std::sort(b.begin(), b.end());
    double gap = b.front() + L - b.back(), x0 = b.back() + 0.5 * gap;
    for (std::size_t i = 1; i < b.size(); ++i)
      if (b[i] - b[i - 1] > gap) {
        gap = b[i] - b[i - 1];
        x0 = b[i - 1] + 0.5 * gap;
      }
    const double clearance = 0.5 * gap / std::sqrt(1 + s * s) - a;
    if (clearance > slanted.clearance + 1e-12 * L)
      slanted = {x0 - L * std::floor(x0 / L), s, clearance};
  }
  const PeriodicCut& wider = force_slanted || slanted.clearance > best ? slanted : vertical;
  if (wider.clearance >= 0.02 * a)
    return wider;
  if (best >= 0.02 * a)
    return vertical;
  throw FEInputError("Particles/centers: the cylinders cover every x of the channel; no "
                     "periodic cut of the mesh avoids them");
}

double wrap_into_cut(const FittedMesh& mesh, double L, double x, double y) {
  const double x0 = mesh.periodic_cut + mesh.periodic_cut_slope * y;
  return x0 + std::fmod(std::fmod(x - x0, L) + L, L);
}

double distance_to_cut(const FittedMesh& mesh, double L, double x, double y) {
  const double s = mesh.periodic_cut_slope;
  return std::abs(std::remainder(mesh.periodic_cut + s * y - x, L)) / std::sqrt(1 + s * s);
}

namespace {

// Wall times of the generation's stages, into FittedMesh::stage_times.
class StageClock {
public:
  explicit StageClock(FittedMesh& mesh) : mesh_(mesh) {}
  void lap(const char* stage) {
    const double t = timer_.wall_time();
    mesh_.stage_times.emplace_back(stage, t - last_);
    last_ = t;
  }
  double total() const { return timer_.wall_time(); }

private:
  FittedMesh& mesh_;
  dealii::Timer timer_;
  double last_ = 0;
};

// The quadrilaterals gmsh made: vertices, cells (node indices, either orientation) and their
// material (0 fluid, i + 1 cylinder i).
struct QuadMesh {
  std::vector<Point<2>> vertices;
  std::vector<std::vector<unsigned int>> quads;
  std::vector<unsigned int> material;
};

// The gmsh surfaces of the fluid and of each cylinder.
struct MeshSurfaces {
  std::vector<int> fluid, disk;
};

// Twice the signed area of a polygon (positive counter-clockwise).
double doubled_area(const std::vector<Point<2>>& vertices, const std::vector<unsigned int>& q) {
  double area = 0;
  for (unsigned int v = 0; v < q.size(); ++v) {
    const Point<2>& p0 = vertices[q[v]];
    const Point<2>& p1 = vertices[q[(v + 1) % q.size()]];
    area += p0[0] * p1[1] - p1[0] * p0[1];
  }
  return area;
}

// Centres in the mesh frame: channel x0 + s y <= x < x0 + s y + L; free space as given, with
// the outer circle around the cluster.
void place_centers(const ProblemDescription& p, const FEOptions& o, FittedMesh& mesh) {
  const std::size_t n = p.centers.size();
  mesh.centers = p.centers;
  if (p.geometry == Geometry::channel) {
    const PeriodicCut cut = choose_periodic_cut(p, o.force_slanted_cut);
    mesh.periodic_cut = cut.x0;
    mesh.periodic_cut_slope = cut.slope;
    for (auto& c : mesh.centers)
      c[0] = wrap_into_cut(mesh, p.length, c[0], c[1]);
    return;
  }
  double extent = 0;
  for (const auto& c : mesh.centers) {
    mesh.cluster_center[0] += c[0] / n;
    mesh.cluster_center[1] += c[1] / n;
  }
  for (const auto& c : mesh.centers)
    extent =
        std::max(extent, std::hypot(c[0] - mesh.cluster_center[0], c[1] - mesh.cluster_center[1]));
  mesh.outer_radius = extent + p.outer_radius * p.radius;
}

// Matching nodes on the cut x = x0 + s y and its image: the straight curves whose both end
// points lie on the line.
void set_periodic_sides(const ProblemDescription& p, double x0, double slope) {
  const double L = p.length, tol = 1e-3 * p.radius;
  gmsh::vectorpair curves;
  gmsh::model::getEntities(curves, 1);
  std::vector<int> left, right;
  for (const auto& cv : curves) {
    gmsh::vectorpair ends;
    gmsh::model::getBoundary({cv}, ends, false, false, false);
    if (ends.size() != 2)
      continue; // a circle
    bool on_left = true, on_right = true;
    double y_min = 1e300, y_max = -1e300;
    for (const auto& e : ends) {
      std::vector<double> xyz;
      gmsh::model::getValue(0, e.second, {}, xyz);
      const double d = xyz[0] - x0 - slope * xyz[1];
      on_left = on_left && std::abs(d) < tol;
      on_right = on_right && std::abs(d - L) < tol;
      y_min = std::min(y_min, xyz[1]);
      y_max = std::max(y_max, xyz[1]);
    }
    if (y_max - y_min < tol)
      continue;
    if (on_left)
      left.push_back(cv.second);
    if (on_right)
      right.push_back(cv.second);
  }
  if (left.size() != 1 || right.size() != 1)
    throw std::runtime_error("gmsh: could not identify the periodic sides of the channel");
  gmsh::model::mesh::setPeriodic(1, right, left, {1, 0, 0, L, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
}

// The domain (rectangle, parallelogram between a slanted cut and its image, or the outer
// disc) fragmented by the cylinders' discs at `centers` (x0: the cut in the gmsh frame).
MeshSurfaces build_geometry(const ProblemDescription& p, const FittedMesh& mesh,
                            const std::vector<std::array<double, 2>>& centers, double x0) {
  namespace occ = gmsh::model::occ;
  const double L = p.length, H = p.height, a = p.radius, slope = mesh.periodic_cut_slope;
  const bool channel = p.geometry == Geometry::channel;
  int domain;
  if (!channel) {
    domain = occ::addDisk(mesh.cluster_center[0], mesh.cluster_center[1], 0, mesh.outer_radius,
                          mesh.outer_radius);
  } else if (slope == 0) {
    domain = occ::addRectangle(x0, 0, 0, L, H);
  } else {
    const int p0 = occ::addPoint(x0, 0, 0), p1 = occ::addPoint(x0 + L, 0, 0);
    const int p2 = occ::addPoint(x0 + L + slope * H, H, 0);
    const int p3 = occ::addPoint(x0 + slope * H, H, 0);
    const int loop = occ::addCurveLoop(
        {occ::addLine(p0, p1), occ::addLine(p1, p2), occ::addLine(p2, p3), occ::addLine(p3, p0)});
    domain = occ::addPlaneSurface({loop});
  }
  gmsh::vectorpair tools;
  for (const auto& c : centers)
    tools.push_back({2, occ::addDisk(c[0], c[1], 0, a, a)});
  gmsh::vectorpair out;
  std::vector<gmsh::vectorpair> out_map;
  if (tools.empty()) // no cylinders: the bare channel (or disc)
    out_map.push_back({{2, domain}});
  else
    occ::fragment({{2, domain}}, tools, out, out_map);
  occ::synchronize();

  MeshSurfaces surfaces;
  surfaces.disk.resize(centers.size());
  for (std::size_t i = 0; i < centers.size(); ++i) {
    if (out_map[1 + i].size() != 1)
      throw FEInputError("Particles/centers: cylinder " + std::to_string(i + 1) +
                         " intersects another cylinder or the domain boundary");
    surfaces.disk[i] = out_map[1 + i][0].second;
  }
  for (const auto& e : out_map[0])
    if (std::find(surfaces.disk.begin(), surfaces.disk.end(), e.second) == surfaces.disk.end())
      surfaces.fluid.push_back(e.second);
  if (channel)
    set_periodic_sides(p, x0, slope);
  return surfaces;
}

// Mesh size (a size callback, evaluated at every point gmsh asks for: the minimum of
//   near the circles : hc + grading * (distance to the nearest circle),
//   narrow gaps      : h_gap + gap_slope * (distance to the gap's midpoint),
// capped at hmax, and inside a cylinder increased by interior_slope * (depth below its
// circle), since the field inside is smooth). The gap cones set the size of the whole
// neighbourhood of a chain (docs/verification/fem-forces.md measures the force error of the
// N = 9 chain with these slopes). gmsh sizes are twice the final ones (the subdivision into
// quads halves every edge). `size_scale` must outlive the mesh generation.
void set_mesh_size(const ProblemDescription& p, const FEOptions& o, const FittedMesh& mesh,
                   const std::vector<std::array<double, 2>>& centers, const double& size_scale) {
  const double a = p.radius;
  const double hc = o.cylinder_mesh_size * a;
  const double grading = o.mesh_grading > 0 ? o.mesh_grading : o.cylinder_mesh_size;
  const double hmax = p.geometry == Geometry::channel ? std::max(hc, o.max_mesh_size * a)
                                                      : std::max(hc, 0.25 * mesh.outer_radius);
  const double gap_slope = gap_grading_factor * grading;
  const double interior_slope = interior_grading_factor * grading;
  const std::vector<GapPoint> gaps = narrow_gaps(p, centers, o);
  gmsh::model::mesh::setSizeCallback([centers, gaps, a, hc, hmax, grading, gap_slope,
                                      interior_slope,
                                      &size_scale](int, int, double x, double y, double) {
    double h = hmax, depth = 0;
    for (const auto& c : centers) {
      const double r = std::hypot(x - c[0], y - c[1]);
      h = std::min(h, hc + grading * std::abs(r - a));
      depth = std::max(depth, a - r);
    }
    for (const auto& g : gaps)
      h = std::min(h, g.size + gap_slope * std::hypot(x - g.x, y - g.y));
    return 2 * size_scale * std::min(hmax, h + interior_slope * depth);
  });
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  // the 1D mesh integrates the size along each curve; the default precision (1e-9) costs
  // 20000 size evaluations per circle; 1e-6 places the nodes as well
  gmsh::option::setNumber("Mesh.LcIntegrationPrecision", 1e-6);
  gmsh::option::setNumber("Mesh.Algorithm", 6);
  gmsh::option::setNumber("Mesh.RecombineAll", 1);
  gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 1);
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  for (const auto& [name, value] : o.gmsh_options)
    gmsh::option::setNumber(name, value);
}

// The 2D mesh's quads (x shifted back by `shift`); returns true if a surface holds quads of
// both orientations, i.e. the mesh folds over itself.
bool extract_quads(const MeshSurfaces& surfaces, double shift, QuadMesh& out) {
  std::vector<std::size_t> node_tags;
  std::vector<double> coord, parametric;
  std::map<std::size_t, unsigned int> index;
  out = QuadMesh{};
  gmsh::model::mesh::getNodes(node_tags, coord, parametric, -1, -1, false, false);
  for (std::size_t k = 0; k < node_tags.size(); ++k) {
    index[node_tags[k]] = out.vertices.size();
    out.vertices.emplace_back(coord[3 * k] + shift, coord[3 * k + 1]);
  }
  bool folded = false;
  auto collect = [&](int surface, unsigned int material) {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> element_tags, element_nodes;
    gmsh::model::mesh::getElements(types, element_tags, element_nodes, 2, surface);
    unsigned int positive = 0, negative = 0;
    for (std::size_t t = 0; t < types.size(); ++t) {
      if (types[t] != 3)
        throw std::runtime_error("gmsh produced a non-quadrilateral element (type " +
                                 std::to_string(types[t]) + ")");
      for (std::size_t e = 0; e + 3 < element_nodes[t].size(); e += 4) {
        const std::vector<unsigned int> q = {
            index.at(element_nodes[t][e]), index.at(element_nodes[t][e + 1]),
            index.at(element_nodes[t][e + 2]), index.at(element_nodes[t][e + 3])};
        ++(doubled_area(out.vertices, q) > 0 ? positive : negative);
        out.quads.push_back(q);
        out.material.push_back(material);
      }
    }
    folded = folded || (positive > 0 && negative > 0);
  };
  for (int s : surfaces.fluid)
    collect(s, 0);
  for (std::size_t i = 0; i < surfaces.disk.size(); ++i)
    collect(surfaces.disk[i], i + 1);
  return folded;
}

// gmsh's quad recombination can, rarely, fold the mesh over itself (overlapping cells beside
// a cylinder and no warning). A folded mesh is made again without the topological
// optimisation of the recombination, then with the simple recombination, then with every
// mesh size 7 % smaller or larger (a fold is a failure for one arrangement of nodes).
QuadMesh generate_quads(const MeshSurfaces& surfaces, double shift, double& size_scale,
                        FittedMesh& mesh, StageClock& clock) {
  struct Attempt {
    const char* option;
    double value, size_scale;
  };
  const std::vector<Attempt> fallbacks = {{nullptr, 0, 1.0},
                                          {"Mesh.RecombineOptimizeTopology", 0, 1.0},
                                          {"Mesh.RecombinationAlgorithm", 0, 1.0},
                                          {nullptr, 0, 0.93},
                                          {nullptr, 0, 1.07}};
  gmsh::model::mesh::generate(1);
  clock.lap("gmsh 1D");
  QuadMesh quads;
  for (std::size_t attempt = 0;; ++attempt) {
    if (fallbacks[attempt].option)
      gmsh::option::setNumber(fallbacks[attempt].option, fallbacks[attempt].value);
    gmsh::model::mesh::generate(2);
    clock.lap("gmsh 2D");
    const bool folded = extract_quads(surfaces, shift, quads);
    clock.lap("gmsh extract");
    if (!folded)
      return quads;
    if (attempt + 1 == fallbacks.size())
      throw std::runtime_error("gmsh: the quad mesh folds over itself (cells of both "
                               "orientations in one surface), also with simpler "
                               "recombination and mesh sizes 7 % off; change "
                               "Magnetics/FE/gap cells or cylinder mesh size slightly");
    ++mesh.regenerations;
    size_scale = fallbacks[attempt + 1].size_scale; // before the 1D mesh: both use it
    gmsh::model::mesh::clear();
    gmsh::model::mesh::generate(1);
  }
}

// The quads as a deal.II triangulation, every cell counter-clockwise in deal.II's order.
void create_triangulation(QuadMesh& quads, dealii::Triangulation<2>& tria) {
  std::vector<dealii::CellData<2>> cells(quads.quads.size());
  for (std::size_t k = 0; k < quads.quads.size(); ++k) {
    auto& q = quads.quads[k];
    if (doubled_area(quads.vertices, q) < 0) // gmsh surfaces may be oriented either way
      std::swap(q[1], q[3]);
    // counter-clockwise -> deal.II's lexicographic order (0, 1, 3, 2)
    cells[k].vertices = {q[0], q[1], q[3], q[2]};
    cells[k].material_id = quads.material[k];
  }
  dealii::SubCellData subcell_data;
  dealii::GridTools::delete_unused_vertices(quads.vertices, cells, subcell_data);
  dealii::GridTools::consistently_order_cells(cells);
  tria.clear();
  tria.create_triangulation(quads.vertices, cells, subcell_data);
}

// Snaps the interface and outer vertices onto the exact circles; sets boundary and manifold
// ids.
void snap_and_label(const ProblemDescription& p, const FittedMesh& mesh,
                    dealii::Triangulation<2>& tria) {
  const bool channel = p.geometry == Geometry::channel;
  const double a = p.radius;
  const double tol = 1e-6 * (channel ? std::min(p.length, p.height) : mesh.outer_radius);
  const double x0 = mesh.periodic_cut, slope = mesh.periodic_cut_slope;
  const double normal = 1 / std::sqrt(1 + slope * slope); // distance / horizontal offset
  for (const auto& cell : tria.active_cell_iterators()) {
    for (const unsigned int f : cell->face_indices()) {
      auto face = cell->face(f);
      if (face->at_boundary()) {
        const auto c = face->center();
        if (channel) {
          if (std::abs(c[1]) < tol)
            face->set_boundary_id(boundary_ids::bottom);
          else if (std::abs(c[1] - p.height) < tol)
            face->set_boundary_id(boundary_ids::top);
          else if (std::abs(c[0] - x0 - slope * c[1]) * normal < tol)
            face->set_boundary_id(boundary_ids::left);
          else if (std::abs(c[0] - x0 - slope * c[1] - p.length) * normal < tol)
            face->set_boundary_id(boundary_ids::right);
          else
            throw std::runtime_error("mesh: boundary face off the channel sides");
        } else {
          face->set_boundary_id(boundary_ids::outer);
          face->set_manifold_id(outer_manifold_id);
          for (unsigned int v = 0; v < 2; ++v) {
            Point<2>& x = face->vertex(v);
            const Point<2> center(mesh.cluster_center[0], mesh.cluster_center[1]);
            x = center + (x - center) * (mesh.outer_radius / (x - center).norm());
          }
        }
      } else if (cell->material_id() > 0 && cell->neighbor(f)->material_id() == 0) {
        const unsigned int i = cell->material_id() - 1;
        const Point<2> center(mesh.centers[i][0], mesh.centers[i][1]);
        face->set_manifold_id(i + 1);
        for (unsigned int v = 0; v < 2; ++v) {
          Point<2>& x = face->vertex(v);
          x = center + (x - center) * (a / (x - center).norm());
        }
      }
    }
  }
}

} // namespace

FittedMesh generate_fitted_mesh(const ProblemDescription& p, const FEOptions& o,
                                dealii::Triangulation<2>& tria) {
  FittedMesh mesh;
  StageClock clock(mesh);
  const bool channel = p.geometry == Geometry::channel;
  place_centers(p, o, mesh);
  clock.lap("cut");
  QuadMesh quads;
  {
    GmshSession session;
    clock.lap("gmsh start");
    // A slanted cut is meshed through the origin (x shifted back on the nodes), and in a
    // channel the discs sit at x rounded to 1e-9 a (the interface is snapped to the exact
    // circles below): a shift of every cylinder then gives the translate of the same mesh,
    // and a shift by L (round-off in the wrapped centres) the same mesh, not a new one.
    const bool slanted = channel && mesh.periodic_cut_slope != 0;
    const double shift = slanted ? mesh.periodic_cut : 0;
    const double a = p.radius;
    std::vector<std::array<double, 2>> centers = mesh.centers;
    if (channel)
      for (auto& c : centers)
        c[0] = 1e-9 * a * std::round((c[0] - shift) / (1e-9 * a));
    const MeshSurfaces surfaces = build_geometry(p, mesh, centers, mesh.periodic_cut - shift);
    clock.lap("geometry");
    double size_scale = 1.0; // 1, or slightly off it when a folded mesh is made again
    set_mesh_size(p, o, mesh, centers, size_scale);
    clock.lap("size callback");
    quads = generate_quads(surfaces, shift, size_scale, mesh, clock);
  }
  clock.lap("gmsh finalize");
  create_triangulation(quads, tria);
  clock.lap("triangulation");
  snap_and_label(p, mesh, tria);
  attach_circle_manifolds(mesh, tria);
  clock.lap("ids+manifolds");
  mesh.generation_time = clock.total();
  return mesh;
}

void attach_circle_manifolds(const FittedMesh& mesh, dealii::Triangulation<2>& tria) {
  for (std::size_t i = 0; i < mesh.centers.size(); ++i)
    tria.set_manifold(
        i + 1, dealii::SphericalManifold<2>(Point<2>(mesh.centers[i][0], mesh.centers[i][1])));
  if (mesh.outer_radius > 0)
    tria.set_manifold(outer_manifold_id, dealii::SphericalManifold<2>(Point<2>(
                                             mesh.cluster_center[0], mesh.cluster_center[1])));
}

} // namespace magchain::fem

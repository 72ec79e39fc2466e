// Google Benchmark of the FE magnetic solve for the paper's N = 9 chain
// (cases/forces_chain9.prm: a = 1.25 mm, L = 0.01 m, H = 0.025 m, gaps a/18.75, chi = 1,
// Q2): a fresh solve (gmsh mesh, setup, AMG, CG, Maxwell-stress forces) and a solve on the
// reused mesh after the chain has moved by 0.001 a (the mesh moved with it, the AMG
// hierarchy and the previous solution kept), as in a coupled run between remeshes.
// Reports DoFs per second; the per-stage times of a fresh solve are in
// verification/results/fe-chain9-speed.md (verification/fe_chain9_speed.sh).
//   ./magchain bench --benchmark_filter=fe_chain9
#include "fem/magnetostatics.h"

#include <benchmark/benchmark.h>

#include <array>
#include <vector>

namespace {

magchain::fem::ProblemDescription chain9() {
  magchain::fem::ProblemDescription p;
  p.length = 0.01;
  p.height = 0.025;
  p.radius = 0.00125;
  p.susceptibility = {1.0};
  p.applied_field = 1000;
  const double gap = p.radius / 18.75, pitch = 2 * p.radius + gap;
  for (int i = 0; i < 9; ++i)
    p.centers.push_back({0.5 * p.length, 0.5 * p.height + (i - 4) * pitch});
  return p;
}

void count(benchmark::State& state, const magchain::fem::MagnetostaticResult& result) {
  state.counters["dofs"] = result.dofs;
  // seconds per stage of the last solve (0: not done; the CSV output wants every counter)
  for (const char* stage : {"mesh generation", "mesh move", "setup", "assemble", "solve",
                            "solve: amg setup", "solve: cg", "forces"}) {
    const auto found = result.wall_times.find(stage);
    state.counters[stage] = found != result.wall_times.end() ? found->second : 0.0;
  }
  state.counters["dofs_per_s"] = benchmark::Counter(
      static_cast<double>(result.dofs) * state.iterations(), benchmark::Counter::kIsRate);
}

void fe_chain9_fresh(benchmark::State& state) {
  const auto problem = chain9();
  magchain::fem::MagnetostaticResult result;
  for (auto _ : state) {
    magchain::fem::MagnetostaticSolver solver(problem, magchain::fem::FEOptions{});
    result = solver.solve(problem.centers);
  }
  count(state, result);
}

void fe_chain9_moved(benchmark::State& state) {
  const auto problem = chain9();
  magchain::fem::MagnetostaticSolver solver(problem, magchain::fem::FEOptions{});
  magchain::fem::MagnetostaticResult result = solver.solve(problem.centers);
  // the chain shears back and forth by 0.001 a per solve: always within the reuse strain
  std::vector<std::array<double, 2>> centers = problem.centers;
  double sign = 1;
  for (auto _ : state) {
    for (std::size_t i = 0; i < centers.size(); ++i)
      centers[i][0] += sign * 1e-3 * problem.radius * (static_cast<double>(i) - 4) / 4;
    sign = -sign;
    result = solver.solve(centers);
    if (result.remeshed)
      state.SkipWithError("the moved mesh was regenerated");
  }
  count(state, result);
}

} // namespace

BENCHMARK(fe_chain9_fresh)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(fe_chain9_moved)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

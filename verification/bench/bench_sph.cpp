// Google Benchmark of the SPH fluid step (neighbour sort + wall extrapolation + rates +
// wall loads + integration) at the paper's Table 1 resolution: H = 0.025 m, L = 0.0125 m,
// dp = a/18.75 = 6.67e-5 m, about 70k particles. Reports particle-steps per second.
// implicit_fluid_step: the same channel with the backward-Euler viscous step
// (sph/implicit_viscosity.h) at the Table 1 chain's fluid (1 Pa s, Re_p = 0.00625, so
// rho = 5000 kg/m^3) and speed of sound (0.4 m/s), dt from the acoustic limit as in the
// chain run (11 times the explicit viscous limit at a/dp = 18.75): also reports the BiCGSTAB
// iterations per step.
// projection_fluid_step: the same with SPH/pressure step = projection (sph/projection_step.h),
// dt = 0.25 h/U from the advection CFL (41 times the acoustic one); also reports the pressure
// solve's conjugate-gradient iterations per step, with the Jacobi or the incomplete-Cholesky
// preconditioner.
//   ./magchain bench                         all sizes, all threads
//   ./magchain bench --benchmark_filter=70k  only the paper resolution
#include "src/input/scene.h"
#include "src/run/channel_flow.h"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <string>

namespace {

enum class Step {
  explicit_viscosity,
  implicit_viscosity,
  projection,
  projection_cholesky,
  projection_two_level
};

magchain::Scene table1_channel(double particles_per_radius, Step step) {
  const bool implicit_viscosity = step != Step::explicit_viscosity;
  const std::string pressure =
      step == Step::projection             ? " set pressure step = projection\n"
      : step == Step::projection_cholesky  ? " set pressure step = projection\n"
                                             " set pressure preconditioner = incomplete cholesky\n"
      : step == Step::projection_two_level ? " set pressure step = projection\n"
                                             " set pressure preconditioner = two-level\n"
                                             " set implicit viscous preconditioner = two-level\n"
                                           : "";
  const std::string domain = "subsection Domain\n set length = 0.0125\n set height = 0.025\nend\n";
  const std::string fluid =
      implicit_viscosity
          ? "subsection Fluid\n set viscosity = 1\n set particle Reynolds number = 0.00625\nend\n"
            "subsection Flow\n set mode = steady\n set shear rate amplitude = 0.8\n"
            " set initial velocity = linear shear\nend\n"
            "subsection SPH\n set viscous step = implicit\n set speed of sound = 0.4\n" +
                pressure + "end\n"
          : "subsection Fluid\n set viscosity = 1e-3\n set density = 1000\nend\n"
            "subsection Flow\n set mode = steady\nend\n";
  return magchain::read_scene_from_string(
      domain + fluid, {"SPH/particles per radius=" + std::to_string(particles_per_radius)},
      "bench");
}

void fluid_step(benchmark::State& state, double particles_per_radius, Step step) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  const bool implicit_viscosity = step != Step::explicit_viscosity;
  const bool projection = step == Step::projection || step == Step::projection_cholesky ||
                          step == Step::projection_two_level;
  const magchain::Scene scene = table1_channel(particles_per_radius, step);
  magchain::ChannelFlow flow = magchain::build_channel_flow(scene);
  std::vector<magchain::sph::RigidMotion> motions;
  std::vector<magchain::sph::RigidDisplacement> displacements;
  const double dt = flow.time_step;
  double t = 0;
  double iterations = 0, pressure_iterations = 0;
  for (auto _ : state) {
    flow.wall_motions(t, motions);
    flow.solver->evaluate(motions);
    if (implicit_viscosity)
      iterations += flow.solver->last_implicit_viscous_step().iterations;
    if (projection)
      pressure_iterations += flow.solver->last_projection().iterations;
    flow.wall_displacements(t, dt, displacements);
    flow.solver->advance(dt, displacements, motions);
    t += dt;
  }
  if (implicit_viscosity)
    state.counters["iterations_per_step"] = iterations / state.iterations();
  if (projection)
    state.counters["pressure_iterations_per_step"] = pressure_iterations / state.iterations();
  state.counters["dt"] = dt;
  const double particles = static_cast<double>(flow.solver->particles().size());
  state.counters["particles"] = particles;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(particles * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["threads"] = threads;
}

} // namespace

BENCHMARK_CAPTURE(fluid_step, 70k_paper_resolution, 18.75, Step::explicit_viscosity)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK_CAPTURE(fluid_step, 17k_half_resolution, 9.375, Step::explicit_viscosity)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK_CAPTURE(fluid_step, implicit_70k_paper_resolution, 18.75, Step::implicit_viscosity)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

BENCHMARK_CAPTURE(fluid_step, projection_70k_paper_resolution, 18.75, Step::projection)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5.0);
BENCHMARK_CAPTURE(fluid_step, projection_cholesky_70k_paper_resolution, 18.75,
                  Step::projection_cholesky)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5.0);
BENCHMARK_CAPTURE(fluid_step, projection_two_level_70k_paper_resolution, 18.75,
                  Step::projection_two_level)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5.0);
BENCHMARK_MAIN();

#!/usr/bin/python3
"""Throughput of a peer code on this machine: PySPH's transport-velocity Couette example
(Debian package python3-pysph) at about 70,000 particles, run for a fixed number of steps.

    /usr/bin/python3 verification/peers/pysph_couette.py [--dx 0.0024] [--steps 200] [--openmp]

Prints one CSV line: code,particles,steps,wall_time_s,particle_steps_per_s. The first
run compiles PySPH's kernels (minutes); that compile is not timed (a warm-up run of a few
steps precedes the timed run).
"""
import argparse
import os
import sys
import tempfile
import time

import pysph.examples.couette as couette


def configure(dx):
    couette.dx = dx
    couette.ghost_extent = 5 * dx
    couette.h0 = couette.hdx * dx
    couette.dt_cfl = 0.25 * couette.h0 / (couette.c0 + couette.Vmax)
    couette.dt_viscous = 0.125 * couette.h0 ** 2 / couette.nu
    couette.dt = min(couette.dt_cfl, couette.dt_viscous, couette.dt_force)


def run(steps, openmp, output_dir):
    app = couette.CouetteFlow(fname="couette_peer")
    args = ["--max-steps", str(steps), "--disable-output", "-d", output_dir, "-q"]
    if openmp:
        args.append("--openmp")
    start = time.perf_counter()
    app.run(args)
    elapsed = time.perf_counter() - start
    particles = sum(pa.get_number_of_particles(real=True) for pa in app.particles)
    return particles, elapsed


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--dx", type=float, default=0.0024)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--openmp", action="store_true")
    options = parser.parse_args()
    configure(options.dx)
    with tempfile.TemporaryDirectory() as output_dir:
        run(5, options.openmp, output_dir)  # compiles the kernels, not timed
        configure(options.dx)
        warm_particles, warm_time = run(5, options.openmp, output_dir)
        particles, elapsed = run(options.steps + 5, options.openmp, output_dir)
    # Subtract the fixed start-up cost measured by the 5-step run.
    steps = options.steps
    timed = elapsed - warm_time
    print("code,particles,steps,wall_time_s,particle_steps_per_s")
    print("pysph-tvf-couette%s,%d,%d,%.3f,%.0f" % ("-openmp" if options.openmp else "", particles,
                                                steps, timed, particles * steps / timed))


if __name__ == "__main__":
    sys.exit(main())

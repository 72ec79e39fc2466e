#!/usr/bin/env python3
"""The end joint of a chain run: the loads on the lowest cylinder along its pair's axis.

    python3 verification/end_joint.py RUN_DIR [RUN_DIR ...]

Reads RUN_DIR/cylinders.csv (a `magchain run` or a study's case directory). For each
half-strain window it prints the mean force on cylinder 1 along the axis from cylinder 1 to
cylinder 2, split by kind (hydrodynamic, magnetic, contact, film) [mN/m; positive pulls
cylinder 1 away from cylinder 2], the surface gap over a, and the axis's angle from the
vertical [deg]. The joint opens where the hydrodynamic pull exceeds the magnetic hold and
no contact force is left.
"""
import csv
import math
import sys

KINDS = ["hydro", "magnetic", "contact", "film"]
# The Table 1 channel: period L = 12.5 mm, radius a = 1.25 mm (cases/table1_chain8.prm).
PERIOD = 0.0125
RADIUS = 0.00125


def windows(directory):
    rows = list(csv.DictReader(open(f"{directory}/cylinders.csv")))
    by_time = {}
    for r in rows:
        if None in r.values() or "" in (r["x"], r["y"]):
            continue  # a line still being written
        by_time.setdefault(r["t"], {})[int(r["cylinder"])] = r
    sums = {}
    for t in sorted(by_time, key=float):
        c = by_time[t]
        if 1 not in c or 2 not in c:
            continue
        a, b = c[1], c[2]
        dx = float(b["x"]) - float(a["x"])
        dx -= PERIOD * round(dx / PERIOD)
        dy = float(b["y"]) - float(a["y"])
        distance = math.hypot(dx, dy)
        nx, ny = dx / distance, dy / distance
        values = [-(float(a["Fx_" + k]) * nx + float(a["Fy_" + k]) * ny) * 1e3 for k in KINDS]
        values += [(distance - 2 * RADIUS) / RADIUS, math.degrees(math.atan2(dx, dy))]
        window = math.floor(float(a["strain"]) * 2) / 2
        entry = sums.setdefault(window, [0] + [0.0] * len(values))
        entry[0] += 1
        for k, v in enumerate(values):
            entry[k + 1] += v
    return sums


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for directory in sys.argv[1:]:
        print(directory)
        print("gdot t window | hydro | magnetic | contact | film [mN/m] | gap / a | axis [deg]")
        for window, entry in sorted(windows(directory).items()):
            n = entry[0]
            m = [v / n for v in entry[1:]]
            print(f"[{window:.1f}, {window + 0.5:.1f}) | {m[0]:+.2f} | {m[1]:+.2f} | "
                  f"{m[2]:+.2f} | {m[3]:+.2f} | {m[4]:.4f} | {m[5]:.1f}")

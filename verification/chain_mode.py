#!/usr/bin/env python3
"""The chain's vertical translation: how fast the chain as a whole moves across the channel.

    python3 verification/chain_mode.py RUN_DIR [RUN_DIR ...]

Reads RUN_DIR/cylinders.csv (a `magchain run` or a study's case directory). The chain's
mean vertical velocity V(t) = (1/N) sum_k v_y,k has no steady part in a chain centred in a
Couette channel: the walls and the flow are antisymmetric about the centre line. For each
half-strain window the script prints the largest |V| over the wall speed U = gdot H / 2,
which shows a mode that grows (a straight line on a log scale) or stays at the noise level.
"""
import csv
import sys

# The Table 1 channel: height H = 25 mm (cases/table1_chain8.prm).
HEIGHT = 0.025
WINDOW = 0.5


def mean_vertical_velocity(directory):
    """(t, strain, V) per output row of cylinders.csv."""
    text = open(f"{directory}/cylinders.csv").read()
    lines = text.splitlines()
    if not text.endswith("\n"):
        lines = lines[:-1]  # a line still being written by a running case
    by_time = {}
    for r in csv.DictReader(lines):
        if None in r.values() or "" in (r["vy"], r["strain"]):
            continue
        by_time.setdefault(float(r["t"]), []).append(r)
    count = max((len(rows) for rows in by_time.values()), default=0)
    series = []
    for t in sorted(by_time):
        rows = by_time[t]
        if len(rows) < count:
            continue  # a time whose cylinders are not all written yet
        series.append((t, float(rows[0]["strain"]), sum(float(r["vy"]) for r in rows) / len(rows)))
    return series


def main(directories):
    for directory in directories:
        series = mean_vertical_velocity(directory)
        late = [(t, s) for t, s, _ in series if t > 0]
        if not late:
            print(f"{directory}: no rows")
            continue
        shear_rate = late[-1][1] / late[-1][0]
        wall_speed = shear_rate * HEIGHT / 2
        largest = {}
        for _, strain, v in series:
            k = int(strain / WINDOW)
            largest[k] = max(largest.get(k, 0.0), abs(v))
        print(f"{directory} (U = {wall_speed:.4g} m/s)")
        print("| gdot t | largest |V| / U |")
        print("|---|---|")
        for k in sorted(largest):
            print(f"| [{k * WINDOW:g}, {(k + 1) * WINDOW:g}) | {largest[k] / wall_speed:.2e} |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])

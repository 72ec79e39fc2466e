#!/usr/bin/env bash
# SPH throughput of magchain against a peer code, measured in one run on this machine:
#   verification/peers/compare_throughput.sh
# writes verification/results/throughput.csv and throughput.md. Needs python3-pysph
# (apt-get install python3-pysph); magchain's figure comes from ./magchain bench.
set -euo pipefail
cd "$(dirname "$0")/../.."
results=verification/results
mkdir -p "$results"
./magchain build
bench_json=$(mktemp)
./build/verification/magchain-bench --benchmark_filter=70k --benchmark_format=json > "$bench_json"
peer_serial=$(/usr/bin/python3 verification/peers/pysph_couette.py --steps 100 | tail -1)
peer_openmp=$(/usr/bin/python3 verification/peers/pysph_couette.py --steps 100 --openmp | tail -1)
/usr/bin/python3 - "$bench_json" "$peer_serial" "$peer_openmp" <<'PY'
import json, sys
bench = json.load(open(sys.argv[1]))
rows = []
for b in bench["benchmarks"]:
    # fluid_step/VARIANT_70k_paper_resolution/THREADS/...: the explicit step has no prefix
    variant = b["name"].split("/")[1].replace("70k_paper_resolution", "").rstrip("_")
    variant = (variant or "explicit").replace("_", " ")
    rows.append(("magchain, %s step (threads=%d)" % (variant, int(b["threads"])),
                 int(b["particles"]), b["particle_steps_per_s"]))
for line in sys.argv[2:]:
    code, particles, steps, wall, rate = line.split(",")
    rows.append((code, int(particles), float(rate)))
peer = max(r[2] for r in rows if r[0].startswith("pysph"))
with open("verification/results/throughput.csv", "w") as csv:
    csv.write("code,particles,particle_steps_per_s,ratio_to_best_pysph\n")
    for code, particles, rate in rows:
        csv.write("%s,%d,%.0f,%.2f\n" % (code, particles, rate, rate / peer))
with open("verification/results/throughput.md", "w") as md:
    md.write("# SPH throughput, one run on this machine\n\nProduced by "
             "`verification/peers/compare_throughput.sh`: magchain's full fluid step "
             "(Google Benchmark, `./magchain bench --benchmark_filter=70k`, the Table 1 "
             "channel at a/dp = 18.75) and PySPH's transport-velocity Couette example "
             "(python3-pysph, dx = 0.0024, 100 timed steps after a warm-up).\n\n"
             "| code | particles | particle-steps/s | ratio to best PySPH |\n|---|---|---|---|\n")
    for code, particles, rate in rows:
        md.write("| %s | %d | %.3g | %.1f |\n" % (code, particles, rate, rate / peer))
print(open("verification/results/throughput.md").read())
PY

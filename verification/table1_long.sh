#!/usr/bin/env bash
# The Table 1 chain at Mn = 0.16 run to gdot t = 8 without the steady-state stop, to see
# what sigma* does after the criterion of `verify table1` (three successive 0.5-strain
# windows within 2e-3) has fired:
#   verification/table1_long.sh [--tabulate] [--only LABEL,...]
# Each variant is `./magchain run cases/table1_chain8.prm` at a/dp = 6 with FE magnetics,
# the settings of its `verify table1 --quick` row and Rheology/steady tolerance = 1e-12
# (never met), on one thread, two at a time; outputs in build/verification/table1-long/.
# --tabulate only reads those outputs. Writes verification/results/table1-long.{csv,md}:
# sigma* window by window (`./magchain windows`), and per variant the value at which the
# criterion stopped the Table 1 row, the mean and spread of the windows from gdot t = 3
# to 8, and the mean of the last two strain units.
set -euo pipefail
cd "$(dirname "$0")/.."
tabulate_only=0
only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --tabulate) tabulate_only=1; shift ;;
    --only) only="$2"; shift 2 ;;
    *) echo "usage: $0 [--tabulate] [--only LABEL,...]" >&2; exit 2 ;;
  esac
done

common=(--set "Magnetics/solver=fe" --set "Magnetics/Mason number=0.16"
        --set "SPH/particles per radius=6" --set "Contact/implicit=false"
        --set "Rheology/steady tolerance=1e-12" --set "SPH/threads=1")
declare -A settings=(
  [fe_mn0.16_a6]='--set SPH/viscous\ step=explicit'
  [fe_mn0.16_a6_implicit]='--set SPH/viscous\ step=implicit'
  [fe_mn0.16_a6_cn_monolithic_explicit_shift]='--set SPH/viscous\ step=crank-nicolson --set SPH/body\ coupling=monolithic --set SPH/transport\ shift\ time=explicit'
)
labels=(fe_mn0.16_a6 fe_mn0.16_a6_implicit fe_mn0.16_a6_cn_monolithic_explicit_shift)
if [ -n "$only" ]; then IFS=, read -r -a labels <<< "$only"; fi
for label in "${labels[@]}"; do
  [ -n "${settings[$label]+x}" ] || { echo "$0: unknown label $label" >&2; exit 2; }
done

if [ "$tabulate_only" = 0 ]; then
  ./magchain build
  for label in "${labels[@]}"; do
    # at most two runs at a time, one per core
    while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n || true; done
    eval "extra=(${settings[$label]})"
    mkdir -p "build/verification/table1-long/$label"
    OMP_WAIT_POLICY=passive build/src/magchain run cases/table1_chain8.prm "${common[@]}" \
      "${extra[@]}" --set "Output/directory=build/verification/table1-long/$label" \
      > "build/verification/table1-long-$label.log" 2>&1 &
  done
  wait
fi
# a run that stopped early has no summary.json: say which, rather than tabulate a part
for label in "${labels[@]}"; do
  [ -f "build/verification/table1-long/$label/summary.json" ] ||
    { echo "$0: $label did not finish (build/verification/table1-long-$label.log)" >&2; exit 1; }
done

/usr/bin/python3 - "${labels[@]}" <<'PY'
import csv, io, os, statistics, subprocess, sys

labels = sys.argv[1:]
windows, tilts = {}, {}
for label in labels:
    out = subprocess.run(["build/src/magchain", "windows", "build/verification/table1-long/" + label,
                          "--viscosity", "1"], check=True, capture_output=True, text=True).stdout
    windows[label] = {float(r["strain_end"]): float(r["sigma_star"])
                      for r in csv.DictReader(io.StringIO(out))}
    # the chain's tilt (chain.csv, least-squares line), averaged over the same windows
    samples = [(float(r["strain"]), float(r["tilt_deg"]))
               for r in csv.DictReader(open("build/verification/table1-long/%s/chain.csv" % label))]
    tilts[label] = {}
    for end in windows[label]:
        inside = [t for s, t in samples if end - 0.5 <= s < end]
        if inside:
            tilts[label][end] = statistics.mean(inside)
stopped = {}  # the committed Table 1 rows of the same settings (criterion on)
key = {"explicit": "fe_mn0.16_a6", "implicit": "fe_mn0.16_a6_implicit",
       "crank-nicolson (monolithic + explicit shift)": "fe_mn0.16_a6_cn_monolithic_explicit_shift"}
for r in csv.DictReader(open("verification/results/table1.csv")):
    if (r["magnetics"] == "fe" and r["mason"] == "0.16" and r["a_over_dp"] == "6"
            and r["contact_step"] == "explicit" and r["viscous_step"] in key):
        stopped[key[r["viscous_step"]]] = (float(r["sigma_star"]), float(r["strain"]))

reference = 2.704
rows = []
for label in labels:
    w = windows[label]
    late = [s for e, s in w.items() if e > 3 + 1e-9]
    last = [s for e, s in w.items() if e > 6 + 1e-9]
    mean, spread = statistics.mean(late), statistics.pstdev(late)
    stop_sigma, stop_strain = stopped.get(label, (float("nan"), float("nan")))
    rows.append([label, "%.4g" % stop_strain, "%.5g" % stop_sigma,
                 "%.3g" % (100 * (stop_sigma / reference - 1)), "%.5g" % mean,
                 "%.3g" % (100 * (mean / reference - 1)), "%.2g" % (100 * spread / mean),
                 "%.5g" % statistics.mean(last), "%.4g" % tilts[label].get(4.0, float("nan")),
                 "%.4g" % tilts[label].get(8.0, float("nan")), "%.4g" % max(w), str(len(late))])
header = ["label", "criterion_strain", "criterion_sigma_star", "criterion_error_percent",
          "mean_sigma_star_3_to_8", "mean_error_percent", "window_spread_percent",
          "mean_sigma_star_6_to_8", "tilt_deg_3.5_to_4", "tilt_deg_7.5_to_8", "strain_reached",
          "windows_after_3"]
with open("verification/results/table1-long.csv", "w") as f:
    f.write(",".join(header) + "\n")
    for r in rows:
        f.write(",".join(r) + "\n")
ends = sorted(set().union(*[set(w) for w in windows.values()]))
with open("verification/results/table1-long.md", "w") as f:
    f.write("# Table 1 chain at Mn = 0.16 past the steady-state criterion\n\n")
    f.write("Produced by `verification/table1_long.sh`.\n\n")
    f.write("cases/table1_chain8.prm at a/dp = 6, FE magnetics, Mn = 0.16, explicit contact, "
            "run to gdot t = 8 with Rheology/steady tolerance = 1e-12 (the criterion never "
            "fires), one thread per run. Labels as in `verify table1 --quick`. criterion_*: "
            "the committed Table 1 row of the same settings, stopped by the criterion (three "
            "successive 0.5-strain windows within 2e-3). mean_*_3_to_8: the mean of the "
            "0.5-strain windows ending after gdot t = 3; window_spread_percent: their standard "
            "deviation over the mean; tilt_deg_A_to_B: the chain's tilt (chain.csv) averaged over "
            "that window. Reference: Kang et al. (2012), 2.704.\n\n")
    f.write("| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n")
    for r in rows:
        f.write("| " + " | ".join(r) + " |\n")
    f.write("\nsigma* window by window (`./magchain windows build/verification/table1-long/LABEL "
            "--viscosity 1`), and the chain's tilt in degrees over the same window:\n\n")
    f.write("| window end (gdot t) | " + " | ".join(labels) + " | " +
            " | ".join("tilt " + l for l in labels) + " |\n|" + "---|" * (2 * len(labels) + 1) + "\n")
    for e in ends:
        f.write("| %g | " % e + " | ".join(
            "%.5g" % windows[l][e] if e in windows[l] else "" for l in labels) + " | " + " | ".join(
            "%.2f" % tilts[l][e] if e in tilts[l] else "" for l in labels) + " |\n")
print(open("verification/results/table1-long.md").read())
PY

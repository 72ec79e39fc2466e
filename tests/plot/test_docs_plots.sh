#!/bin/sh
# ctest plot.docs: the plot kinds of the documentation figures (geometry, table1, newtonian,
# time-to-solution, free-chain, fields) draw a PNG from tiny inputs; bad input is one line, exit 2. The geometry figure's
# cylinder centres (read from the .prm in Python) equal those of the C++ scene, printed by
# `magchain forces`. Exit 77 (skipped) without Debian's matplotlib.
script="$1"
magchain="$2"
source_dir="$3"
python=/usr/bin/python3
"$python" -c "import importlib.util as u, sys; sys.exit(not (u.find_spec('matplotlib') and u.find_spec('numpy')))" \
  || { echo "matplotlib missing: skipped"; exit 77; }
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
png_ok() {
  [ -s "$1" ] || fail "$1 missing or empty"
  [ "$(head -c 4 "$1" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "$1 is not a PNG"
}

# geometry: a generated chain (gap in particle spacings) and explicit centres
cat > "$dir/chain.prm" <<'PRM'
subsection Domain
  set length = 10 mm   # a comment
end
subsection Particles
  set radius          = 1 mm
  set chain cylinders = 3
  set chain gap       = 2
end
subsection SPH
  set particles per radius = 10
end
PRM
cat > "$dir/pair.prm" <<'PRM'
subsection Particles
  set centers = 0.005, 0.010625; 0.005, 0.014375
end
subsection Flow
  set mode = steady
end
PRM
"$python" "$script" geometry "$dir/chain.prm" "$dir/pair.prm" -o "$dir/geometry.png" \
  || fail "geometry exit $?"
png_ok "$dir/geometry.png"
# chain of 3, radius 1 mm, gap 2 dp = 0.2 mm, centred at (L/2, H/2) = (5, 12.5) mm
centers="$(cd "$(dirname "$script")" && "$python" -c "
import magchain_plot as p
c, dp = p.scene_centers(p.read_prm('$dir/chain.prm'))
print(' '.join(f'{x*1e3:.6f},{y*1e3:.6f}' for x, y in c), f'{dp*1e3:.6f}')")"
[ "$centers" = "5.000000,10.300000 5.000000,12.500000 5.000000,14.700000 0.100000" ] \
  || fail "chain centres: $centers"

# the same centres as the C++ scene (magchain forces prints them), Table 1 and SAOS cases
if [ -x "$magchain" ]; then
  for case in table1_chain8 saos_chain9; do
    prm="$source_dir/cases/$case.prm"
    "$magchain" forces "$prm" --solver sph --set "SPH/particles per radius=4" \
      > "$dir/forces.csv" 2> /dev/null || fail "magchain forces $case"
    (cd "$(dirname "$script")" && "$python" -c "
import csv, sys, magchain_plot as p
c, _ = p.scene_centers(p.read_prm('$prm'))
rows = list(csv.DictReader(open('$dir/forces.csv')))
ok = len(rows) == len(c) and all(abs(float(r['x']) - x) < 1e-9 and abs(float(r['y']) - y) < 1e-9
                                 for r, (x, y) in zip(rows, c))
sys.exit(0 if ok else 1)") || fail "$case: geometry centres differ from the C++ scene"
  done
fi

# table1 and newtonian from tiny tables of the committed layouts
cat > "$dir/table1.csv" <<'CSV'
magnetics,viscous_step,contact_step,mason,a_over_dp,sigma_star,reference,error_percent,wall_time_s,quick,steady_reached,strain
fe,explicit,explicit,0.16,6,2.71,2.704,0.26,900,1,1,4.8
fe,explicit,explicit,0.16,9,2.68,2.704,-0.7,4000,0,1,5.5
fe,implicit,implicit,0.016,18.75,4.0,3.921,2.1,3000,0,0,1.6
sph,implicit,explicit,0.016,6,4.09,3.921,4.3,500,1,1,1.6
CSV
"$python" "$script" table1 "$dir/table1.csv" -o "$dir/table1.png" || fail "table1 exit $?"
png_ok "$dir/table1.png"
cat > "$dir/newtonian.csv" <<'CSV'
re,H_over_dp,viscous_step,G_rel_error,psi_error_deg,quick
0.5,25,explicit,-0.0006,-0.04,0
0.5,50,explicit,-0.0004,-0.01,0
5,25,implicit,-0.003,-0.9,0
CSV
"$python" "$script" newtonian "$dir/newtonian.csv" -o "$dir/newtonian.png" || fail "newtonian exit $?"
png_ok "$dir/newtonian.png"

# time-to-solution: quick rows (cost) and full rows (error against cost), one failed run
cat > "$dir/time.csv" <<'CSV'
variant,a_over_dp,particles,dt,steps_per_strain,wall_s_per_strain,sigma_star,error_percent,magnetic_share,strain,steps,wall_time_s,widest_gap_over_a,status,quick
implicit,6,7520,0.00016,7725,206,,,0.6,0.1,773,20.6,0.04,window,1
implicit,18.75,66588,5.3e-05,23654,2134,,,0.09,0.1,2366,213,0.05,window,1
projection-two-level,6,7520,0.0068,185,91,,,0.8,0.1,19,9.3,0.04,window,1
implicit,6,7520,0.00016,7725,101,2.7353,1.16,0.2,4.1,31711,415,0.05,steady,0
projection-two-level,18.75,66588,0.0022,577,400,,,0.1,3.8,2187,1500,0.3,stopped: unstable,0
CSV
"$python" "$script" time-to-solution "$dir/time.csv" -o "$dir/time.png" || fail "time-to-solution exit $?"
png_ok "$dir/time.png"

# free-chain: two contact ranges, a failed row each
cat > "$dir/free.csv" <<'CSV'
contact_range_over_a,mason,converged,sigma_star,pull_over_hold,tilt_deg,end_pair_deg,quick
0.05333,0.016,yes,4.032,0.011,4.1,4.9,0
0.05333,0.14,yes,2.857,0.78,30.2,34.6,0
0.05333,0.16,no,,1.03,33.0,37.5,0
0.02667,0.016,yes,4.0,0.01,4.0,4.8,0
0.02667,0.2,no,,1.02,38.0,42.0,0
CSV
"$python" "$script" free-chain "$dir/free.csv" -o "$dir/free.png" || fail "free-chain exit $?"
png_ok "$dir/free.png"

# fields: a 6 x 6 grid with one cylinder region
mkdir "$dir/fields"
"$python" -c "
print('x,y,region,surface_distance,fe_Hx,fe_Hy,fe_Hmag,sph_Hx,sph_Hy,sph_Hmag,dHx,dHy,dHmag,valid')
for j in range(6):
    for i in range(6):
        x, y = (i + 0.5) * 1e-3, (j + 0.5) * 1e-3
        region = 'cylinder 1' if 2 <= i <= 3 and 2 <= j <= 3 else 'fluid'
        print(f'{x},{y},{region},0,0.1,1.0,1.005,0.1,1.01,1.015,0,0.01,0.01,1')
" > "$dir/fields/fields_grid.csv"
"$python" "$script" fields "$dir/fields" -o "$dir/fields.png" || fail "fields exit $?"
png_ok "$dir/fields.png"

# bad input: one line on stderr, exit 2, no PNG
for args in "geometry $dir/none.prm" "table1 $dir/none.csv" "newtonian $dir/none.csv" \
            "fields $dir/none" "time-to-solution $dir/none.csv"; do
  "$python" $script $args -o "$dir/x.png" 2> "$dir/err"
  [ $? -eq 2 ] || fail "$args: exit code not 2"
  [ "$(wc -l < "$dir/err")" -eq 1 ] || fail "$args: not one line: $(cat "$dir/err")"
done
cut -d, -f1-4 "$dir/table1.csv" > "$dir/short.csv"
"$python" "$script" table1 "$dir/short.csv" -o "$dir/x.png" 2> "$dir/err"
[ $? -eq 2 ] || fail "table1 missing column: exit code not 2"
grep -q "has no column 'a_over_dp'" "$dir/err" || fail "table1 missing column: $(cat "$dir/err")"
printf 'subsection Domain\n  set length = 3 furlongs\nend\n' > "$dir/bad.prm"
"$python" "$script" geometry "$dir/bad.prm" -o "$dir/x.png" 2> "$dir/err"
[ $? -eq 2 ] || fail "bad unit: exit code not 2"
grep -q "Domain/length" "$dir/err" || fail "bad unit: message $(cat "$dir/err")"
[ ! -e "$dir/x.png" ] || fail "a PNG was written for bad input"
echo "plots ok"

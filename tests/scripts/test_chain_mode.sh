#!/bin/sh
# verification/chain_mode.py on a tiny cylinders.csv: two cylinders at gdot = 0.8 1/s in the
# 25 mm channel (U = 0.01 m/s). Over gdot t in [0, 0.5) they turn about their midpoint
# (v_y = +-2 mm/s, no mean); over [0.5, 1) they also move up together at 4 mm/s.
set -eu
script="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
{
  echo "t,strain,cylinder,vy"
  for t in 0.125 0.25 0.5; do
    s=$(awk "BEGIN{print $t * 0.8}")
    echo "$t,$s,1,0.002"
    echo "$t,$s,2,-0.002"
  done
  for t in 0.75 1.0; do
    s=$(awk "BEGIN{print $t * 0.8}")
    echo "$t,$s,1,0.006"
    echo "$t,$s,2,0.002"
  done
} > "$dir/cylinders.csv"
out=$(/usr/bin/python3 "$script" "$dir")
echo "$out"
echo "$out" | grep -q "U = 0.01 m/s" || { echo "wrong wall speed"; exit 1; }
echo "$out" | grep -q "^| \[0, 0.5) | 0.00e+00 |$" || { echo "a turning pair has no mean"; exit 1; }
echo "$out" | grep -q "^| \[0.5, 1) | 4.00e-01 |$" || { echo "wrong mean velocity"; exit 1; }

#!/bin/bash
# Paired rounds of `cellrast bench --frames F` with two builds, taking turns to go
# first; prints the median of the rounds' B/A ratios of the render time.
# usage: scripts/paired.sh A B MESH SIZE [ROUNDS=10] [FRAMES=150] [wall|cpu]
set -eu
A=$1; B=$2; MESH=$3; SIZE=$4; R=${5:-10}; F=${6:-150}; CLOCK=${7:-wall}
SCENE="$(dirname "$0")/../examples/vs-euc.toml"
# The render line's first number (wall: the line without "CPU"); both the
# old and the aligned report formats.
pat='/^  render / && !/CPU/'; [ "$CLOCK" = cpu ] && pat='/CPU time/'
run() { "$1" bench --scene "$SCENE" --mesh "$MESH" --size "$SIZE" --blit half --force depth --frames "$F" 2>&1 |
  awk "$pat"'{for (i = 1; i <= NF; i++) if ($i ~ /^[0-9.]+$/) {print $i; exit}}'; }
ratios=()
for i in $(seq "$R"); do
  if (( i % 2 )); then a=$(run "$A"); b=$(run "$B"); else b=$(run "$B"); a=$(run "$A"); fi
  ratios+=("$(python3 -c "print($b/$a)")")
done
python3 -c "
import statistics as s
r = [float(x) for x in '${ratios[*]}'.split()]
print(f'$MESH $SIZE ($CLOCK): B/A median {s.median(r):.4f} (min {min(r):.3f}, max {max(r):.3f}, {len(r)} rounds)')"

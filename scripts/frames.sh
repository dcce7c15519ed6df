#!/bin/bash
# One digest per configuration of the JSON frames (18 configurations), to show a
# change leaves every frame the same. With --counters the counters and stats are
# compared too. usage: scripts/frames.sh BIN [--counters] > before.txt; diff before.txt after.txt
set -eu
BIN=$(realpath "$1"); KEEP=${2:-}
cd "$(dirname "$0")/.."
run() {
  "$BIN" render "$@" --format json 2>/dev/null | python3 -c "
import json, sys
for line in sys.stdin:
    d = json.loads(line)
    if '$KEEP' != '--counters':
        d.pop('counters', None); d.pop('stats', None)
    print(json.dumps(d, sort_keys=True))" | md5sum | cut -c1-12
}
S=examples/vs-euc.toml
for m in sphere:200x100 torus:256x128 cube; do for s in 160x48 640x240; do
  echo "$m $s $(run --scene $S --mesh $m --size $s --blit half --frames 3)"; done; done
for sc in two-objects close-cube; do for s in 100x30 160x48; do
  echo "$sc $s $(run --scene examples/$sc.toml --size $s --blit half --frames 2)"; done; done
echo "sphere gouraud $(run --scene $S --mesh sphere:200x100 --size 160x48 --shading gouraud --blit half)"
echo "sphere flat $(run --scene $S --mesh sphere:200x100 --size 160x48 --shading flat --blit half)"
echo "torus ramp $(run --scene $S --mesh torus:256x128 --size 160x48 --blit ramp --frames 2)"
echo "torus braille $(run --scene $S --mesh torus:256x128 --size 160x48 --blit braille)"
echo "sphere terms $(run --scene $S --mesh sphere:200x100 --size 320x96 --terms ambient,diffuse --blit half --rotate 0.3,0.2,0.1)"
echo "cube default $(run --size 80x24 --frames 3)"
echo "torus rotate $(run --scene $S --mesh torus:64x32 --size 200x60 --blit half --rotate 1.1,0.4,0.2)"
echo "sphere aa $(run --scene $S --mesh sphere:50x25 --size 100x30 --aa 2 --blit half)"

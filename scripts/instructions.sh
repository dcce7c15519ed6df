#!/bin/bash
# Instructions per frame of Renderer::render (callgrind), as PERFORMANCE.md counts them.
# usage: scripts/instructions.sh BIN MESH SIZE   e.g. target/release/cellrast sphere:200x100 160x48
set -eu
BIN=$1; MESH=$2; SIZE=$3
OUT=$(mktemp)
valgrind --tool=callgrind --callgrind-out-file="$OUT" --toggle-collect='*Renderer*render*' \
  "$BIN" bench --scene "$(dirname "$0")/../examples/vs-euc.toml" --mesh "$MESH" --size "$SIZE" \
  --blit half --force depth --frames 3 >/dev/null 2>&1
# 10 warm-up frames and 3 timed; builds that also time CPU render the 3 again.
FRAMES=13
"$BIN" bench --mesh cube --size 8x4 --frames 1 2>/dev/null | grep -q "CPU time" && FRAMES=16
TOTAL=$(callgrind_annotate "$OUT" 2>/dev/null | grep -m1 'PROGRAM TOTALS' | awk '{gsub(",","",$1); print $1}')
rm -f "$OUT"
python3 -c "print(f'$MESH $SIZE: {$TOTAL/$FRAMES/1e6:.3f} M instructions per frame')"

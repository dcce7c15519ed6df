#!/bin/bash
# Where a frame's instructions go, block by block: callgrind with per-instruction
# counts over Renderer::render, each function's instructions grouped by how often
# they ran per frame. A group is one stretch of straight-line code (per four
# triangles, per span, per sample...), so "39863 x 76" reads as: 76 instructions
# that ran 39,863 times a frame. With a fifth argument, the instructions of the
# groups that ran that often, disassembled, for reading against the source.
# usage: scripts/blocks.sh BIN MESH SIZE [TOP] [COUNT]
#   e.g. scripts/blocks.sh target/release/cellrast torus:256x128 640x240 6
#        scripts/blocks.sh target/release/cellrast torus:256x128 640x240 6 20027
set -eu
BIN=$1; MESH=$2; SIZE=$3; TOP=${4:-8}; COUNT=${5:-}
OUT=$(mktemp); DIS=$(mktemp)
trap 'rm -f "$OUT" "$DIS"' EXIT
valgrind --tool=callgrind --dump-instr=yes --callgrind-out-file="$OUT" --toggle-collect='*Renderer*render*' \
  "$BIN" bench --scene "$(dirname "$0")/../examples/vs-euc.toml" --mesh "$MESH" --size "$SIZE" \
  --blit half --force depth --frames 3 >/dev/null 2>&1
# As scripts/instructions.sh: 13 frames, or 16 where the build also times CPU.
FRAMES=13
"$BIN" bench --mesh cube --size 8x4 --frames 1 2>/dev/null | grep -q "CPU time" && FRAMES=16
objdump -d --no-show-raw-insn -M intel "$BIN" > "$DIS"
python3 - "$OUT" "$DIS" "$BIN" "$FRAMES" "$TOP" "$COUNT" <<'EOF'
import bisect, collections, os, re, sys
out, dis, binary, frames, top, count = sys.argv[1:7]
frames, top = float(frames), int(top)
binary = os.path.realpath(binary)
# Per-instruction counts of the binary's own code (other objects, such as
# libc, have addresses of their own and are left out).
objs, ob, counts, addr, in_call = {}, None, collections.Counter(), 0, False
for line in open(out):
    m = re.match(r'^c?ob=\((\d+)\)(?: (.*))?', line)
    if m:
        if m.group(2):
            objs[m.group(1)] = os.path.realpath(m.group(2).strip())
        if line.startswith('ob='):
            ob = objs[m.group(1)]
        continue
    if line.startswith('calls='):
        in_call = True
        continue
    m = re.match(r'^(0x[0-9a-f]+|[+-]\d+|\*)\s+\S+\s+(\d+)', line)
    if not m:
        continue
    a = m.group(1)
    addr = int(a, 16) if a.startswith('0x') else addr if a == '*' else addr + int(a)
    if in_call:  # the cost of a call is its callee's, not this instruction's
        in_call = False
        continue
    if ob == binary:
        counts[addr] += int(m.group(2))
syms, text = [], {}
for line in open(dis):
    m = re.match(r'([0-9a-f]+) <(.*)>:', line)
    if m:
        syms.append((int(m.group(1), 16), m.group(2)))
        continue
    m = re.match(r'\s*([0-9a-f]+):\s+(.*)', line)
    if m:
        text[int(m.group(1), 16)] = m.group(2).split('#')[0].strip()
syms.sort()
starts = [s[0] for s in syms]
def demangle(s):
    # Rust's legacy mangling: _ZN, then length-prefixed parts, a hash, E.
    if not s.startswith('_ZN'):
        return s
    parts, i = [], 3
    while i < len(s) and s[i].isdigit():
        j = i
        while s[j].isdigit():
            j += 1
        n = int(s[i:j])
        parts.append(s[j:j + n])
        i = j + n
    parts = [p for p in parts if not re.fullmatch(r'h[0-9a-f]{16}', p)]
    for a, b in (('$LT$', '<'), ('$GT$', '>'), ('$u20$', ' '), ('$u7b$', '{'), ('$u7d$', '}'),
                 ('$u27$', "'"), ('$C$', ','), ('$BP$', '*'), ('$RF$', '&'), ('..', '::')):
        parts = [p.replace(a, b) for p in parts]
    parts = [p[1:] if p.startswith('_<') else p for p in parts]
    return '::'.join(parts[-2:])
def name(a):
    return demangle(syms[bisect.bisect_right(starts, a) - 1][1])
groups = collections.defaultdict(collections.Counter)
total = collections.Counter()
for a, c in counts.items():
    groups[name(a)][round(c / frames)] += 1
    total[name(a)] += c / frames
print(f"{sum(total.values()) / 1e6:.3f} M instructions per frame in the binary's code")
for f, t in total.most_common(top):
    print(f"{t / 1e3:9.1f}k  {f}")
    best = sorted(((n * k, k, n) for k, n in groups[f].items()), reverse=True)[:6]
    print('           ' + ', '.join(f"{k} x {n}" for _, k, n in best if k))
if count:
    print(f"\ninstructions that ran {count} times a frame:")
    for a in sorted(counts):
        if round(counts[a] / frames) == int(count):
            print(f"  {a:x}  {name(a)[-30:]:30s}  {text.get(a, '?')}")
EOF

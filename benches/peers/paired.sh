#!/usr/bin/env bash
# Paired runs against another commit: builds REV in a git worktree with its
# own target directory (kept under target/paired/ so a second run reuses
# it), then alternates the two binaries A B A B over the same commands and
# prints, per command, the median of the pair ratios (this tree / REV) with
# their min and max, the wall medians, and whether both wrote the same
# bytes (or, for PNGs, the same pixels). On a noisy machine a one-off
# timing hides 20 %; a pair run back to back sees the same noise, so the
# ratio of a pair is steadier.
#
#   bash benches/peers/paired.sh REV [PAIRS] [-- blobtree ARGS...]
#
# Without commands after `--` it times the plain blend: `render
# data/scenes/blobs_N1000.ron --size 1280x960` and `mesh
# data/scenes/blobs_N1000.ron --resolution 256`. Each command's ARGS are
# one string, for example
#   bash benches/peers/paired.sh HEAD~1 7 -- "render data/scenes/shapes.ron --size 800x450"
# The script names the output files: .png for render, .glb for mesh, or
# the extension of an `-o NAME.EXT` in the command. 2 threads.
set -euo pipefail
if [ $# -lt 1 ]; then
    sed -n '2,18p' "$0"
    exit 2
fi
rev=$1
shift
pairs=7
if [ $# -gt 0 ] && [ "$1" != "--" ]; then
    pairs=$1
    shift
fi
[ "${1:-}" = "--" ] && shift
cmds=("$@")
if [ ${#cmds[@]} -eq 0 ]; then
    cmds=("render data/scenes/blobs_N1000.ron --size 1280x960"
          "mesh data/scenes/blobs_N1000.ron --resolution 256")
fi
cd "$(dirname "$0")/../.."
root=$(pwd)
sha=$(git rev-parse --verify "$rev^{commit}")
base="$root/target/paired/$sha"
if [ ! -d "$base/src" ]; then
    rm -rf "$base/src"
    git worktree add --detach "$base/src" "$sha" >/dev/null
fi
echo "building $rev ($sha) and this tree" >&2
(cd "$base/src" && CARGO_TARGET_DIR="$base/target" cargo build --release -q -p blobtree-cli)
cargo build --release -q -p blobtree-cli
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$pairs" "$out" "$root/target/release/blobtree" "$base/target/release/blobtree" "$rev" "${cmds[@]}" <<'PY'
import hashlib, os, shlex, statistics, subprocess, sys, time, zlib
pairs, out, new, old, rev = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5]
cmds = sys.argv[6:]
os.environ["RAYON_NUM_THREADS"] = "2"

def run(binary, args, dest):
    t = time.perf_counter()
    subprocess.run([binary] + args + ["-o", dest], check=True, capture_output=True)
    return time.perf_counter() - t

def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()

def pixels(path):
    """A PNG's header and inflated image data: equal for the same pixels
    whatever the compression."""
    with open(path, "rb") as f:
        d = f.read()
    i, head, idat = 8, b"", b""
    while i + 8 <= len(d):
        n = int.from_bytes(d[i:i + 4], "big")
        kind = d[i + 4:i + 8]
        if kind == b"IHDR":
            head = d[i + 8:i + 8 + n]
        elif kind == b"IDAT":
            idat += d[i + 8:i + 8 + n]
        i += 12 + n
    return head + zlib.decompress(idat)

for cmd in cmds:
    args = shlex.split(cmd)
    ext = ".png" if args[0] == "render" else ".glb"
    if "-o" in args:
        # `-o NAME.EXT` in the command picks the format; the script still
        # names the files.
        k = args.index("-o")
        ext = os.path.splitext(args[k + 1])[1] or ext
        del args[k:k + 2]
    if args[0] == "render" and "--threads" not in args:
        args += ["--threads", "2"]
    a_out, b_out = f"{out}/new{ext}", f"{out}/old{ext}"
    # One untimed run each: page cache, and a failure shows at once.
    run(new, args, a_out)
    run(old, args, b_out)
    ratios, ta, tb = [], [], []
    for _ in range(pairs):
        a = run(new, args, a_out)
        b = run(old, args, b_out)
        ta.append(a)
        tb.append(b)
        ratios.append(a / b)
    if digest(a_out) == digest(b_out):
        same = "same bytes"
    elif ext == ".png" and pixels(a_out) == pixels(b_out):
        same = "same pixels, other bytes"
    else:
        same = "DIFFERENT bytes"
    print(f"{cmd}: this/{rev} median {statistics.median(ratios):.3f} "
          f"(min {min(ratios):.3f}, max {max(ratios):.3f}, {pairs} pairs); "
          f"wall {statistics.median(ta):.3f} s vs {statistics.median(tb):.3f} s; {same}")
PY

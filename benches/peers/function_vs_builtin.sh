#!/usr/bin/env bash
# A function leaf against the built-in leaf that it writes out, in one
# run, 2 threads, whole process: data/scenes/function_pairs/ holds a
# sphere, a torus and a sum of 12 blobs, each as the built-in leaf (or
# blend) and as a function (tools/function_pairs.py). Per pair: the
# render at 1280x960 and the mesh at 256, median of REPS runs, the ratio
# function / built-in, and `blobtree check` of the function's mesh
# against the built-in scene's traced surface (the same surface: RMS in
# cells of the 256 grid).
#
#   bash benches/peers/function_vs_builtin.sh [REPS]
set -euo pipefail
reps=${1:-5}
cd "$(dirname "$0")/../.."
cargo build --release -q -p blobtree-cli
out=$(mktemp -d)
python3 - "$reps" "$out" <<'PY'
import re, statistics, subprocess, sys, time
reps, out = int(sys.argv[1]), sys.argv[2]
bt = "target/release/blobtree"
env = {"RAYON_NUM_THREADS": "2", "PATH": "/usr/bin:/bin"}

def timed(args):
    t = time.perf_counter()
    subprocess.run([bt] + args, check=True, capture_output=True, env=env)
    return time.perf_counter() - t

print(f"{'pair':8} {'render builtin':>15} {'function':>9} {'ratio':>6} {'mesh builtin':>13} {'function':>9} {'ratio':>6}  check RMS / max (cells)")
for pair in ["sphere", "torus", "blobs"]:
    times = {}
    for kind in ["builtin", "function"]:
        scene = f"data/scenes/function_pairs/{pair}_{kind}.ron"
        render, mesh = [], []
        for _ in range(reps):
            render.append(timed(["render", scene, "--size", "1280x960", "--threads", "2",
                                 "-o", f"{out}/{kind}.png"]))
            mesh.append(timed(["mesh", scene, "--resolution", "256", "-o", f"{out}/{kind}.glb"]))
        times[kind] = (statistics.median(render), statistics.median(mesh))
    r = subprocess.run([bt, "check", f"data/scenes/function_pairs/{pair}_builtin.ron", f"{out}/function.glb"],
                       capture_output=True, text=True, env=env)
    log = r.stdout + r.stderr
    m = re.search(r"RMS ([\d.e-]+), max ([\d.e-]+) cells", log)
    dev = f"{m.group(1)} / {m.group(2)}" if m else log.strip().splitlines()[-1]
    (rb, mb), (rf, mf) = times["builtin"], times["function"]
    print(f"{pair:8} {rb:14.3f}s {rf:8.3f}s {rf / rb:6.2f} {mb:12.3f}s {mf:8.3f}s {mf / mb:6.2f}  {dev}")
PY
rm -rf "$out"

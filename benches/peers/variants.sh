#!/usr/bin/env bash
# Every tree fast: whole-process wall times of `blobtree render` and
# `blobtree mesh` on the tree variants of blobs_N1000 (data/scenes/variants,
# written by tools/variants.py), the cylinder-component .pov beside
# POV-Ray 3.7, and the gallery scenes, each as a ratio against the plain
# blend measured in the same run. 2 threads; medians of REPS runs.
#
#   bash benches/peers/variants.sh [REPS] [--no-mesh] [--no-povray]
#
# Needs: apt-get install -y povray (skipped with --no-povray).
set -euo pipefail
reps=${1:-3}
shift || true
mesh=1
pov=1
for a in "$@"; do
  case $a in
    --no-mesh) mesh=0 ;;
    --no-povray) pov=0 ;;
  esac
done
cd "$(dirname "$0")/../.."
cargo build --release -q -p blobtree-cli
out=$(mktemp -d)
python3 - "$reps" "$out" "$mesh" "$pov" <<'PY'
import glob, os, re, statistics, subprocess, sys, time
reps, out, do_mesh, do_pov = int(sys.argv[1]), sys.argv[2], sys.argv[3] == "1", sys.argv[4] == "1"
os.environ["RAYON_NUM_THREADS"] = "2"
B = "target/release/blobtree"

def wall(args):
    ts = []
    for _ in range(reps):
        t = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)

def render(scene, size, samples=1):
    return wall([B, "render", scene, "--size", size, "--samples", str(samples), "--threads", "2",
                 "-o", f"{out}/r.png"])

def mesh(scene):
    return wall([B, "mesh", scene, "--resolution", "256", "-o", f"{out}/m.glb"])

plain = "data/scenes/blobs_N1000.ron"
base_r = render(plain, "1280x960")
base_m = mesh(plain) if do_mesh else None
print(f"plain blend: render 1280x960 {base_r:.3f} s" + (f", mesh 256 {base_m:.3f} s" if do_mesh else ""))
print("| variant | render 1280x960 | ratio (target <= 3) | mesh 256 | ratio (target <= 1.5) |")
print("|---|---|---|---|---|")
for v in sorted(glob.glob("data/scenes/variants/*.ron")):
    name = os.path.basename(v)[:-4]
    r = render(v, "1280x960")
    row = f"| {name} | {r:.3f} s | {r / base_r:.2f} |"
    if do_mesh:
        m = mesh(v)
        row += f" {m:.3f} s | {m / base_m:.2f} |"
    else:
        row += " - | - |"
    print(row)

cw = render("data/scenes/csg_warps.ron", "800x450", 4)
print(f"csg_warps.ron 800x450 4 samples: {cw:.3f} s, ratio to plain 1280x960 {cw / base_r:.2f} (target <= 3)")
for s in sorted(glob.glob("data/scenes/*.ron")):
    name = os.path.basename(s)
    r = render(s, "800x450")
    target = 5 if name == "fractals.ron" else 2
    print(f"{name} 800x450 1 sample: {r:.3f} s, ratio to plain 1280x960 {r / base_r:.2f} (target <= {target})")

if do_pov:
    for name in ("blobs_N1000", "blobs_N1000_cylinders"):
        povs = []
        for _ in range(reps):
            p = subprocess.run(["povray", f"+Idata/pov/{name}.pov", f"+O{out}/pov.png", "+W1280", "+H960",
                                "-A", "-D", "+FN", "File_Gamma=1.0", "+WT2"], capture_output=True, text=True)
            log = p.stdout + p.stderr
            parse = float(re.search(r"Parse Time:.*\(([\d.]+) seconds\)", log).group(1))
            trace = float(re.search(r"Trace Time:.*\(([\d.]+) seconds\)", log).group(1))
            povs.append(parse + trace)
        pv = statistics.median(povs)
        ours = wall([B, "render", f"data/pov/{name}.pov", "--linear", "--size", "1280x960", "--threads", "2",
                     "-o", f"{out}/ours.png"])
        print(f"{name}.pov 1280x960: POV-Ray parse+trace {pv:.3f} s, blobtree {ours:.3f} s, ratio {ours / pv:.2f} (target <= 0.5)")
PY
rm -rf "$out"

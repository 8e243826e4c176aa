#!/usr/bin/env bash
# The function leaf against its peers, in one run, 2 threads, whole
# process: data/pov/iso.pov (a gyroid shell in a ball, POV-Ray's
# isosurface) rendered at 1280x960 by POV-Ray 3.7 (its own parse + trace
# seconds) and by blobtree, then meshed over its container [-2, 2]³ at 256
# by blobtree and by fidget's octree mesher at depth 8 (built from
# benches/peers/fidget-iso in /tmp/fidget-iso; needs crates.io once).
#
#   bash benches/peers/function_vs_peers.sh [REPS]
#
# Needs: apt-get install -y povray; cargo (rustc >= 1.95 for fidget 0.5).
set -euo pipefail
reps=${1:-3}
cd "$(dirname "$0")/../.."
cargo build --release -q -p blobtree-cli
mkdir -p /tmp/fidget-iso
cp -r benches/peers/fidget-iso/Cargo.toml benches/peers/fidget-iso/src /tmp/fidget-iso/
(cd /tmp/fidget-iso && cargo build --release -q)
out=$(mktemp -d)
python3 - "$reps" "$out" <<'PY'
import re, statistics, subprocess, sys, time
reps, out = int(sys.argv[1]), sys.argv[2]
pov, ours, mesh, fid = [], [], [], []
for _ in range(reps):
    r = subprocess.run(["povray", "+Idata/pov/iso.pov", f"+O{out}/pov.png", "+W1280", "+H960",
                        "-A", "-D", "+FN", "File_Gamma=1.0", "+WT2"], capture_output=True, text=True)
    log = r.stdout + r.stderr
    parse = float(re.search(r"Parse Time:.*\(([\d.]+) seconds\)", log).group(1))
    trace = float(re.search(r"Trace Time:.*\(([\d.]+) seconds\)", log).group(1))
    pov.append(parse + trace)
    t = time.perf_counter()
    subprocess.run(["target/release/blobtree", "render", "data/pov/iso.pov", "--linear",
                    "--size", "1280x960", "--threads", "2", "-o", f"{out}/ours.png"], check=True, capture_output=True)
    ours.append(time.perf_counter() - t)
    t = time.perf_counter()
    subprocess.run(["target/release/blobtree", "mesh", "data/pov/iso.pov", "--bounds=-2,-2,-2,2,2,2",
                    "--resolution", "256", "-o", f"{out}/ours.glb"], check=True, capture_output=True,
                   env={"RAYON_NUM_THREADS": "2", "PATH": "/usr/bin:/bin"})
    mesh.append(time.perf_counter() - t)
    t = time.perf_counter()
    subprocess.run(["/tmp/fidget-iso/target/release/fidget-iso", "8", "2", "1"], check=True,
                   capture_output=True, env={"RAYON_NUM_THREADS": "2"})
    fid.append(time.perf_counter() - t)
m = statistics.median
print(f"iso.pov render 1280x960: POV-Ray parse+trace {m(pov):.3f} s, blobtree {m(ours):.3f} s, ratio {m(ours) / m(pov):.2f}")
print(f"iso mesh [-2,2]^3 at 256: fidget depth 8 {m(fid):.3f} s, blobtree {m(mesh):.3f} s, ratio {m(mesh) / m(fid):.3f}")
PY
rm -rf "$out"

#!/usr/bin/env bash
# blobtree mesh (whole process, glb written) beside numpy sampling +
# scikit-image marching cubes (the peer harness's mc_peers.py), on
# blobs_N100 and blobs_N1000 at 256 samples per axis, in one run.
# With FIDGET=path/to/fidget-peer (built by PEERS_DIR/bench_fidget.sh), fidget
# at depth 8 on 2 threads runs in the same script (FIDGET_REPS, default 1).
#
#   bash benches/peers/mesh_vs_peers.sh PATH/TO/peers [REPS]
#
# Needs: pip install numpy scikit-image pymcubes trimesh
set -euo pipefail
peers=${1:?usage: mesh_vs_peers.sh PEERS_DIR [REPS]}
reps=${2:-3}
cd "$(dirname "$0")/../.."
cargo build --release -q -p blobtree-cli
tmp=$(mktemp -d)
cp -r "$peers"/. "$tmp"/
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python3 "$tmp/mc_peers.py" --reps "$reps" --sizes 100,1000 --res 256 --no-brute | grep -E "^\| blobs"
for n in 100 1000; do
  for _ in $(seq "$reps"); do
    /usr/bin/time -f "blobtree mesh blobs_N$n 256: %e s wall, %M KB peak" \
      target/release/blobtree mesh "data/scenes/blobs_N$n.ron" --resolution 256 -o "$tmp/out.glb" >/dev/null
  done
done
if [ -n "${FIDGET:-}" ]; then
  for n in 100 1000; do
    RAYON_NUM_THREADS=2 "$FIDGET" "$tmp/scenes/blobs_N$n.json" 8 2 "${FIDGET_REPS:-1}" jit |
      python3 -c 'import json,sys; r=json.loads(sys.stdin.read()); print("fidget depth 8, 2 threads, %s: %.3f s median, %d triangles" % (r["scene"], r["mesh_total_s_median"], r["triangles"]))'
  done
fi
rm -rf "$tmp"

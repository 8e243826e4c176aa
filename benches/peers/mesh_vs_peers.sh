#!/usr/bin/env bash
# blobtree mesh (whole process, glb written) beside numpy sampling +
# scikit-image marching cubes (the peer harness's mc_peers.py), on
# blobs_N100 and blobs_N1000 at 256 samples per axis, in one run.
# fidget runs separately: REPS=1 DEPTHS=8 bash PEERS_DIR/bench_fidget.sh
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
rm -rf "$tmp"

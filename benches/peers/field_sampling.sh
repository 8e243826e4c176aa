#!/usr/bin/env bash
# Times blobtree's pruned grid evaluation and the numpy per-sphere sampler
# ("sample splat s" of the peer harness's mc_peers.py) in one run, on
# blobs_N1000 at 128 samples per axis, both on one thread.
#
#   bash benches/peers/field_sampling.sh PATH/TO/peers
#
# Needs: pip install numpy scikit-image pymcubes trimesh (for mc_peers.py).
set -euo pipefail
peers=${1:?usage: field_sampling.sh PEERS_DIR}
cd "$(dirname "$0")/../.."
export RAYON_NUM_THREADS=1 OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
cargo bench --bench field_eval -- pruned_grid brute_force
tmp=$(mktemp -d)
cp -r "$peers"/. "$tmp"/
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE python3 "$tmp/mc_peers.py" --reps 5 --sizes 1000 --res 128 --no-brute | grep -E "sampled|blobs_N1000"
rm -rf "$tmp"

#!/usr/bin/env bash
# Peak RSS of rendering the instanced forest (4000 instances of 60 plants,
# shared through transforms, found by a two-level BVH) against the same
# primitives with every transform baked in (nothing shared), and the
# render times, at 640x360 on 2 threads.
#
#   bash benches/peers/forest_memory.sh
#
# Needs: /usr/bin/time (Debian package `time`).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q -p blobtree-cli
out=$(mktemp -d)
for name in forest forest-flat; do
  /usr/bin/time -v target/release/blobtree render "builtin:$name" --size 640x360 --threads 2 \
    -o "$out/$name.png" 2> "$out/$name.time" > "$out/$name.log"
  rss=$(grep "Maximum resident" "$out/$name.time" | awk '{print $NF}')
  echo "$name: $(cat "$out/$name.log" | sed 's/.* in //') render, peak RSS $((rss / 1024)) MiB"
  echo "$rss" > "$out/$name.rss"
done
cmp -s "$out/forest.png" "$out/forest-flat.png" && echo "images: identical bytes" || echo "images: DIFFER"
python3 -c "import sys; a, b = (int(open(f).read()) for f in sys.argv[1:]); print(f'instanced / flattened peak RSS = {a / b:.4f} (1/{b / a:.1f})')" "$out/forest.rss" "$out/forest-flat.rss"
rm -rf "$out"

#!/usr/bin/env python3
"""Writes a scene of N random point primitives at the density of
blobs_N1000 (the issue-14 scale check): `tools/big_scene.py 1000000 > b1m.ron`."""
import random
import sys

n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000000
r = random.Random(int(sys.argv[2]) if len(sys.argv) > 2 else 7)
side = 14 * (n / 1000) ** (1 / 3) / 2
w = sys.stdout.write
w("(camera: (position: (%g, %g, %g), look_at: (0, 0, 0), up: (0, 1, 0), fov: 50.0),\n"
  % (side * 1.1, side * 0.9, -side * 2.0))
w(" lights: [Point(position: (%g, %g, %g), color: (1, 1, 1))],\n"
  % (-side * 1.5, side * 3, -side * 1.2))
w(" iso: 0.5,\n tree: Blend(children: [\n")
for _ in range(n):
    w("  Primitive(skeleton: Point(center: (%.5f, %.5f, %.5f)), potential: Quartic, radius: %.4f, strength: %.4f),\n"
      % (r.uniform(-side, side), r.uniform(-side, side), r.uniform(-side, side),
         r.uniform(1, 1.3), r.uniform(0.8, 1.4)))
w(" ]),\n)\n")

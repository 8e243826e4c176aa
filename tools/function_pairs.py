#!/usr/bin/env python3
"""Write data/scenes/function_pairs/: a sphere, a torus and a sum of 12
blobs, each twice, as the built-in leaf (or blend) and as a function leaf
that writes out the same formula. Same camera, light, material and mesh
grid per pair. benches/peers/function_vs_builtin.sh times each function
against its built-in, and tests/function_pairs.rs checks that both give
the same surface.

    python3 tools/function_pairs.py
"""
import os
import random

OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                   "data", "scenes", "function_pairs")

HEAD = """// {title}: {which}. Written by tools/function_pairs.py.
(
    camera: (position: (0.0, 2.5, 6.5), look_at: (0.0, 0.0, 0.0), fov: 45.0),
    lights: [Point(position: (-4.0, 8.0, 6.0))],
    materials: {{"default": (color: (0.85, 0.6, 0.4), specular: 0.3, shininess: 30.0)}},
    iso: 0.5,
    mesh: (bounds: (min: {lo}, max: {hi}), resolution: 128),
    tree: {tree},
)
"""


def v(p):
    return "(" + ", ".join(repr(round(c, 6)) for c in p) + ")"


def write(name, title, which, lo, hi, tree):
    with open(os.path.join(OUT, f"{name}.ron"), "w") as f:
        f.write(HEAD.format(title=title, which=which, lo=v(lo), hi=v(hi), tree=tree))


def main():
    os.makedirs(OUT, exist_ok=True)
    box = ((-1.9, -1.9, -1.9), (1.9, 1.9, 1.9))
    write("sphere_builtin", "A sphere", "the built-in leaf", *box,
          "Shape(shape: Sphere(center: (0.0, 0.0, 0.0), radius: 1.5))")
    write("sphere_function", "A sphere", "a function leaf", *box,
          'Shape(shape: Function(expr: "sqrt(x*x + y*y + z*z) - r", params: {"r": 1.5}, '
          "clip: (min: (-1.6, -1.6, -1.6), max: (1.6, 1.6, 1.6))))")
    tbox = ((-2.0, -0.7, -2.0), (2.0, 0.7, 2.0))
    write("torus_builtin", "A torus", "the built-in leaf", *tbox,
          "Shape(shape: Torus(major: 1.3, minor: 0.5))")
    write("torus_function", "A torus", "a function leaf", *tbox,
          'Shape(shape: Function(expr: "sqrt((hypot(x, z) - R)^2 + y^2) - r", '
          'params: {"R": 1.3, "r": 0.5}, clip: (min: (-1.85, -0.55, -1.85), max: (1.85, 0.55, 1.85))))')
    rnd = random.Random(12)
    blobs = [(rnd.uniform(-1.2, 1.2), rnd.uniform(-1.2, 1.2), rnd.uniform(-1.2, 1.2)) for _ in range(12)]
    radius = 1.0
    prims = ",\n        ".join(
        f"Primitive(skeleton: Point(center: {v(c)}), potential: Quartic, radius: {radius}, strength: 1.0)"
        for c in blobs)
    lo = tuple(min(c[i] for c in blobs) - radius for i in range(3))
    hi = tuple(max(c[i] for c in blobs) + radius for i in range(3))
    bbox = (tuple(c - 0.1 for c in lo), tuple(c + 0.1 for c in hi))
    write("blobs_builtin", "A sum of 12 blobs", "the built-in blend", *bbox,
          f"Blend(children: [\n        {prims},\n    ])")
    terms = " + ".join(f"b(x - {c[0]!r}, y - {c[1]!r}, z - {c[2]!r})"
                       for c in ((round(a, 6), round(b, 6), round(d, 6)) for a, b, d in blobs))
    write("blobs_function", "A sum of 12 blobs", "a function leaf", *bbox,
          f'Shape(shape: Function(\n        expr: "0.5 - ({terms})",\n'
          f'        params: {{"R": {radius}}},\n'
          '        functions: ["b(p, q, s) = max(1 - (p*p + q*q + s*s) / (R*R), 0)^2"],\n'
          f"        clip: (min: {v(lo)}, max: {v(hi)}),\n    ))")


if __name__ == "__main__":
    main()

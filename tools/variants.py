#!/usr/bin/env python3
"""Write the tree variants of data/scenes/blobs_N1000.ron to data/scenes/variants/.

    python3 tools/variants.py

Each variant keeps the same camera, lights, material, mesh grid and the same
1000 blobs, and changes one thing about the tree: the shapes that users'
scenes are made of (transforms, CSG, segments, other potentials, smooth
unions, warps). benches/peers/variants.sh times them against the plain blend.
"""
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SRC = os.path.join(ROOT, "data", "scenes", "blobs_N1000.ron")
OUT = os.path.join(ROOT, "data", "scenes", "variants")

PRIM = re.compile(
    r"Primitive\(skeleton: Point\(center: \(([^)]*)\)\), potential: Quartic, "
    r"radius: ([^,]*), strength: ([^)]*)\),"
)


def main():
    text = open(SRC).read()
    head, rest = text.split("    tree: Blend(children: [\n", 1)
    body, tail = rest.split("    ]),\n", 1)
    prims = [PRIM.match(line.strip()).groups() for line in body.splitlines() if line.strip()]
    assert len(prims) == 1000, len(prims)
    head = "\n".join(l for l in head.splitlines() if not l.startswith("//")) + "\n"

    def point(c, r, s, pot="Quartic"):
        return f"Primitive(skeleton: Point(center: ({c})), potential: {pot}, radius: {r}, strength: {s})"

    def segment(c, r, s):
        x, y, z = (float(v) for v in c.split(","))
        return (f"Primitive(skeleton: Segment(a: ({x!r}, {y!r}, {z!r}), b: ({x + 0.3!r}, {y!r}, {z!r})), "
                f"potential: Quartic, radius: {r}, strength: {s})")

    def blend(items, indent="        "):
        return "Blend(children: [\n" + "".join(f"{indent}{i},\n" for i in items) + indent[:-4] + "])"

    plain = [point(*p) for p in prims]
    variants = {
        "transform": ("wrapped in an identity Transform",
                      "Transform(transform: (), child: " + blend(plain) + ")"),
        "union": ("a Union with one tiny extra primitive",
                  "Union(children: [" + blend(plain) + ", "
                  "Primitive(skeleton: Point(center: (20.0, 20.0, 20.0)), potential: Quartic, radius: 0.1)])"),
        "difference": ("minus a point primitive of radius 2 at the origin",
                       "Difference(children: [" + blend(plain) + ", "
                       "Primitive(skeleton: Point(center: (0.0, 0.0, 0.0)), potential: Quartic, radius: 2.0)])"),
        "segment": ("each point a segment of length 0.3 along x",
                    blend([segment(*p) for p in prims])),
        "wyvill": ("Wyvill's soft object potential", blend([point(*p, pot="Wyvill") for p in prims])),
        "nishimura": ("Nishimura's metaball potential", blend([point(*p, pot="Nishimura") for p in prims])),
        "inverse_square": ("the inverse-square potential", blend([point(*p, pot="InverseSquare") for p in prims])),
        "gaussian": ("Blinn's Gaussian, b = 4 (unbounded support)",
                     blend([point(*p, pot="Gaussian(b: 4.0)") for p in prims])),
        "smooth_union": ("SmoothUnion(n: 3) of the two halves",
                         "SmoothUnion(n: 3.0, children: [" + blend(plain[:500]) + ", " + blend(plain[500:]) + "])"),
        "twist": ("Twist(rate: 0.02) over the whole blend",
                  "Warp(warp: Twist(rate: 0.02), child: " + blend(plain) + ")"),
    }
    os.makedirs(OUT, exist_ok=True)
    for name, (what, tree) in variants.items():
        with open(os.path.join(OUT, name + ".ron"), "w") as f:
            f.write(f"// blobs_N1000 variant, {what}: written by tools/variants.py.\n")
            f.write(head)
            f.write(f"    tree: {tree},\n")
            f.write(tail)


if __name__ == "__main__":
    main()

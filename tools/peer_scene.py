#!/usr/bin/env python3
"""Convert a peer benchmark scene (JSON from the peer harness) to blobtree RON.

    python3 tools/peer_scene.py PEER_SCENE.json > data/scenes/NAME.ron

The peer field is sum_i S_i (1 - (r/R_i)^2)^2, which is blobtree's Quartic
potential on Point skeletons inside one Blend. Camera, light, background and
material are carried over; the mesh box is the peer's mesh_bbox_cube.
"""
import json
import sys


def v(x):
    return "(%s)" % ", ".join(repr(float(c)) for c in x)


def main(path):
    d = json.load(open(path))
    assert d["kind"] == "blob", "only blob scenes convert"
    cam, light, rnd = d["camera"], d["light"], d["render"]
    assert cam["fov_axis"] == "horizontal"
    m = rnd["material"]
    out = []
    out.append("// %s: converted by tools/peer_scene.py from the peer benchmark scene" % d["name"])
    out.append("// (seed %d). Field: %s." % (d["seed"], d["field"]))
    out.append("(")
    out.append("    camera: (position: %s, look_at: %s, up: %s, fov: %r)," % (
        v(cam["position"]), v(cam["look_at"]), v(cam["up"]), float(cam["fov_deg"])))
    out.append("    lights: [Point(position: %s, color: %s)]," % (v(light["position"]), v(light["color"])))
    out.append("    materials: {\"default\": (color: %s, ambient: %r, diffuse: %r, specular: %r)}," % (
        v(m["pigment"]), float(m["ambient"]), float(m["diffuse"]), float(m["specular"])))
    out.append("    background: %s," % v(rnd["background"]))
    out.append("    iso: %r," % float(d["threshold"]))
    out.append("    tree: Blend(children: [")
    for c in d["components"]:
        out.append("        Primitive(skeleton: Point(center: %s), potential: Quartic, radius: %r, strength: %r)," % (
            v(c["center"]), float(c["radius"]), float(c["strength"])))
    out.append("    ]),")
    lo, hi = d["mesh_bbox_cube"]
    out.append("    mesh: (bounds: (min: %s, max: %s), resolution: 256)," % (v(lo), v(hi)))
    out.append(")")
    print("\n".join(out))


if __name__ == "__main__":
    main(sys.argv[1])

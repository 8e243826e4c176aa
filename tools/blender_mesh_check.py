"""Imports a mesh file in headless Blender as a user would (File > Import,
default options: glTF 2.0, Wavefront OBJ, Stanford PLY) and reports what
that user gets, for crates/cli/tests/blender.rs:

- one `TOPOLOGY IN {json}` line: mesh objects, vertices, faces, boundary
  edges (one face), non-manifold edges (more than two faces), connected
  components, whether colour attributes came in, and whether a material
  reads them (so Material Preview and renders show them);
- a flat-lit Workbench render to OUT.png that shows the colours the user
  sees in the viewport: the colour attribute where the file has vertex
  colours, else the materials' colours.

  blender -b --factory-startup --python tools/blender_mesh_check.py -- IN OUT.png [IN OUT.png ...]

Each pair is imported into an empty scene of its own; one Blender start
serves them all.
"""
import json
import math
import os
import sys

import bmesh
import bpy
from mathutils import Vector

# Debian's Blender 3.4 runs on Debian's numpy 1.24, which removed `np.bool`;
# the glTF importer of 3.4 still uses it (fixed in Blender 3.5).
try:
    import numpy
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
except ImportError:
    pass

def check(src, out):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    ext = os.path.splitext(src)[1].lower()
    if ext in (".glb", ".gltf"):
        bpy.ops.import_scene.gltf(filepath=src)
    elif ext == ".obj":
        bpy.ops.wm.obj_import(filepath=src)
    elif ext == ".ply":
        bpy.ops.import_mesh.ply(filepath=src)
    else:
        sys.exit(f"{src}: not a .glb, .gltf, .obj or .ply file")

    meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    report = {"meshes": len(meshes), "vertices": 0, "faces": 0, "boundary_edges": 0,
              "non_manifold_edges": 0, "components": 0, "color_attributes": False,
              "material_reads_colors": False, "materials": 0}
    for o in meshes:
        me = o.data
        report["color_attributes"] |= len(me.color_attributes) > 0
        report["materials"] += len(me.materials)
        for m in me.materials:
            if m is not None and m.use_nodes:
                report["material_reads_colors"] |= any(
                    n.type in ("VERTEX_COLOR", "ATTRIBUTE") and any(s.is_linked for s in n.outputs)
                    for n in m.node_tree.nodes)
        bm = bmesh.new()
        bm.from_mesh(me)
        report["vertices"] += len(bm.verts)
        report["faces"] += len(bm.faces)
        for e in bm.edges:
            n = len(e.link_faces)
            if n == 1:
                report["boundary_edges"] += 1
            elif n > 2:
                report["non_manifold_edges"] += 1
        # Components: faces joined through shared edges.
        seen = set()
        for f in bm.faces:
            if f.index in seen:
                continue
            report["components"] += 1
            stack = [f]
            seen.add(f.index)
            while stack:
                g = stack.pop()
                for e in g.edges:
                    for h in e.link_faces:
                        if h.index not in seen:
                            seen.add(h.index)
                            stack.append(h)
        bm.free()
    print(f"TOPOLOGY {src} " + json.dumps(report), flush=True)

    lo = Vector((math.inf,) * 3)
    hi = Vector((-math.inf,) * 3)
    for o in meshes:
        for c in o.bound_box:
            w = o.matrix_world @ Vector(c)
            lo = Vector(map(min, lo, w))
            hi = Vector(map(max, hi, w))
    centre, size = (lo + hi) / 2, (hi - lo).length
    cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam"))
    bpy.context.scene.collection.objects.link(cam)
    # The glTF and OBJ importers turn the file's +Y up into Blender's +Z
    # up; the PLY importer keeps the file's axes: the same view is then
    # from the file's (0.6, 0.8, 1).
    view = Vector((0.6, 0.8, 1.0)) if ext == ".ply" else Vector((0.6, -1.0, 0.8))
    cam.location = centre + view.normalized() * size * 1.3
    cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
    scene = bpy.context.scene
    scene.camera = cam
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "FLAT"
    scene.display.shading.color_type = "VERTEX" if report["color_attributes"] else "MATERIAL"
    scene.view_settings.view_transform = "Standard"
    scene.render.resolution_x = 320
    scene.render.resolution_y = 240
    scene.render.filepath = out
    bpy.ops.render.render(write_still=True)


args = sys.argv[sys.argv.index("--") + 1:]
if len(args) < 2 or len(args) % 2:
    sys.exit("usage: blender -b --factory-startup --python tools/blender_mesh_check.py -- IN OUT.png [IN OUT.png ...]")
for i in range(0, len(args), 2):
    check(args[i], args[i + 1])

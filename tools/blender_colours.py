"""Imports a glTF in headless Blender as a user would (File > Import >
glTF 2.0) and renders it with the Workbench engine showing the materials'
colours, flat lit, so that each pixel is a material's colour. The test
crates/cli/tests/blender.rs checks the scene's colours in the picture.

  blender -b --factory-startup --python tools/blender_colours.py -- IN.glb OUT.png
"""
import math
import sys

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

src, out = sys.argv[sys.argv.index("--") + 1:][:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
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
cam.location = centre + Vector((0.6, -1.0, 0.8)).normalized() * size * 1.3
cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
scene = bpy.context.scene
scene.camera = cam
scene.render.engine = "BLENDER_WORKBENCH"
scene.display.shading.light = "FLAT"
scene.display.shading.color_type = "MATERIAL"
scene.view_settings.view_transform = "Standard"
scene.render.resolution_x = 320
scene.render.resolution_y = 240
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
for m in bpy.data.materials:
    print("MATERIAL", m.name, tuple(round(c, 3) for c in m.diffuse_color))

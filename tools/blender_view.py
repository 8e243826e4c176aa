"""Imports a glTF in headless Blender as a user would (File > Import >
glTF 2.0) and renders it with the Workbench engine, studio-lit with its
material colours, from a blobtree scene's camera (glTF's +Y up is
Blender's +Z). For the README's pictures of sharp and plain meshes.

  blender -b --factory-startup --python tools/blender_view.py -- \
      IN.glb OUT.png PX,PY,PZ LX,LY,LZ FOV_DEG WIDTH HEIGHT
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

src, out, pos, look, fov, width, height = sys.argv[sys.argv.index("--") + 1:][:7]


def blender(v):
    x, y, z = (float(c) for c in v.split(","))
    return Vector((x, -z, y))


bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
data = bpy.data.cameras.new("cam")
data.sensor_fit = "HORIZONTAL"
data.angle = math.radians(float(fov))
cam = bpy.data.objects.new("cam", data)
scene = bpy.context.scene
scene.collection.objects.link(cam)
cam.location = blender(pos)
cam.rotation_euler = (blender(look) - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.camera = cam
scene.render.engine = "BLENDER_WORKBENCH"
scene.display.shading.light = "STUDIO"
scene.display.shading.color_type = "MATERIAL"
scene.display.shading.show_specular_highlight = True
scene.view_settings.view_transform = "Standard"
scene.render.resolution_x = int(width)
scene.render.resolution_y = int(height)
scene.render.film_transparent = False
scene.render.filepath = out
bpy.ops.render.render(write_still=True)

"""Run by test_blender: Cycles renders density.vdb as an absorbing Volume in front of a white world.

Usage: python blender_transmittance.py VDB X0,Y0,X1,Y1 ZTOP WIDTH HEIGHT SPP OUT.npy
The orthographic camera looks down fogdesign's -z from ZTOP over the rectangle
[X0, X1] x [Y0, Y1] (its width fills the image); writes the linear luminance (H, W), top row first.
"""
import sys

import numpy as np

from fogcore.export.blender import to_blender, add_fog_volume, import_bpy, set_up_cycles, set_world_color

vdb, rect, ztop, width, height, spp, out = sys.argv[1:8]
x0, y0, x1, y1 = map(float, rect.split(","))
width, height, spp = int(width), int(height), int(spp)
bpy = import_bpy()
from mathutils import Vector  # noqa: E402

bpy.ops.wm.read_factory_settings(use_empty=True)
add_fog_volume(bpy, vdb, (0.0, 0.0, 0.0))           # colour black: no scattering, extinction = absorption
set_world_color(bpy, (1.0, 1.0, 1.0))
set_up_cycles(bpy, width, height, spp)
bpy.context.scene.cycles.max_bounces = 0
data = bpy.data.cameras.new("ortho")
data.type = "ORTHO"
data.sensor_fit = "HORIZONTAL"
data.ortho_scale = x1 - x0
data.clip_start, data.clip_end = 0.01, 100.0
cam = bpy.data.objects.new("ortho", data)
cam.location = Vector(to_blender([(x0 + x1) / 2, (y0 + y1) / 2, float(ztop)]).tolist())
cam.rotation_euler = Vector(to_blender([0, 0, -1]).tolist()).to_track_quat("-Z", "Y").to_euler()
bpy.context.scene.collection.objects.link(cam)
bpy.context.scene.camera = cam
scene = bpy.context.scene
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.render.filepath = out + ".exr"
bpy.ops.render.render(write_still=True)
image = bpy.data.images.load(out + ".exr")
pixels = np.empty(width * height * 4, np.float32)
image.pixels.foreach_get(pixels)
rgb = pixels.reshape(height, width, 4)[::-1, :, :3]      # Blender's rows are bottom first
np.save(out, rgb.mean(axis=2))

"""Run by tests/render/test_gltf_views.py in a subprocess: Blender (bpy) builds a cube, two cameras
(one on a rotated parent) and a sun, and writes them with its own glTF exporter to the path given last.

The poses are chosen so the test can check them by hand (Blender is z up; its exporter writes y up,
Blender (x, y, z) -> glTF (x, z, -y)).
"""
import math, sys
import bpy
out = sys.argv[-1]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
bpy.ops.mesh.primitive_cube_add(size=2.0, location=(0.0, 0.0, 1.0))
lens = bpy.data.cameras.new("Lens")
lens.sensor_fit = "VERTICAL"
lens.angle = math.radians(40.0)
lens.clip_start, lens.clip_end = 0.1, 100.0
front = bpy.data.objects.new("Front", lens)
front.location, front.rotation_euler = (0.0, -10.0, 2.0), (math.radians(90.0), 0.0, 0.0)
scene.collection.objects.link(front)
rig = bpy.data.objects.new("Rig", None)
rig.location, rig.rotation_euler = (2.0, 3.0, 0.0), (0.0, 0.0, math.radians(90.0))
scene.collection.objects.link(rig)
side = bpy.data.objects.new("Side", bpy.data.cameras.new("Wide"))
side.location, side.rotation_euler = (10.0, 0.0, 1.0), (math.radians(90.0), 0.0, math.radians(90.0))
side.parent = rig
scene.collection.objects.link(side)
sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sunlight", type="SUN"))
sun.data.color = (1.0, 0.9, 0.8)
sun.rotation_euler = (math.radians(45.0), 0.0, math.radians(30.0))
scene.collection.objects.link(sun)
bpy.ops.export_scene.gltf(filepath=out, export_format="GLB", export_cameras=True, export_lights=True)

"""Run inside Blender (blender -b --python surface_cache.py -- MESH.obj CACHE.pc2 FIRST FRAMES):
the body's OBJ imported (File > Import > Wavefront OBJ, default axes) with a Mesh Cache modifier
playing the Point Cache 2 (default axes, Frame Start at the cache's first frame), as a Blender
user sets it up; prints after "RESULT " the surface's world positions on the given frames."""

import json
import sys

import bpy

obj, pc2, first, *frames = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.wm.obj_import(filepath=obj)
body = bpy.context.selected_objects[0]
cache = body.modifiers.new("trajex surface", "MESH_CACHE")
cache.cache_format = "PC2"
cache.filepath = pc2
cache.frame_start = float(first)
out = {}
for frame in map(int, frames):
    bpy.context.scene.frame_set(frame)
    evaluated = body.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    out[frame] = [list(evaluated.matrix_world @ v.co) for v in mesh.vertices]
    evaluated.to_mesh_clear()
print("RESULT " + json.dumps({"vertices": len(body.data.vertices), "frames": out}))

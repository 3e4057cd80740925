"""Run inside Blender (blender -b --python gltf_body.py -- FILE.glb): imports a trajex glTF with
bodies as a Blender user does (File > Import > glTF 2.0) and prints, as one JSON line after
"RESULT ", each body's vertices, faces, modifiers and armature, and over the whole animation the
largest change of the distance from the body's farthest vertex to its nearest bone."""

import json
import sys

import bpy
import numpy as np

# Debian 12's Blender 3.4.1 ships a glTF importer that still names np.bool, which NumPy 1.24
# removed; the alias lets it run there (newer Blenders do not need it).
if not hasattr(np, "bool"):
    np.bool = bool

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
scene = bpy.context.scene
actions = list(bpy.data.actions)
last = int(max(a.frame_range[1] for a in actions)) if actions else 0


def to_segments(points, a, b):
    ab = b - a
    t = np.clip(((points - a) @ ab) / max(ab @ ab, 1e-12), 0, 1)
    return np.linalg.norm(points - (a + np.outer(t, ab)), axis=1)


bodies = []
for body in (o for o in bpy.data.objects if o.type == "MESH" and o.name.endswith(" body")):
    armature = next(m.object for m in body.modifiers if m.type == "ARMATURE")
    farthest = []
    for frame in range(0, last + 1, max(1, last // 40)):
        scene.frame_set(frame)
        evaluated = body.evaluated_get(bpy.context.evaluated_depsgraph_get())
        mesh = evaluated.to_mesh()
        points = np.array([(evaluated.matrix_world @ v.co)[:] for v in mesh.vertices])
        evaluated.to_mesh_clear()
        bones = [(np.array((armature.matrix_world @ b.head)[:]),
                  np.array((armature.matrix_world @ b.tail)[:])) for b in armature.pose.bones]
        nearest = np.min(np.stack([to_segments(points, a, b) for a, b in bones]), axis=0)
        farthest.append(float(nearest.max()))
        if frame == 0:
            height = float(points[:, 2].max() - points[:, 2].min())
    bodies.append({
        "name": body.name,
        "vertices": len(body.data.vertices),
        "faces": len(body.data.polygons),
        "armature": armature.name,
        "height_m": height,
        "frames_checked": len(farthest),
        "farthest_change": float(np.max(np.abs(np.array(farthest) / farthest[0] - 1))),
    })
print("RESULT " + json.dumps({"last_frame": last, "bodies": bodies}))

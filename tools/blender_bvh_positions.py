# Prints world joint positions of a BVH as Blender's own importer reads it, in the BVH's axes,
# to check trajex's BVH output against a real client by hand:
#
#   blender -b --factory-startup --python tools/blender_bvh_positions.py -- OUT.bvh 0,100,300 \
#     | grep ^POS
#   trajex positions OUT.bvh -o ours.csv        # then compare frame, joint, x, y, z
#
# Lines: "POS frame joint x y z" (frames 0-based). Blender 3.4's importer opens files with mode
# 'rU', which Python 3.11 rejects, so open() is wrapped to drop the 'U'. Blender stores floats:
# expect agreement to about 1e-7 of the coordinates.
import builtins
import sys

import bpy

_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    return _open(file, mode.replace("U", ""), *args, **kwargs)


builtins.open = _open_without_u
arguments = sys.argv[sys.argv.index("--") + 1:]
path = arguments[0]
frames = [int(f) for f in arguments[1].split(",")] if len(arguments) > 1 else [0]
bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, frame_start=1, use_fps_scale=False,
                        rotate_mode="NATIVE", axis_forward="-Z", axis_up="Y")
armature = bpy.context.active_object
for frame in frames:
    bpy.context.scene.frame_set(frame + 1)
    for bone in armature.pose.bones:
        head = armature.matrix_world @ bone.head
        # Blender's axes are (x, -z, y) of the BVH's.
        print("POS %d %s %.6f %.6f %.6f" % (frame, bone.name, head.x, head.z, -head.y))

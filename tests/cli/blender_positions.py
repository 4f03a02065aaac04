# Imports a glTF file with Blender's own importer and writes, for each frame, the world-space
# evaluated vertex positions of every mesh object in glTF axes (Y up), one JSON line per object:
# {"frame": k, "object": name, "stamp": "layer/stamp_id", "points": [x, y, z, ...]}.
# "stamp" comes from the nearest ancestor whose glTF extras carry layer and stamp_id.
#
# usage: blender -b --factory-startup --python blender_positions.py -- IN.glb OUT.jsonl FPS FRAMES
import json
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 importer still says np.bool, an alias NumPy 1.24 (Debian's) removed
# (gltf2_blender_mesh.py, set_poly_smoothing); give it back the builtin it always meant.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
path, out, fps, frames = args[0], args[1], float(args[2]), int(args[3])

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
# The importer places a key at time * scene fps: use the shot's rate so frame k is the k-th key.
scene.render.fps = max(1, round(fps))
scene.render.fps_base = scene.render.fps / fps
bpy.ops.import_scene.gltf(filepath=path)


def stamp_of(obj):
    while obj is not None:
        if "stamp_id" in obj.keys() and "layer" in obj.keys():
            return "%s/%d" % (obj["layer"], int(obj["stamp_id"]))
        obj = obj.parent
    return ""


meshes = sorted((o for o in scene.objects if o.type == "MESH"), key=lambda o: o.name)
with open(out, "w") as f:
    for k in range(frames):
        scene.frame_set(k)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        for obj in meshes:
            evaluated = obj.evaluated_get(depsgraph)
            mesh = evaluated.to_mesh()
            world = evaluated.matrix_world
            points = []
            for v in mesh.vertices:
                p = world @ v.co
                points.extend((p.x, p.z, -p.y))  # Blender Z up -> glTF Y up
            evaluated.to_mesh_clear()
            f.write(json.dumps({"frame": k, "object": obj.name, "stamp": stamp_of(obj), "points": points}) + "\n")

# Blender's own importers on crowdsynth's exports, run inside Blender (blender_import.sh):
#   blender -b --factory-startup --python-exit-code 1 --python blender_import.py -- \
#       CROWD.glb CHARACTERS JOINTS WALK.bvh
# CROWD.glb is `export-gltf --scene ... --characters CHARACTERS` (a comma list, e.g. 0,5,12).
# glTF: one armature per character, named c<i>, with JOINTS bones all named c<i>_..., its own
# action crowd_c<i> spanning the file's duration, a mesh deformed by that armature alone whose
# vertex colours are the file's COLOR_0 and make its base colour, and at
# three keyframes (first, middle, last) every bone head where forward kinematics of the file's
# own nodes and animation puts that joint (1e-4 m). BVH: one armature with a bone per ROOT/JOINT,
# one action over the file's frames, and at three frames every bone head where forward
# kinematics of the file's offsets and channels puts it (1e-3 units). Prints one line per
# check; any failure raises (exit 1 through --python-exit-code).
import builtins
import json
import math
import struct
import sys

import bpy

try:
    import numpy
except ImportError:
    print("FAILED: Blender's glTF importer needs NumPy, which Debian's blender package does not "
          "pull in (apt-get install python3-numpy)")
    raise SystemExit(1)
from bpy_extras.io_utils import axis_conversion
from mathutils import Euler, Matrix, Quaternion, Vector

# Debian 12 runs Blender 3.4 on Python 3.11 and NumPy 1.24, newer than the ones it was written
# for: its glTF importer uses numpy.bool (removed in NumPy 1.24) and its BVH importer opens the
# file in mode 'rU' (refused since Python 3.11). Both stand-ins behave as the removed originals.
if tuple(int(x) for x in numpy.__version__.split(".")[:2]) >= (1, 24):
    numpy.bool = bool
if sys.version_info >= (3, 11):
    import io_anim_bvh.import_bvh
    io_anim_bvh.import_bvh.open = lambda file, mode="r", *args, **kwargs: builtins.open(
        file, mode.replace("U", ""), *args, **kwargs)

glb_path, characters, joints, bvh_path = sys.argv[sys.argv.index("--") + 1:]
characters = [int(c) for c in characters.split(",")]
joints = int(joints)
# Both importers' default axes: a Y-up file into Blender's Z-up world, (x, y, z) -> (x, -z, y).
to_blender = axis_conversion(from_forward="-Z", from_up="Y").to_4x4()


def check(ok, what):
    print(("ok: " if ok else "FAILED: ") + what)
    if not ok:
        raise SystemExit(1)


def max_head_error(armature, frame, expected):
    """Largest distance between a bone head (world space) at frame and expected[bone name]."""
    bpy.context.scene.frame_set(frame)
    return max((armature.matrix_world @ pb.head - expected[pb.name]).length
               for pb in armature.pose.bones)


# glTF: the file's JSON and binary chunks, accessors as tuples of floats.
with open(glb_path, "rb") as f:
    data = f.read()
json_len = struct.unpack_from("<I", data, 12)[0]
gltf = json.loads(data[20:20 + json_len])
bin_start = 20 + json_len + 8


def accessor(index):
    a = gltf["accessors"][index]
    view = gltf["bufferViews"][a["bufferView"]]
    assert a["componentType"] == 5126 and "byteStride" not in view, a
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]]
    start = bin_start + view.get("byteOffset", 0) + a.get("byteOffset", 0)
    values = struct.unpack_from("<%df" % (a["count"] * width), data, start)
    return [values[i:i + width] for i in range(0, len(values), width)]


nodes = gltf["nodes"]
parent = {c: n for n, node in enumerate(nodes) for c in node.get("children", [])}
channels = {}  # (node, path) -> (times, values)
for anim in gltf["animations"]:
    for ch in anim["channels"]:
        s = anim["samplers"][ch["sampler"]]
        channels[(ch["target"]["node"], ch["target"]["path"])] = (
            [t[0] for t in accessor(s["input"])], accessor(s["output"]))


def gltf_world(n, time):
    node = nodes[n]
    trs = {"translation": node.get("translation", (0, 0, 0)),
           "rotation": node.get("rotation", (0, 0, 0, 1)), "scale": node.get("scale", (1, 1, 1))}
    for path in trs:
        if (n, path) in channels:
            times, values = channels[(n, path)]
            k = min(range(len(times)), key=lambda i: abs(times[i] - time))
            assert abs(times[k] - time) < 1e-5, (n, path, time)
            trs[path] = values[k]
    x, y, z, w = trs["rotation"]
    local = (Matrix.Translation(Vector(trs["translation"])) @ Quaternion((w, x, y, z)).to_matrix().to_4x4()
             @ Matrix.Diagonal(Vector(trs["scale"])).to_4x4())
    return (gltf_world(parent[n], time) if n in parent else Matrix.Identity(4)) @ local


bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb_path)
fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
armatures = {o.name: o for o in bpy.data.objects if o.type == "ARMATURE"}
check(sorted(armatures) == sorted("c%d" % c for c in characters),
      "glTF: %d armatures %s for characters %s" % (len(armatures), sorted(armatures), characters))
duration = max(times[-1] for times, _ in channels.values())
actions = set()
for c in characters:
    arm = armatures["c%d" % c]
    names = [b.name for b in arm.data.bones]
    check(len(names) == joints and all(n.startswith("c%d_" % c) for n in names),
          "glTF c%d: %d bones, all c%d_*" % (c, len(names), c))
    action = arm.animation_data.action if arm.animation_data else None
    check(action is not None and action.name == "crowd_c%d" % c and action.name not in actions,
          "glTF c%d: its own action %s" % (c, action.name if action else None))
    actions.add(action.name)
    span = (action.frame_range[1] - action.frame_range[0]) / fps
    check(abs(span - duration) < 1e-3, "glTF c%d: action spans %.3f s, the file %.3f s" % (c, span, duration))
    meshes = [o for o in bpy.data.objects if o.type == "MESH" and
              any(m.type == "ARMATURE" and m.object == arm for m in o.modifiers)]
    check(len(meshes) == 1 and all(m.object == arm for m in meshes[0].modifiers if m.type == "ARMATURE"),
          "glTF c%d: one mesh deformed by it alone (%s)" % (c, [m.name for m in meshes]))
    by_name = {node.get("name"): n for n, node in enumerate(nodes)}
    # COLOR_0 (the character's tinted clothes): Blender's colour attribute holds it per vertex
    # (sRGB bytes, so within 0.004 in linear values) and feeds the material's base colour.
    mesh = meshes[0].data
    gltf_mesh = gltf["meshes"][nodes[by_name["c%d_mesh" % c]]["mesh"]]
    colors = accessor(gltf_mesh["primitives"][0]["attributes"]["COLOR_0"])
    attr = mesh.color_attributes[0] if len(mesh.color_attributes) == 1 else None
    error = max(abs(attr.data[loop.index].color[k] - colors[loop.vertex_index][k])
                for loop in mesh.loops for k in range(3)) if attr and len(mesh.vertices) == len(colors) else 1.0
    check(error < 0.004, "glTF c%d: vertex colours within %.2g of COLOR_0" % (c, error))
    tree = meshes[0].material_slots[0].material.node_tree
    check(any(link.from_node.type == "VERTEX_COLOR" and link.to_socket.name == "Base Color"
              for link in tree.links), "glTF c%d: the material's base colour is the colour attribute" % c)
    poses = []
    for time in (0.0, round(duration * fps / 2) / fps, duration):
        expected = {name: to_blender @ gltf_world(by_name[name], time).translation for name in names}
        error = max_head_error(arm, round(time * fps), expected)
        check(error < 1e-4, "glTF c%d at %.3f s: bone heads within %.2g m of the file's joints" % (c, time, error))
        poses.append(expected)
    moved = max((poses[1][n] - poses[0][n]).length for n in names)
    check(moved > 0.01, "glTF c%d: joints move (up to %.2f m by mid-clip)" % (c, moved))

# BVH: the hierarchy (offsets, channels) and the frames, then forward kinematics.
with open(bvh_path) as f:
    words = f.read().split()
bvh_joints, stack, i = [], [], 0  # (name, parent index, offset, channels)
while words[i] != "MOTION":
    if words[i] in ("ROOT", "JOINT"):
        bvh_joints.append([words[i + 1], stack[-1] if stack else -1, None, []])
        stack.append(len(bvh_joints) - 1)
        i += 2
    elif words[i] == "End":
        stack.append(None)
        i += 2
    elif words[i] == "OFFSET":
        if stack[-1] is not None:
            bvh_joints[stack[-1]][2] = Vector([float(w) for w in words[i + 1:i + 4]])
        i += 4
    elif words[i] == "CHANNELS":
        n = int(words[i + 1])
        bvh_joints[stack[-1]][3] = words[i + 2:i + 2 + n]
        i += 2 + n
    elif words[i] == "}":
        stack.pop()
        i += 1
    else:
        i += 1
frame_count = int(words[i + 2])
values = [float(w) for w in words[i + 6:]]
per_frame = sum(len(j[3]) for j in bvh_joints)
check(len(values) == frame_count * per_frame, "BVH: %d frames of %d channels" % (frame_count, per_frame))


def bvh_heads(frame):
    row, k, world = values[frame * per_frame:(frame + 1) * per_frame], 0, []
    for name, p, offset, chans in bvh_joints:
        local = Matrix.Translation(offset)
        for ch in chans:
            v = row[k]
            k += 1
            if ch.endswith("position"):
                local = local @ Matrix.Translation(Vector([v if ch[0] == a else 0.0 for a in "XYZ"]))
            else:
                local = local @ Matrix.Rotation(math.radians(v), 4, ch[0])
        world.append((world[p] if p >= 0 else Matrix.Identity(4)) @ local)
    return {j[0]: to_blender @ w.translation for j, w in zip(bvh_joints, world)}


bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_anim.bvh(filepath=bvh_path)
armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
check(len(armatures) == 1, "BVH: one armature")
arm = armatures[0]
check(sorted(b.name for b in arm.data.bones) == sorted(j[0] for j in bvh_joints),
      "BVH: %d bones, one per joint" % len(arm.data.bones))
action = arm.animation_data.action
check(action.frame_range[:] == (1.0, float(frame_count)), "BVH: action over frames %s" % (action.frame_range[:],))
for frame in (0, frame_count // 2, frame_count - 1):
    error = max_head_error(arm, frame + 1, bvh_heads(frame))
    check(error < 1e-3, "BVH frame %d: bone heads within %.2g units of the file's joints" % (frame, error))
first, middle = bvh_heads(0), bvh_heads(frame_count // 2)
moved = max((middle[n] - first[n]).length for n in first)
check(moved > 1.0, "BVH: joints move (up to %.1f units by the middle frame)" % moved)

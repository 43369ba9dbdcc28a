# SPDX-License-Identifier: GPL-3.0-or-later
# The Blender add-on, headless: installs and enables the zip the build made, imports a shared
# sphere tree and a molecule (mesh counts equal to the C++ build's, exact normals), validates,
# exports GLBs (the command line's bytes), then imports a character with colliders on its
# joints, poses its rig as the file's walk does and remeshes: the posed balls are those the
# library's own posing gives, and the posed union passes the validator.
# Usage: blender -b --factory-startup --python test_addon.py -- ZIP BALLMESH SHARED_DATA CHARACTER OUT_DIR
import json
import os
import subprocess
import sys

import bpy
import numpy as np
from mathutils import Matrix

zip_path, cli, shared, character, out = sys.argv[sys.argv.index("--") + 1:]
os.makedirs(out, exist_ok=True)


def say(text):
    print("test_addon: " + text, flush=True)


def fail(text):
    say("FAILED: " + text)
    sys.exit(1)


def check(condition, text):
    if not condition:
        fail(text)


bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
bpy.ops.preferences.addon_enable(module="ballmesh_addon")
import ballmesh_addon  # noqa: E402
from ballmesh_addon import frames, module_loader, operators, scene_objects  # noqa: E402

check(module_loader.problem() is None, "the module does not load: %s" % module_loader.problem())
bm = module_loader.require()
check(bm.__file__.startswith(os.path.dirname(ballmesh_addon.__file__)),
      "the module came from %s, not from the add-on" % bm.__file__)
say("enabled, module %s from the add-on" % bm.__version__)


def cli_counts(path):
    run = subprocess.run([cli, "convert", path, os.path.join(out, "cli.ply"), "--json"], check=True,
                         capture_output=True, text=True)
    report = json.loads(run.stdout)
    return report["vertices"], report["triangles"]


def drawn_radii(obj):
    """What the balls object draws, per ball: an icosphere instance's scale, or a point's radius."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    radii = []
    for instance in depsgraph.object_instances:
        owner = instance.parent if instance.is_instance else instance.object
        if owner is None or owner.original != obj:
            continue
        if instance.object.type == "POINTCLOUD":
            values = np.empty(len(instance.object.data.points), dtype=np.float32)
            instance.object.data.attributes["radius"].data.foreach_get("value", values)
            radii.extend(values.tolist())
        elif instance.is_instance:
            radii.append(instance.matrix_world.to_scale()[0])
    return np.sort(np.array(radii))


def imported(path, **options):
    before = set(bpy.data.objects)
    result = bpy.ops.import_scene.ballmesh_proxies(filepath=path, **options)
    check(result == {"FINISHED"}, "import of %s: %s" % (path, result))
    new = set(bpy.data.objects) - before
    balls = [o for o in new if scene_objects.is_balls_object(o)]
    check(len(balls) == 1, "import of %s made %d balls objects" % (path, len(balls)))
    return balls[0], new


# Per file: how the balls are drawn, and the export's options with the command line's flags.
CASES = (("sph/bunny-1500.sph", "INSTANCES", {"encoding": "draco", "optimize_order": False}, ["--draco", "--no-optimize"]),
         ("molecules/apbs-1UBQ.pdb", "POINTS", {"encoding": "draco", "draco_position_bits": 14, "normals": "smooth"},
          ["--draco", "--draco-bits", "14", "--normals", "smooth"]))
for name, display, export_options, flags in CASES:
    path = os.path.join(shared, name)
    obj, made = imported(path, display=display)
    drawn = drawn_radii(obj)
    radii = np.sort(bm.import_balls(path)[:, 3])
    check(len(drawn) == len(radii) and np.allclose(drawn, radii, rtol=1e-6),
          "%s: %d balls drawn as %s, radii off by %s" % (name, len(drawn), display,
                                                        np.abs(drawn - radii).max() if len(drawn) == len(radii) else "-"))
    union = obj.ballmesh.mesh_object
    check(union is not None and union in made, "%s: no union object" % name)
    vertices, triangles = cli_counts(path)
    check((len(union.data.vertices), len(union.data.polygons)) == (vertices, triangles),
          "%s: %d vertices, %d triangles in Blender; the C++ build has %d, %d"
          % (name, len(union.data.vertices), len(union.data.polygons), vertices, triangles))
    # Exact normals as custom split normals: each corner's normal is its sphere's.
    data = union.data
    check(data.has_custom_normals and data.use_auto_smooth, "%s: no custom split normals" % name)
    data.calc_normals_split()
    loop_normals = np.empty(3 * len(data.loops))
    data.loops.foreach_get("normal", loop_normals)
    mesh, balls = operators.last_build(obj, bpy.context.scene)
    expected = scene_objects.exact_loop_normals(mesh, balls)
    worst = float(np.abs(loop_normals.reshape(-1, 3) - expected).max())
    # Blender keeps a custom normal as two 16-bit angles in its corner's normal space: about
    # 5e-4 off on these meshes. The faces' own normals are off by far more (below).
    check(worst < 2e-3, "%s: custom normals off the spheres' by %.3g" % (name, worst))
    corner_faces = np.empty(3 * len(data.polygons))
    data.polygons.foreach_get("normal", corner_faces)
    flat = float(np.abs(np.repeat(corner_faces.reshape(-1, 3), 3, axis=0) - expected).max())
    check(flat > 10 * worst, "%s: the faces' normals (%.3g off) are as close as the custom ones" % (name, flat))
    # The balls object draws every ball.
    check(len(obj.data.vertices) == len(balls) and obj.modifiers[-1].type == "NODES", "%s: balls object" % name)
    bpy.context.view_layer.objects.active = obj
    check(bpy.ops.object.ballmesh_validate() == {"FINISHED"} and obj.ballmesh.validation_passed,
          "%s: validation: %s" % (name, obj.ballmesh.validation))
    glb = os.path.join(out, os.path.basename(name) + ".glb")
    check(bpy.ops.export_scene.ballmesh_gltf(filepath=glb, **export_options) == {"FINISHED"}, "%s: export" % name)
    reference = os.path.join(out, "cli-" + os.path.basename(name) + ".glb")
    subprocess.run([cli, "convert", path, reference] + flags, check=True, stdout=subprocess.DEVNULL)
    check(open(glb, "rb").read() == open(reference, "rb").read(), "%s: exported GLB differs from ballmesh convert's" % name)
    say("%s: %d balls drawn as %s at their radii; %d vertices, %d triangles (the C++ build's), custom normals within %.1g of the spheres' (faces' %.2g), %s, "
        "exported %s (the command line's bytes with %s)" % (name, len(drawn), display.lower(), vertices, triangles, worst, flat,
                                                     obj.ballmesh.validation.split(",")[0], glb, " ".join(flags)))

# A character with colliders on its joints: the balls hang on an armature of its joints.
obj, made = imported(character)
arm = scene_objects.rig_of(obj)
check(arm is not None and arm in made, "character: no armature")
rest_balls, rig = bm.import_rig(character)
check(len(arm.data.bones) == len(rig["joints"]), "character: %d bones for %d joints" % (len(arm.data.bones), len(rig["joints"])))
check(np.array_equal(scene_objects.balls_now(obj), rest_balls), "character: the balls at rest are not the file's")
rest_triangles = obj.ballmesh.triangles
# Pose the bones as the file's walk has its joints at 0.5 s, parents first.
posed_balls, posed_rig = bm.import_rig(character, animation=0, time=0.5)
world = posed_rig["posed"]
depth = []
for k in range(len(rig["joints"])):
    d, p = 0, int(rig["parents"][k])
    while p >= 0:
        d, p = d + 1, int(rig["parents"][p])
    depth.append(d)
for k in sorted(range(len(depth)), key=lambda k: depth[k]):
    m = frames.matrix_to_blender(world[k])
    for axis in range(3):
        m[:3, axis] /= np.linalg.norm(m[:3, axis])
    arm.pose.bones[k].matrix = Matrix(m.tolist())
    bpy.context.view_layer.update()
now = scene_objects.balls_now(obj)
diagonal = float(np.linalg.norm(np.ptp(rest_balls[:, :3], axis=0)))
offset = float(np.abs(now - posed_balls).max())
moved = float(np.abs(posed_balls - rest_balls).max())
check(moved > 0.01 * diagonal, "character: the walk at 0.5 s hardly moves the balls (%.3g)" % moved)
check(offset < 1e-5 * diagonal, "character: the posed balls are %.3g from the library's posing" % offset)
bpy.context.view_layer.objects.active = obj
check(bpy.ops.object.ballmesh_remesh() == {"FINISHED"}, "character: remesh")
mesh, balls = operators.last_build(obj, bpy.context.scene)
check(np.array_equal(balls, now), "character: the remesh did not use the posed balls")
report = bm.validate(posed_balls, mesh, max_error=mesh.stats["tolerance_used"])
check(report["passed"], "character: the posed mesh fails against the library's posed balls: %s" % report["failures"])
union = obj.ballmesh.mesh_object
check(len(union.data.polygons) == mesh.triangle_count, "character: the union object is not the posed build")
glb = os.path.join(out, "character-posed.glb")
check(bpy.ops.export_scene.ballmesh_gltf(filepath=glb) == {"FINISHED"}, "character: export")
say("character: armature with %d bones, balls moved up to %.3g by the walk at 0.5 s and within %.2g of the library's "
    "posing; remeshed %d -> %d triangles, validated (deviation %.4g of %.4g), exported %s"
    % (len(arm.data.bones), moved, offset, rest_triangles, mesh.triangle_count, report["deviation_max"],
       report["threshold"], glb))
say("all passed")

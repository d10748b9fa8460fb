# Run by Blender headless (tools/bench-vs-cycles.sh, tools/quality-vs-cycles.sh):
#   blender -b --factory-startup -noaudio --python-exit-code 1 -P wingbeat_scene.py -- \
#       --glb FILE.glb --scene SCENE.toml --frame N --width W --height H --spp S \
#       [--threads T] [--shutter S] [--repeat R] [--out FILE.png] [--mask FILE.png]
#       [--mask-of FILE.png] [--seed N]
#
# Builds in Cycles the frame wingbeat renders (docs/performance.md, "Versus
# Cycles"): the exported birds and camera (`wingbeat export`), the scene's
# sun, gradient sky and checker ground, direct light only, box filter, and
# renders it. Prints one line
#   cycles: {"seconds": ..., "spp": ..., "iou": ...}
# seconds: the fastest of --repeat calls of bpy.ops.render.render (scene sync,
# BVH build, render; not the file write); cpu_seconds: that call's CPU time. --out saves the last render as
# 8-bit sRGB PNG or float linear EXR; --mask renders the birds alone (ground hidden, transparent
# film) and saves their coverage as the PNG's alpha; --mask-of compares that
# mask with another one (wingbeat's) and prints their IoU (alpha >= 0.5).
# --seed: Cycles' sampling seed (a converged reference takes another one).
import argparse
import json
import math
import sys
import time
import tomllib

import numpy

# Blender 3.4's glTF importer still uses numpy.bool, which numpy 1.24 removed.
if not hasattr(numpy, "bool") or numpy.bool is not bool:
    numpy.bool = bool

import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402

# wingbeat's defaults (src/scene/scene_desc.h) for keys a scene leaves out.
SUN = {"intensity": 3.0, "color": [1.0, 0.95, 0.9], "angular_diameter": 2.0}
SKY = {"kind": "gradient", "zenith": [0.25, 0.45, 0.85], "horizon": [0.8, 0.85, 0.9],
       "intensity": 1.0}
GROUND = {"kind": "checker", "height": 0.0, "color": [0.5, 0.5, 0.5],
          "color2": [0.35, 0.35, 0.35], "checker_size": 1.0}


def parse_args():
    p = argparse.ArgumentParser()
    p.add_argument("--glb", required=True)
    p.add_argument("--scene", required=True)
    p.add_argument("--frame", type=int, required=True)
    p.add_argument("--width", type=int, required=True)
    p.add_argument("--height", type=int, required=True)
    p.add_argument("--spp", type=int, default=16)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--shutter", type=float, default=0.0)
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--out")
    p.add_argument("--mask")
    p.add_argument("--mask-of")
    p.add_argument("--seed", type=int, default=0)
    return p.parse_args(sys.argv[sys.argv.index("--") + 1:])


def table(scene, name, defaults):
    t = dict(defaults)
    t.update(scene.get(name, {}))
    return t


def sky_world(sky, ground):
    """Environment::sky_radiance: horizon + (zenith - horizon)·sqrt(dir.y) above
    the horizon, below it the mean ground lit by sun and sky (a constant)."""
    world = bpy.data.worlds.new("wingbeat sky")
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputWorld")
    bg = nodes.new("ShaderNodeBackground")
    links.new(bg.outputs[0], out.inputs[0])
    if sky["kind"] == "none":
        bg.inputs["Color"].default_value = (0, 0, 0, 1)
        return world, None
    k = sky["intensity"]
    zen = [c * k for c in sky["zenith"]]
    hor = [c * k for c in sky["horizon"]]
    coord = nodes.new("ShaderNodeTexCoord")  # Generated: the view direction in the world
    sep = nodes.new("ShaderNodeSeparateXYZ")
    links.new(coord.outputs["Generated"], sep.inputs[0])
    clamp = nodes.new("ShaderNodeMath")  # max(z, 0); Blender's z is wingbeat's y
    clamp.operation = "MAXIMUM"
    clamp.inputs[1].default_value = 0.0
    links.new(sep.outputs["Z"], clamp.inputs[0])
    root = nodes.new("ShaderNodeMath")
    root.operation = "SQRT"
    links.new(clamp.outputs[0], root.inputs[0])
    mix = nodes.new("ShaderNodeMixRGB")  # horizon + (zenith - horizon)·t
    mix.blend_type = "MIX"
    links.new(root.outputs[0], mix.inputs["Fac"])
    mix.inputs["Color1"].default_value = (*hor, 1)
    mix.inputs["Color2"].default_value = (*zen, 1)
    below = nodes.new("ShaderNodeMixRGB")  # z < 0: the constant below the horizon
    below.blend_type = "MIX"
    less = nodes.new("ShaderNodeMath")
    less.operation = "LESS_THAN"
    less.inputs[1].default_value = 0.0
    links.new(sep.outputs["Z"], less.inputs[0])
    links.new(less.outputs[0], below.inputs["Fac"])
    links.new(mix.outputs[0], below.inputs["Color1"])
    links.new(below.outputs[0], bg.inputs["Color"])
    return world, below


def below_horizon(sun, sun_dir_y, sky, ground):
    albedo = ([0.5 * (a + b) for a, b in zip(ground["color"], ground["color2"])]
              if ground["kind"] == "checker" else ground["color"])
    k = sky["intensity"]
    e_sun = [c * sun["intensity"] * max(0.0, sun_dir_y) for c in sun["color"]]
    e_sky = [math.pi * 0.5 * k * (z + h) for z, h in zip(sky["zenith"], sky["horizon"])]
    return [a * (s + q) / math.pi for a, s, q in zip(albedo, e_sun, e_sky)]


def checker_ground(ground, camera_obj):
    """The ground plane: wingbeat's is infinite; a 20 km square under the camera
    reaches as far as the horizon shows. Cells of checker_size metres, coloured
    by the parity of floor(x/size) + floor(z/size) in wingbeat's axes, where
    Blender's (x, y) is wingbeat's (x, -z)."""
    if ground["kind"] == "none":
        return None
    cx, cy = camera_obj.matrix_world.translation[0], camera_obj.matrix_world.translation[1]
    bpy.ops.mesh.primitive_plane_add(size=20000, location=(cx, cy, ground["height"]))
    plane = bpy.context.active_object
    plane.name = "ground"
    mat = bpy.data.materials.new("ground")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")  # wingbeat's ground is Lambertian
    links.new(diffuse.outputs[0], out.inputs[0])
    if ground["kind"] == "checker":
        geo = nodes.new("ShaderNodeNewGeometry")
        scale = nodes.new("ShaderNodeVectorMath")
        scale.operation = "MULTIPLY"
        s = 1.0 / ground["checker_size"]
        scale.inputs[1].default_value = (s, -s, 1.0)
        links.new(geo.outputs["Position"], scale.inputs[0])
        checker = nodes.new("ShaderNodeTexChecker")
        checker.inputs["Scale"].default_value = 1.0
        # Blender's checker is Color1 where floor(x) + floor(y) is odd (z = 0):
        # wingbeat's color2.
        checker.inputs["Color1"].default_value = (*ground["color2"], 1)
        checker.inputs["Color2"].default_value = (*ground["color"], 1)
        links.new(scale.outputs[0], checker.inputs["Vector"])
        links.new(checker.outputs["Color"], diffuse.inputs["Color"])
    else:
        diffuse.inputs["Color"].default_value = (*ground["color"], 1)
    plane.data.materials.append(mat)
    return plane


def settings(scene, a, spp, shutter):
    """Each wingbeat setting and its Cycles counterpart (docs/performance.md)."""
    r = scene.render
    c = scene.cycles
    scene.render.engine = "CYCLES"
    c.device = "CPU"
    r.resolution_x, r.resolution_y, r.resolution_percentage = a.width, a.height, 100
    r.threads_mode, r.threads = "FIXED", a.threads
    c.samples = spp
    c.use_adaptive_sampling = False  # wingbeat: every pixel gets spp samples
    c.use_denoising = False
    c.seed = a.seed
    # Direct light only: wingbeat traces one sun and one sky shadow ray per
    # hit and never bounces.
    c.max_bounces = 0
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = 0
    c.volume_bounces = c.transparent_max_bounces = 0
    c.caustics_reflective = c.caustics_refractive = False
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    # Box filter over one pixel, as wingbeat's film.
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    r.film_transparent = False
    # sRGB out, no tone curve: wingbeat's PNG is the sRGB transfer of its linear values.
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    scene.display_settings.display_device = "sRGB"
    # Shutter centred on the frame, open for `shutter` of a frame, as wingbeat's.
    r.use_motion_blur = shutter > 0
    if shutter > 0:
        r.motion_blur_shutter = shutter
        c.motion_blur_position = "CENTER"
    r.use_persistent_data = False


def timed_render(repeat):
    """The fastest render call's wall seconds, and its CPU seconds (all threads)."""
    best, cpu = math.inf, math.inf
    for _ in range(max(1, repeat)):
        t0, c0 = time.perf_counter(), time.process_time()
        bpy.ops.render.render()
        wall = time.perf_counter() - t0
        if wall < best:
            best, cpu = wall, time.process_time() - c0
    return best, cpu


def save_render(path, rgba):
    """FILE.png: 8-bit sRGB; FILE.exr: float, scene-linear (as wingbeat's EXR)."""
    s = bpy.context.scene.render.image_settings
    if path.endswith(".exr"):
        s.file_format = "OPEN_EXR"
        s.color_depth = "32"
        s.exr_codec = "ZIP"
    else:
        s.file_format = "PNG"
        s.color_depth = "8"
        s.compression = 15
    s.color_mode = "RGBA" if rgba else "RGB"
    bpy.data.images["Render Result"].save_render(path)


def alpha_of(path):
    img = bpy.data.images.load(path, check_existing=False)
    px = numpy.array(img.pixels[:], dtype=numpy.float32).reshape(img.size[1], img.size[0], 4)
    bpy.data.images.remove(img)
    return px[:, :, 3]


def main():
    a = parse_args()
    wb = tomllib.load(open(a.scene, "rb"))
    fps = float(wb.get("clip", {}).get("fps", 24))
    sun, sky, ground = table(wb, "sun", SUN), table(wb, "sky", SKY), table(wb, "ground", GROUND)

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    # The importer puts a key at time t on frame t·fps of the scene's rate.
    scene.render.fps = round(fps)
    scene.render.fps_base = round(fps) / fps
    bpy.ops.import_scene.gltf(filepath=a.glb)
    t = (a.frame - 1) / fps  # wingbeat's frame k is at time (k - 1)/fps
    f = t * scene.render.fps / scene.render.fps_base
    whole = math.floor(f + 1e-9)
    scene.frame_set(whole, subframe=max(0.0, f - whole))

    camera = next(o for o in scene.objects if o.type == "CAMERA")
    scene.camera = camera
    camera.data.clip_start = 0.05  # the export's znear; wingbeat's far plane is infinite
    camera.data.clip_end = 1e5

    # The sun: the export's direction; strength is irradiance in W/m² in
    # Blender as in wingbeat, so the intensity times the colour carries over.
    light = next(o for o in scene.objects if o.type == "LIGHT")
    light.data.energy = sun["intensity"]
    light.data.color = sun["color"]
    light.data.angle = math.radians(sun["angular_diameter"])
    light.data.cycles.cast_shadow = True
    sun_dir_y = (light.matrix_world.to_3x3() @ Vector((0, 0, 1)))[2]  # lights shine down -Z

    world, below = sky_world(sky, ground)
    if below is not None:
        below.inputs["Color2"].default_value = (*below_horizon(sun, sun_dir_y, sky, ground), 1)
    scene.world = world
    plane = checker_ground(ground, camera)

    spp = a.spp
    settings(scene, a, spp, a.shutter)
    seconds, cpu_seconds = timed_render(a.repeat)
    result = {"seconds": seconds, "cpu_seconds": cpu_seconds, "spp": spp, "width": a.width, "height": a.height,
              "threads": a.threads, "shutter": a.shutter, "blender": bpy.app.version_string}
    if a.out:
        save_render(a.out, rgba=False)

    if a.mask:  # the birds alone: coverage in alpha
        if plane is not None:
            plane.hide_render = True
        scene.render.film_transparent = True
        scene.cycles.samples = 16
        bpy.ops.render.render()
        save_render(a.mask, rgba=True)
        if a.mask_of:
            ours = alpha_of(a.mask) >= 0.5
            theirs = alpha_of(a.mask_of) >= 0.5
            if ours.shape != theirs.shape:
                sys.exit(f"mask sizes differ: {ours.shape} and {theirs.shape}")
            union = numpy.logical_or(ours, theirs).sum()
            result["iou"] = float(numpy.logical_and(ours, theirs).sum() / union) if union else 0.0
            result["mask_pixels"] = [int(ours.sum()), int(theirs.sum())]
    print("cycles: " + json.dumps(result), flush=True)


main()

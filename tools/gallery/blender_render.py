# Renders a wingbeat export in Blender (Cycles on the CPU: headless Blender has
# no OpenGL, so EEVEE cannot run) through the exported camera at one time, for
# the README's side-by-side with wingbeat's own frame (tools/make-gallery.sh):
#   blender -b --factory-startup -noaudio --python-exit-code 1 -P blender_render.py -- \
#       FLIGHT.glb TIME_S FPS WIDTH HEIGHT SAMPLES OUT.png [alpha]
# The glTF carries the geometry, vertex colours, camera and sun; the sky is
# set here to a plain colour near wingbeat's horizon, so the two differ in
# lighting models, not in where anything is. With `alpha` the film is
# transparent and there is no ground: the PNG's alpha is the silhouette
# (tests/gltf/silhouette_iou.py compares it with wingbeat's).
import sys

import numpy

if not hasattr(numpy, "bool") or numpy.bool is not bool:  # Blender 3.4's importer needs it
    numpy.bool = bool

import bpy  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:]
glb, time_s, fps, width, height, samples, out = args[:7]
alpha = args[7:8] == ["alpha"]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
fps = float(fps)
scene.render.fps = round(fps)
scene.render.fps_base = round(fps) / fps
bpy.ops.import_scene.gltf(filepath=glb)
# The importer puts a key at time t on frame t·fps.
f = float(time_s) * scene.render.fps / scene.render.fps_base
scene.frame_set(int(f), subframe=f - int(f))
cameras = [o for o in scene.objects if o.type == "CAMERA"]
if not cameras:
    sys.exit("the export has no camera (exported with --no-camera?)")
scene.camera = cameras[0]
# Routes are drawn lines in wingbeat only when asked: hide them here.
for o in scene.objects:
    if o.name.endswith(".route"):
        o.hide_render = True
# The exported sun's intensity is wingbeat's relative value; in Blender's
# units a strength of a few W/m² lights albedo-0.5 feathers as wingbeat does.
for o in scene.objects:
    if o.type == "LIGHT" and o.data.type == "SUN":
        o.data.energy = 4.0
        o.data.angle = 0.035  # 2°, wingbeat's default sun
world = bpy.data.worlds.new("sky")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.6, 0.7, 0.85, 1)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.8
scene.world = world
if alpha:
    scene.render.film_transparent = True
else:
    # A ground plane like wingbeat's (y = 0 in glTF, z = 0 in Blender).
    bpy.ops.mesh.primitive_plane_add(size=400, location=(0, 0, 0))
    ground = bpy.context.active_object
    mat = bpy.data.materials.new("ground")
    mat.use_nodes = True
    mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.3, 0.38, 0.22, 1)
    ground.data.materials.append(mat)
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = int(samples)
scene.cycles.use_denoising = False
scene.render.resolution_x = int(width)
scene.render.resolution_y = int(height)
scene.render.resolution_percentage = 100
# Plain sRGB out, as wingbeat writes PNGs (Blender's default Filmic greys the sky).
scene.view_settings.view_transform = "Standard"
scene.render.image_settings.file_format = "PNG"
if alpha:
    scene.render.image_settings.color_mode = "RGBA"
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
print("rendered", out)

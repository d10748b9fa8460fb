#include "gltf/web_page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "gltf/three_sources.h"
#include "util/html_text.h"

namespace wingbeat::gltf {

namespace {

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const auto at = [&](std::size_t k) {
      return k < bytes.size() ? static_cast<unsigned>(static_cast<unsigned char>(bytes[k])) : 0u;
    };
    const unsigned v = at(i) << 16 | at(i + 1) << 8 | at(i + 2);
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

// three.js's modules import each other by relative path, which a module made
// from a blob: URL cannot resolve; each such import becomes a bare name that
// the page's import map points at the right blob.
std::string rename_import(std::string source, std::string_view from, std::string_view to) {
  const std::size_t at = source.find(from);
  if (at == std::string::npos)
    throw std::runtime_error("three.js: no import of " + std::string(from) +
                             " where wingbeat expects one (another three.js version?)");
  for (std::size_t p = at; p != std::string::npos; p = source.find(from, p + to.size()))
    source.replace(p, from.size(), to);
  return source;
}

void replace_all(std::string& s, std::string_view from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
}

std::string css_color(const glm::dvec3& linear) {
  // The sRGB transfer (IEC 61966-2-1) so the page's background is the
  // scene's horizon colour as wingbeat's own PNGs show it.
  const auto srgb = [](double c) {
    c = std::clamp(c, 0.0, 1.0);
    const double v = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
    return static_cast<int>(std::lround(v * 255));
  };
  char buf[32];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", srgb(linear.r), srgb(linear.g), srgb(linear.b));
  return buf;
}

constexpr std::string_view kTemplate = R"HTML(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="generator" content="wingbeat @VERSION@, three.js @THREE@">
<title>@TITLE@</title>
<style>
html, body { margin: 0; height: 100%; overflow: hidden; background: @BG@; }
canvas { display: block; }
#ui { position: fixed; left: 0; right: 0; bottom: 0; display: flex; gap: 8px; align-items: center;
      padding: 6px 10px; background: rgba(0, 0, 0, 0.45); color: #fff; font: 13px sans-serif; }
#ui input { flex: 1; }
#ui.hidden { display: none; }
</style>
</head>
<body>
<div id="ui"><button id="play">pause</button>
<input id="time" type="range" min="@START@" max="@END@" step="0.001" value="0">
<span id="label">0.000 s</span></div>
<script id="glb" type="application/octet-stream">@GLB@</script>
<script id="three-core" type="application/octet-stream">@CORE@</script>
<script id="three" type="application/octet-stream">@MODULE@</script>
<script id="three-bgu" type="application/octet-stream">@BGU@</script>
<script id="three-skeleton" type="application/octet-stream">@SKELETON@</script>
<script id="three-gltf" type="application/octet-stream">@LOADER@</script>
<script id="app" type="text/plain">
import * as THREE from 'three';
import { GLTFLoader } from 'three/loaders/GLTFLoader';

const bytes = (id) => Uint8Array.from(atob(document.getElementById(id).textContent), (c) => c.charCodeAt(0));
const start = @START@, end = @END@;
const params = new URLSearchParams(location.hash.slice(1));
let time = Math.min(Math.max(Number(params.get('t') ?? start) || start, start), end);
let playing = !params.has('t');
if (params.has('noui')) document.getElementById('ui').classList.add('hidden');

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(innerWidth, innerHeight);
document.body.prepend(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color('@BG@');
// The sky's light from above, the ground's from below: the exported sun alone
// leaves the shaded side black.
scene.add(new THREE.HemisphereLight(0xdde8ff, 0x595959, 1.5));

new GLTFLoader().parse(bytes('glb').buffer, '', (gltf) => {
  scene.add(gltf.scene);
  let camera = gltf.cameras[0];
  if (!camera) {  // exported with --no-camera: frame everything from the side
    const box = new THREE.Box3().setFromObject(gltf.scene);
    const c = box.getCenter(new THREE.Vector3()), r = box.getSize(new THREE.Vector3()).length();
    camera = new THREE.PerspectiveCamera(40, innerWidth / innerHeight, 0.05, 100 * r);
    camera.position.set(c.x, c.y + 0.2 * r, c.z + 1.2 * r);
    camera.lookAt(c);
    scene.add(camera);
  }
  const mixer = new THREE.AnimationMixer(gltf.scene);
  for (const clip of gltf.animations) mixer.clipAction(clip).play();
  const slider = document.getElementById('time'), label = document.getElementById('label');
  const button = document.getElementById('play');
  const show = () => {
    mixer.setTime(time);
    slider.value = time;
    label.textContent = time.toFixed(3) + ' s';
    camera.aspect = innerWidth / innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(innerWidth, innerHeight);
    renderer.render(scene, camera);
  };
  slider.addEventListener('input', () => { time = Number(slider.value); playing = false; button.textContent = 'play'; show(); });
  button.addEventListener('click', () => { playing = !playing; button.textContent = playing ? 'pause' : 'play'; });
  button.textContent = playing ? 'pause' : 'play';
  let last = performance.now();
  const tick = (now) => {
    if (playing) time = end > start ? start + (time - start + (now - last) / 1000) % (end - start) : start;
    last = now;
    show();
    requestAnimationFrame(tick);
  };
  show();
  document.title += ' (ready)';
  requestAnimationFrame(tick);
}, (error) => { document.body.textContent = 'wingbeat: this page could not load its glTF: ' + error; });
</script>
<script>
// Each inlined module becomes a blob: URL; an import map names them before
// the first module loads.
const blob = (id) => URL.createObjectURL(new Blob(
    [Uint8Array.from(atob(document.getElementById(id).textContent), (c) => c.charCodeAt(0))],
    { type: 'text/javascript' }));
const map = document.createElement('script');
map.type = 'importmap';
map.textContent = JSON.stringify({ imports: {
  'three/core': blob('three-core'), 'three': blob('three'),
  'three/utils/BufferGeometryUtils': blob('three-bgu'),
  'three/utils/SkeletonUtils': blob('three-skeleton'),
  'three/loaders/GLTFLoader': blob('three-gltf') } });
document.head.appendChild(map);
const app = document.createElement('script');
app.type = 'module';
app.textContent = document.getElementById('app').textContent;
document.body.appendChild(app);
</script>
</body>
</html>
)HTML";

}  // namespace

std::string web_page(const std::vector<unsigned char>& glb, const WebPageDesc& desc) {
  const ThreeSources& three = three_sources();
  const std::string module =
      rename_import(std::string(three.module), "from './three.core.js'", "from 'three/core'");
  const std::string loader = rename_import(
      rename_import(std::string(three.gltf_loader), "from '../utils/BufferGeometryUtils.js'",
                    "from 'three/utils/BufferGeometryUtils'"),
      "from '../utils/SkeletonUtils.js'", "from 'three/utils/SkeletonUtils'");
  char start[32], end[32];
  std::snprintf(start, sizeof start, "%.6f", desc.start_s);
  std::snprintf(end, sizeof end, "%.6f", std::max(desc.start_s, desc.end_s));

  std::string page(kTemplate);
  replace_all(page, "@VERSION@", WINGBEAT_VERSION);
  replace_all(page, "@THREE@", util::html_escape(three.version));
  replace_all(page, "@TITLE@", util::html_escape(desc.title));
  replace_all(page, "@BG@", css_color(desc.background));
  replace_all(page, "@START@", start);
  replace_all(page, "@END@", end);
  // Base64 last: the substitutions above must not scan megabytes of it.
  replace_all(page, "@CORE@", base64(three.core));
  replace_all(page, "@MODULE@", base64(module));
  replace_all(page, "@BGU@", base64(three.buffer_geometry_utils));
  replace_all(page, "@SKELETON@", base64(three.skeleton_utils));
  replace_all(page, "@LOADER@", base64(loader));
  replace_all(page, "@GLB@",
              base64(std::string_view(reinterpret_cast<const char*>(glb.data()), glb.size())));
  return page;
}

}  // namespace wingbeat::gltf

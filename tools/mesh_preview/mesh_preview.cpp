// Throwaway preview of the procedural bird meshes (not part of the build):
// a z-buffer rasteriser with Lambert shading from the vertex colours.
//
// Writes out/mesh_preview/<species>.png: rows = views (top, front, 3/4 from
// front-left-above, 3/4 from behind-below), columns = poses (see kPoses).
// And <species>_wrist.png / <species>_shoulder.png: close-ups of the left
// joint, rows = poses, columns = view directions. Back faces are painted
// magenta: in a world of closed meshes, a visible back face is a hole.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

#include "geometry/bird_mesh.h"
#include "motion/species.h"
#include "motion/wingbeat.h"

using namespace wingbeat;
using glm::vec3;

struct PoseDeg {
  float arm1_flap, arm2_flap, arm1_sweep, arm2_sweep;
};
const std::vector<PoseDeg> kPoses = {
    {0, 0, 0, 0},   {-60, 0, 0, 0},   {40, 0, 0, 0}, {0, -80, 0, 0},
    {55, 50, 0, 0}, {-60, -80, 0, 0}, {0, 0, 1, -5}, {0, 0, -1, 2},
};

struct Tri {
  vec3 p[3], n[3], c[3];
};

// All triangles of the bird in body space for one pose.
std::vector<Tri> posed(const geometry::BirdModel& m, const motion::Rig& rig, const PoseDeg& p) {
  const double d = 3.14159265358979 / 180;
  std::array<motion::RigidTransform, motion::kPartCount> w;
  auto child = [&](motion::Part part, const glm::dquat& q) {
    const int i = motion::index(part);
    w[i] = w[motion::index(motion::part_parent(part))] * motion::RigidTransform{q, rig.pivot[i]};
  };
  w[0] = {};
  child(motion::Part::Head, {1, 0, 0, 0});
  child(motion::Part::Tail, {1, 0, 0, 0});
  const glm::dquat a1 = motion::joint_rotation(p.arm1_flap * d, p.arm1_sweep * d, true);
  const glm::dquat a2 = motion::joint_rotation(p.arm2_flap * d, p.arm2_sweep * d, true);
  auto mirror = [](const glm::dquat& q) { return glm::dquat(q.w, q.x, -q.y, -q.z); };
  child(motion::Part::LeftArm1, a1);
  child(motion::Part::LeftArm2, a2);
  child(motion::Part::RightArm1, mirror(a1));
  child(motion::Part::RightArm2, mirror(a2));
  std::vector<Tri> out;
  for (int i = 0; i < motion::kPartCount; ++i) {
    const geometry::Mesh& mesh = m.parts[i];
    for (const glm::uvec3& t : mesh.triangles) {
      Tri tri;
      for (int k = 0; k < 3; ++k) {
        const unsigned v = t[k];
        tri.p[k] = vec3(w[i].apply(glm::dvec3(mesh.positions[v])));
        tri.n[k] = vec3(w[i].rotation * glm::dvec3(mesh.normals[v]));
        tri.c[k] = mesh.colors[v];
      }
      out.push_back(tri);
    }
  }
  return out;
}

struct Image {
  int w, h;
  std::vector<vec3> rgb;
  Image(int w_, int h_) : w(w_), h(h_), rgb(w_ * h_, vec3(0)) {}
};

struct View {
  vec3 dir;  // camera looks along this
  vec3 up;
};

// Orthographic render of tris into a cell of img, centred on `centre`,
// `extent` metres across the cell's width.
void render(Image& img, int x0, int y0, int cw, int ch, const std::vector<Tri>& tris, View v,
            vec3 centre, float extent) {
  const int ss = 2;  // supersampling
  const int W = cw * ss, H = ch * ss;
  const vec3 f = glm::normalize(v.dir);
  const vec3 r = glm::normalize(glm::cross(f, v.up));
  const vec3 u = glm::cross(r, f);
  const float scale = static_cast<float>(W) / extent;
  std::vector<float> depth(W * H, 1e30f);
  std::vector<vec3> col(W * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      col[y * W + x] = glm::mix(vec3(0.55f, 0.7f, 0.9f), vec3(0.85f, 0.9f, 0.95f),
                                static_cast<float>(y) / static_cast<float>(H));
  const vec3 light = glm::normalize(vec3(0.4f, 1.0f, 0.5f));
  for (const Tri& t : tris) {
    vec3 s[3];
    for (int k = 0; k < 3; ++k) {
      const vec3 q = t.p[k] - centre;
      s[k] = {W * 0.5f + glm::dot(q, r) * scale, H * 0.5f - glm::dot(q, u) * scale, glm::dot(q, f)};
    }
    const vec3 fn = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
    const bool back = glm::dot(fn, f) > 0;
    const float area =
        (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
    if (std::abs(area) < 1e-12f) continue;
    const int xa = std::max(0, static_cast<int>(std::floor(std::min({s[0].x, s[1].x, s[2].x}))));
    const int xb = std::min(W - 1, static_cast<int>(std::ceil(std::max({s[0].x, s[1].x, s[2].x}))));
    const int ya = std::max(0, static_cast<int>(std::floor(std::min({s[0].y, s[1].y, s[2].y}))));
    const int yb = std::min(H - 1, static_cast<int>(std::ceil(std::max({s[0].y, s[1].y, s[2].y}))));
    for (int y = ya; y <= yb; ++y)
      for (int x = xa; x <= xb; ++x) {
        const float px = static_cast<float>(x) + 0.5f, py = static_cast<float>(y) + 0.5f;
        const float b0 = ((s[1].x - px) * (s[2].y - py) - (s[2].x - px) * (s[1].y - py)) / area;
        const float b1 = ((s[2].x - px) * (s[0].y - py) - (s[0].x - px) * (s[2].y - py)) / area;
        const float b2 = 1 - b0 - b1;
        if (b0 < 0 || b1 < 0 || b2 < 0) continue;
        // Back faces lose depth ties, so knife edges don't flicker magenta.
        const float z = b0 * s[0].z + b1 * s[1].z + b2 * s[2].z + (back ? 2e-4f * extent : 0.0f);
        if (z >= depth[y * W + x]) continue;
        depth[y * W + x] = z;
        if (back) {
          col[y * W + x] = vec3(1, 0, 1);
          continue;
        }
        vec3 n = glm::normalize(b0 * t.n[0] + b1 * t.n[1] + b2 * t.n[2]);
        const vec3 c = b0 * t.c[0] + b1 * t.c[1] + b2 * t.c[2];
        const float key = std::max(0.0f, glm::dot(n, light));
        const float fill = 0.5f + 0.5f * n.y;
        const float head = std::max(0.0f, -glm::dot(n, f));  // light from the camera
        col[y * W + x] = c * (0.8f * key + 0.25f * fill + 0.45f * head + 0.05f);
      }
  }
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) {
      vec3 sum(0);
      for (int j = 0; j < ss; ++j)
        for (int i = 0; i < ss; ++i) sum += col[(y * ss + j) * W + x * ss + i];
      img.rgb[(y0 + y) * img.w + x0 + x] = sum / static_cast<float>(ss * ss);
    }
}

void write(const Image& img, const std::string& path) {
  std::vector<unsigned char> px(img.w * img.h * 3);
  for (int i = 0; i < img.w * img.h; ++i)
    for (int k = 0; k < 3; ++k) {
      const float v = std::clamp(img.rgb[i][k], 0.0f, 1.0f);
      const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
      px[i * 3 + k] = static_cast<unsigned char>(std::lround(s * 255));
    }
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(img.w, img.h, 3, OIIO::TypeDesc::UINT8);
  out->open(path, spec);
  out->write_image(OIIO::TypeDesc::UINT8, px.data());
  out->close();
}

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "out/mesh_preview";
  std::filesystem::create_directories(dir);
  const std::vector<View> views = {
      {{0, -1, 0}, {0, 0, 1}},               // top, beak up
      {{0, 0, -1}, {0, 1, 0}},               // front
      {{-0.6f, -0.45f, -0.65f}, {0, 1, 0}},  // 3/4 from front-left-above
      {{-0.55f, 0.4f, 0.75f}, {0, 1, 0}},    // 3/4 from behind-below
  };
  for (const motion::Species& sp : motion::species_presets()) {
    const geometry::BirdModel model = geometry::build_bird(sp);
    size_t tris = 0;
    for (const auto& m : model.parts) tris += m.triangles.size();
    std::printf("%s: %zu triangles\n", sp.name.c_str(), tris);
    const int cw = 300, ch = 220;
    Image img(cw * static_cast<int>(kPoses.size()), ch * static_cast<int>(views.size()));
    for (size_t p = 0; p < kPoses.size(); ++p) {
      const auto t = posed(model, sp.rig, kPoses[p]);
      for (size_t v = 0; v < views.size(); ++v)
        render(img, static_cast<int>(p) * cw, static_cast<int>(v) * ch, cw, ch, t, views[v],
               vec3(0, 0, 0), static_cast<float>(sp.span_m) * 1.1f);
    }
    write(img, dir + "/" + sp.name + ".png");

    // Large views: top flat, 3/4 flat, 3/4 downstroke, below flat.
    {
      const int hw = 800, hh = 560;
      Image hero(hw * 2, hh * 2);
      const PoseDeg cruise{10, -5, 0, 0}, down{-40, -30, 0, 0};
      render(hero, 0, 0, hw, hh, posed(model, sp.rig, kPoses[0]), views[0], vec3(0),
             static_cast<float>(sp.span_m) * 1.05f);
      render(hero, hw, 0, hw, hh, posed(model, sp.rig, cruise), views[2], vec3(0),
             static_cast<float>(sp.span_m) * 1.0f);
      render(hero, 0, hh, hw, hh, posed(model, sp.rig, down), {{-0.8f, -0.2f, -0.55f}, {0, 1, 0}},
             vec3(0), static_cast<float>(sp.span_m) * 0.8f);
      render(hero, hw, hh, hw, hh, posed(model, sp.rig, kPoses[0]), {{0, 1, 0}, {0, 0, 1}}, vec3(0),
             static_cast<float>(sp.span_m) * 1.05f);
      write(hero, dir + "/" + sp.name + "_hero.png");
    }

    // Close-ups of the left wrist and shoulder.
    const std::vector<View> near = {
        {{-0.3f, -0.7f, -0.6f}, {0, 1, 0}},
        {{-0.3f, -0.7f, 0.6f}, {0, 1, 0}},
        {{-0.3f, 0.7f, -0.6f}, {0, 1, 0}},
        {{-0.3f, 0.7f, 0.6f}, {0, 1, 0}},
        {{0, -1, 0}, {0, 0, 1}},
    };
    const float chord = static_cast<float>(sp.span_m * sp.span_m / sp.aspect_ratio / sp.span_m);
    // Very close to the wrist, in the poses most likely to open it.
    {
      const std::vector<PoseDeg> hard = {{0, -80, 0, 0}, {0, 50, 0, 0}, {-60, -80, 0, 0},
                                         {0, 0, 1, -5},  {0, 0, -1, 2}, {-30, -40, 0, -2.5f}};
      Image z(cw * 4, ch * static_cast<int>(hard.size()));
      for (size_t p = 0; p < hard.size(); ++p) {
        const auto t = posed(model, sp.rig, hard[p]);
        const double d = 3.14159265358979 / 180;
        const glm::dvec3 sh = sp.rig.pivot[motion::index(motion::Part::LeftArm1)];
        const glm::dquat a1 =
            motion::joint_rotation(hard[p].arm1_flap * d, hard[p].arm1_sweep * d, true);
        const vec3 centre(sh + a1 * sp.rig.pivot[motion::index(motion::Part::LeftArm2)]);
        for (size_t v = 0; v < 4; ++v)
          render(z, static_cast<int>(v) * cw, static_cast<int>(p) * ch, cw, ch, t, near[v], centre,
                 chord * 0.9f);
      }
      write(z, dir + "/" + sp.name + "_wrist_zoom.png");
    }
    for (int joint = 0; joint < 2; ++joint) {
      Image c(cw * static_cast<int>(near.size()), ch * static_cast<int>(kPoses.size()));
      for (size_t p = 0; p < kPoses.size(); ++p) {
        const auto t = posed(model, sp.rig, kPoses[p]);
        // Joint position: shoulder pivot, or wrist through the posed arm1.
        const double d = 3.14159265358979 / 180;
        const glm::dvec3 sh = sp.rig.pivot[motion::index(motion::Part::LeftArm1)];
        const glm::dquat a1 =
            motion::joint_rotation(kPoses[p].arm1_flap * d, kPoses[p].arm1_sweep * d, true);
        const glm::dvec3 wr = sh + a1 * sp.rig.pivot[motion::index(motion::Part::LeftArm2)];
        const vec3 centre = vec3(joint == 0 ? wr : sh);
        for (size_t v = 0; v < near.size(); ++v)
          render(c, static_cast<int>(v) * cw, static_cast<int>(p) * ch, cw, ch, t, near[v], centre,
                 chord * 2.5f);
      }
      write(c, dir + "/" + sp.name + (joint == 0 ? "_wrist.png" : "_shoulder.png"));
    }
  }
}

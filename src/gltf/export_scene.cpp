#include "gltf/export_scene.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "geometry/bird_mesh.h"
#include "geometry/skin.h"
#include "gltf/buffer_builder.h"

namespace wingbeat::gltf {

namespace {

using motion::Part;

// A route is drawn as this many straight pieces per cubic segment: at the
// radii of the presets' routes the chord error stays under a centimetre.
constexpr int kRoutePiecesPerSegment = 48;

// One node's local transform at every sample time.
struct Track {
  int node = 0;
  std::vector<glm::dvec3> translation;
  std::vector<glm::dquat> rotation;
};

std::vector<double> vec(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}
// glTF stores quaternions as (x, y, z, w).
std::vector<double> vec(const glm::dquat& q) {
  return {q.x, q.y, q.z, q.w};
}

int add_node(tinygltf::Model& m, std::string name) {
  tinygltf::Node n;
  n.name = std::move(name);
  m.nodes.push_back(std::move(n));
  return static_cast<int>(m.nodes.size() - 1);
}

int add_material(tinygltf::Model& m, std::string name, const glm::vec3& color, double roughness) {
  tinygltf::Material mat;
  mat.name = std::move(name);
  mat.pbrMetallicRoughness.baseColorFactor = {color.r, color.g, color.b, 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = roughness;
  m.materials.push_back(std::move(mat));
  return static_cast<int>(m.materials.size() - 1);
}

// The mesh's baseColorTexture as the file had it (its encoded bytes in a
// buffer view), with TEXCOORD_0 on the primitive; -1 and nothing added for
// a mesh without one.
int add_texture(tinygltf::Model& m, BufferBuilder& buf, const geometry::Mesh& mesh,
                tinygltf::Primitive& prim) {
  if (!mesh.base_color || mesh.uvs.size() != mesh.positions.size() ||
      mesh.base_color->encoded.empty())
    return -1;
  const geometry::Texture& tex = *mesh.base_color;
  prim.attributes["TEXCOORD_0"] = buf.add_floats(
      std::span(reinterpret_cast<const float*>(mesh.uvs.data()), mesh.uvs.size() * 2),
      TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  tinygltf::Image image;
  image.mimeType = tex.mime_type;
  image.bufferView = buf.add_bytes(tex.encoded);
  m.images.push_back(std::move(image));
  tinygltf::Sampler sampler;
  const auto gl = [](geometry::Wrap w) {
    return w == geometry::Wrap::ClampToEdge      ? TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE
           : w == geometry::Wrap::MirroredRepeat ? TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT
                                                 : TINYGLTF_TEXTURE_WRAP_REPEAT;
  };
  sampler.wrapS = gl(tex.wrap_s);
  sampler.wrapT = gl(tex.wrap_t);
  m.samplers.push_back(std::move(sampler));
  tinygltf::Texture texture;
  texture.source = static_cast<int>(m.images.size() - 1);
  texture.sampler = static_cast<int>(m.samplers.size() - 1);
  m.textures.push_back(std::move(texture));
  return static_cast<int>(m.textures.size() - 1);
}

void use_texture(tinygltf::Model& m, int material, int texture) {
  if (texture >= 0)
    m.materials[static_cast<size_t>(material)].pbrMetallicRoughness.baseColorTexture.index =
        texture;
}

tinygltf::Primitive part_primitive(tinygltf::Model& m, BufferBuilder& buf, const std::string& name,
                                   const geometry::Mesh& mesh, const geometry::Material& look) {
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = buf.add_vec3(mesh.positions, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  prim.attributes["NORMAL"] = buf.add_vec3(mesh.normals, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  // The plumage is linear albedo per vertex: COLOR_0 multiplies a white base
  // colour (glTF §3.9.2), so importers show the species' pattern.
  prim.attributes["COLOR_0"] = buf.add_vec3(mesh.colors, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  prim.indices = buf.add_triangles(mesh.triangles);
  prim.material = add_material(m, name, glm::vec3(1), look.roughness);
  use_texture(m, prim.material, add_texture(m, buf, mesh, prim));
  return prim;
}

int add_part_mesh(tinygltf::Model& m, BufferBuilder& buf, const std::string& name,
                  const geometry::Mesh& mesh, const geometry::Material& look) {
  tinygltf::Mesh gm;
  gm.name = name;
  gm.primitives.push_back(part_primitive(m, buf, name, mesh, look));
  m.meshes.push_back(std::move(gm));
  return static_cast<int>(m.meshes.size() - 1);
}

// One mesh for a prop file: a primitive per piece, each with its material
// (vertex colours over a white base, as for the birds).
int add_prop_mesh(tinygltf::Model& m, BufferBuilder& buf, const std::string& name,
                  const geometry::PropModel& model) {
  tinygltf::Mesh gm;
  gm.name = name;
  for (size_t i = 0; i < model.pieces.size(); ++i) {
    const geometry::PropPiece& piece = model.pieces[i];
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] =
        buf.add_vec3(piece.mesh.positions, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    prim.attributes["NORMAL"] =
        buf.add_vec3(piece.mesh.normals, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    prim.attributes["COLOR_0"] =
        buf.add_vec3(piece.mesh.colors, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    prim.indices = buf.add_triangles(piece.mesh.triangles);
    prim.material =
        add_material(m, name + "." + std::to_string(i), glm::vec3(1), piece.material.roughness);
    use_texture(m, prim.material, add_texture(m, buf, piece.mesh, prim));
    gm.primitives.push_back(std::move(prim));
  }
  m.meshes.push_back(std::move(gm));
  return static_cast<int>(m.meshes.size() - 1);
}

bool mesh_is_usable(const geometry::Mesh& mesh) {
  return !mesh.positions.empty() && !mesh.triangles.empty();
}

// The tail's fans (issue 14) become morph targets when each is the closed
// tail's mesh with its vertices moved (same count, same triangles): 0 for a
// model without them (an imported bird, whose tail does not fan).
size_t fan_targets(const geometry::BirdModel& model) {
  const geometry::Mesh& closed = model.parts[static_cast<size_t>(motion::index(Part::Tail))];
  if (model.skin || !mesh_is_usable(closed)) return 0;
  for (const geometry::Mesh& fan : model.tail_fans)
    if (fan.positions.size() != closed.positions.size() ||
        fan.normals.size() != closed.normals.size() || fan.triangles != closed.triangles)
      return 0;
  return model.tail_fans.size();
}

// Target k moves the closed tail onto fan k: POSITION and NORMAL deltas
// (glTF §3.7.2.2), so weight 1 on target k alone shows exactly the mesh the
// renderer draws for that fan.
void add_fan_targets(BufferBuilder& buf, const geometry::BirdModel& model,
                     tinygltf::Primitive& prim) {
  const geometry::Mesh& closed = model.parts[static_cast<size_t>(motion::index(Part::Tail))];
  std::vector<glm::vec3> dp(closed.positions.size()), dn(closed.normals.size());
  for (size_t k = 0; k < fan_targets(model); ++k) {
    const geometry::Mesh& fan = model.tail_fans[k];
    for (size_t v = 0; v < dp.size(); ++v) dp[v] = fan.positions[v] - closed.positions[v];
    for (size_t v = 0; v < dn.size(); ++v) dn[v] = fan.normals[v] - closed.normals[v];
    prim.targets.push_back({{"POSITION", buf.add_vec3(dp, TINYGLTF_TARGET_ARRAY_BUFFER, true)},
                            {"NORMAL", buf.add_vec3(dn, TINYGLTF_TARGET_ARRAY_BUFFER, false)}});
  }
}

// A mesh's morph targets apply to all its primitives (§3.7.2.2): the
// skinned form's other parts get targets that move nothing, accessors
// without a buffer view (all zeros, §3.6.2.3), which cost no bytes.
void add_still_targets(BufferBuilder& buf, size_t vertices, size_t n, tinygltf::Primitive& prim) {
  if (n == 0) return;
  const int zero = buf.add_zeros_vec3(vertices);
  for (size_t k = 0; k < n; ++k) prim.targets.push_back({{"POSITION", zero}, {"NORMAL", zero}});
}

// The default weights (all 0: the closed tail) and the targets' names,
// which Blender gives its shape keys.
void name_fan_targets(tinygltf::Mesh& gm, const geometry::BirdModel& model) {
  const size_t n = fan_targets(model);
  if (n == 0) return;
  gm.weights.assign(n, 0.0);
  tinygltf::Value::Array names;
  for (size_t k = 0; k < n; ++k) {
    std::ostringstream name;
    name << "fan " << double(model.tail_fan_step) * double(k + 1) * 180 / std::numbers::pi
         << " deg";
    names.emplace_back(name.str());
  }
  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(std::move(names));
  gm.extras = tinygltf::Value(std::move(extras));
}

int add_route_mesh(tinygltf::Model& m, BufferBuilder& buf, const std::string& name,
                   const motion::Route& route, int material) {
  const int n = route.segment_count() * kRoutePiecesPerSegment;
  std::vector<glm::vec3> points;
  points.reserve(static_cast<size_t>(n + 1));
  for (int i = 0; i <= n; ++i) points.emplace_back(route.position(double(i) / n));
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_LINE_STRIP;
  prim.attributes["POSITION"] = buf.add_vec3(points, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  prim.material = material;
  tinygltf::Mesh gm;
  gm.name = name;
  gm.primitives.push_back(std::move(prim));
  m.meshes.push_back(std::move(gm));
  return static_cast<int>(m.meshes.size() - 1);
}

// Quaternions q and −q are one rotation; an importer slerps (or lerps) key to
// key, so each key takes the sign nearer the previous one and every step goes
// the short way.
void keep_one_hemisphere(std::vector<glm::dquat>& q) {
  for (size_t i = 1; i < q.size(); ++i)
    if (glm::dot(q[i - 1], q[i]) < 0) q[i] = -q[i];
}

// A node needs a channel only where it leaves its rest transform; parts fixed
// to their parent (head, tail) differ from it only by rounding.
bool leaves(const std::vector<glm::dvec3>& v, const glm::dvec3& rest) {
  return std::any_of(v.begin(), v.end(),
                     [&](const glm::dvec3& x) { return glm::length(x - rest) > 1e-9; });
}
bool leaves(const std::vector<glm::dquat>& v, const glm::dquat& rest) {
  return std::any_of(v.begin(), v.end(),
                     [&](const glm::dquat& q) { return 1 - std::abs(glm::dot(q, rest)) > 1e-15; });
}

void add_channel(tinygltf::Animation& anim, int input, int node, const char* path, int output) {
  tinygltf::AnimationSampler s;
  s.input = input;
  s.output = output;
  s.interpolation = "LINEAR";
  anim.samplers.push_back(std::move(s));
  tinygltf::AnimationChannel c;
  c.sampler = static_cast<int>(anim.samplers.size() - 1);
  c.target_node = node;
  c.target_path = path;
  anim.channels.push_back(std::move(c));
}

void add_channel(tinygltf::Animation& anim, BufferBuilder& buf, int input, int node,
                 const char* path, std::span<const float> values, int type) {
  add_channel(anim, input, node, path, buf.add_floats(values, type, 0, false));
}

// Gives a node its rest transform and animates whichever of translation and
// rotation leaves it.
void finish_track(tinygltf::Model& m, tinygltf::Animation& anim, BufferBuilder& buf, int input,
                  Track& track, const motion::RigidTransform& rest) {
  keep_one_hemisphere(track.rotation);
  tinygltf::Node& node = m.nodes[static_cast<size_t>(track.node)];
  node.translation = vec(rest.translation);
  if (glm::dot(rest.rotation, glm::dquat(1, 0, 0, 0)) < 1 - 1e-15)
    node.rotation = vec(glm::normalize(rest.rotation));
  if (leaves(track.translation, rest.translation)) {
    std::vector<float> v;
    v.reserve(track.translation.size() * 3);
    for (const glm::dvec3& t : track.translation)
      v.insert(v.end(), {float(t.x), float(t.y), float(t.z)});
    add_channel(anim, buf, input, track.node, "translation", v, TINYGLTF_TYPE_VEC3);
  }
  if (leaves(track.rotation, rest.rotation)) {
    std::vector<float> v;
    v.reserve(track.rotation.size() * 4);
    for (const glm::dquat& q : track.rotation) {
      const glm::quat f = glm::normalize(glm::quat(q));
      v.insert(v.end(), {f.x, f.y, f.z, f.w});
    }
    add_channel(anim, buf, input, track.node, "rotation", v, TINYGLTF_TYPE_VEC4);
  }
}

tinygltf::Value light_ref(int light) {
  tinygltf::Value::Object o;
  o["light"] = tinygltf::Value(light);
  return tinygltf::Value(std::move(o));
}

// A directional light shines down its node's −Z (KHR_lights_punctual), so
// the node's +Z points at the sun.
glm::dquat sun_rotation(const glm::dvec3& to_sun) {
  const glm::dvec3 z = glm::normalize(to_sun);
  glm::dvec3 x = glm::cross(glm::dvec3(0, 1, 0), z);
  x = glm::length(x) > 1e-9 ? glm::normalize(x) : glm::dvec3(1, 0, 0);
  const glm::dvec3 y = glm::cross(z, x);
  return glm::normalize(glm::quat_cast(glm::dmat3(x, y, z)));
}

}  // namespace

std::vector<double> sample_times(const motion::Clip& clip, const std::vector<int>& frames,
                                 int samples_per_frame) {
  std::vector<double> times;
  const int n = std::max(1, samples_per_frame);
  for (size_t i = 0; i < frames.size(); ++i) {
    const double t = clip.time_of_frame(frames[i]);
    times.push_back(t);
    if (i + 1 == frames.size()) break;
    const double next = clip.time_of_frame(frames[i + 1]);
    for (int s = 1; s < n; ++s) times.push_back(t + (next - t) * s / n);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

glm::dquat camera_rotation(const glm::dvec3& forward, const glm::dvec3& up) {
  const glm::dvec3 right = glm::normalize(glm::cross(forward, up));
  return glm::normalize(glm::quat_cast(glm::dmat3(right, glm::cross(right, forward), -forward)));
}

namespace {

using PartMeshes = std::array<int, motion::kPartCount>;

size_t at(Part part) {
  return static_cast<size_t>(motion::index(part));
}

// The skinned form's weights for a vertex at `p` in `part`'s frame: the
// wings bend at the shoulder and the wrist instead of breaking there. Within
// kBlend of the Arm1 length on either side of a joint, the vertex follows
// the joint's other part by a weight falling linearly from 1/2 at the joint
// to 0 (so the two sides of a joint meet at half and half); elsewhere, and
// on Body, Head and Tail, it is weighted 1.0 to its own part.
constexpr double kBlend = 0.15;

void smooth_weights(Part part, const glm::vec3& p, const motion::Rig& rig, unsigned char* joints,
                    float* weights) {
  const double arm1 = rig.arm1_length, reach = kBlend * arm1, x = std::abs(double(p.x));
  auto share = [&](double from_joint) {
    return static_cast<float>(0.5 * std::clamp(1 - from_joint / reach, 0.0, 1.0));
  };
  joints[0] = static_cast<unsigned char>(at(part));
  weights[0] = 1.0f;
  int n = 1;
  auto add = [&](Part other, float w) {
    if (w <= 0) return;
    joints[n] = static_cast<unsigned char>(at(other));
    weights[n++] = w;
    weights[0] -= w;
  };
  if (part == Part::LeftArm1 || part == Part::RightArm1) {
    add(Part::Body, share(x));
    add(part == Part::LeftArm1 ? Part::LeftArm2 : Part::RightArm2, share(std::max(0.0, arm1 - x)));
  } else if (part == Part::LeftArm2 || part == Part::RightArm2) {
    add(motion::part_parent(part), share(x));
  }
}

// One glTF model being filled: the scene's root nodes, the animations (one
// per ExportDesc::birds_per_animation birds) and their shared time accessor,
// the meshes already written per model key.
class Exporter {
 public:
  explicit Exporter(const ExportDesc& desc) : desc_(desc), buf_(m_) {
    m_.asset.version = "2.0";
    m_.asset.generator = std::string("wingbeat ") + WINGBEAT_VERSION;
    scene_.name = desc.clip_name;
    anims_.emplace_back().name = desc.clip_name;
    std::vector<float> times(desc.times.begin(), desc.times.end());
    input_ = buf_.add_floats(times, TINYGLTF_TYPE_SCALAR, 0, true);
  }

  void add_bird(const ExportBird& bird);
  void add_prop(const ExportProp& prop);
  void add_camera(const CameraTrack& camera);
  void add_sun(const scene::SunDesc& sun);
  // The model, every animation with channels in it: call once, last.
  tinygltf::Model finish();

 private:
  const PartMeshes& part_meshes(const ExportBird& bird);
  // The bird's skinned form: one mesh (a primitive per part) in the bind
  // pose, shared per model, and a skin over the part nodes.
  // Returns the node holding the skinned mesh.
  int add_skin(const ExportBird& bird, const std::array<int, motion::kPartCount>& joints);
  void add_part_primitives(tinygltf::Mesh& gm, const ExportBird& bird,
                           const std::array<glm::dvec3, motion::kPartCount>& bind);
  tinygltf::Primitive user_skin_primitive(const std::string& name, const geometry::Skin& skin);
  void add_influences(tinygltf::Primitive& prim, const std::vector<unsigned char>& joints,
                      const std::vector<float>& weights);
  struct SkinnedMesh {
    int mesh = -1, inverse_binds = -1;
  };
  std::map<std::string, SkinnedMesh> skinned_meshes_;
  std::array<int, motion::kPartCount> add_rig_nodes(const ExportBird& bird, const PartMeshes& mesh);
  // The rig's channels; returns the tail spread at every key.
  std::vector<double> animate_rig(const ExportBird& bird,
                                  const std::array<int, motion::kPartCount>& node);
  void animate_tail_fan(const ExportBird& bird, int node, const std::vector<double>& spread);
  void add_route(const ExportBird& bird);
  void start_bird();

  const ExportDesc& desc_;
  tinygltf::Model m_;
  BufferBuilder buf_;
  tinygltf::Scene scene_;
  // anims_[0] is named after the clip; anims_[k] `<clip>.<k + 1>` holds the
  // channels of birds k·birds_per_animation ... (ExportDesc); anim_ is the
  // one the bird being added goes in.
  std::vector<tinygltf::Animation> anims_;
  size_t anim_ = 0;
  size_t birds_ = 0;
  int input_ = -1;
  int route_material_ = -1;
  // Species meshes: one glTF mesh per part per distinct model, shared by
  // every bird that flies it (a flock of one species stores seven meshes).
  std::map<std::string, PartMeshes> bird_meshes_;
  std::map<std::string, int> prop_meshes_;
};

const PartMeshes& Exporter::part_meshes(const ExportBird& bird) {
  auto [it, fresh] = bird_meshes_.try_emplace(bird.model_key);
  if (fresh)
    for (Part part : motion::kParts) {
      const geometry::Mesh& mesh = bird.model->parts[at(part)];
      it->second[at(part)] = mesh_is_usable(mesh)
                                 ? add_part_mesh(m_, buf_,
                                                 bird.flight->desc.species.name + "." +
                                                     std::string(motion::part_name(part)),
                                                 mesh, bird.model->materials[at(part)])
                                 : -1;
    }
  const int tail = it->second[at(Part::Tail)];
  if (fresh && tail >= 0 && fan_targets(*bird.model) > 0) {
    tinygltf::Mesh& gm = m_.meshes[static_cast<size_t>(tail)];
    add_fan_targets(buf_, *bird.model, gm.primitives[0]);
    name_fan_targets(gm, *bird.model);
  }
  return it->second;
}

// `<bird>` at the root, `<bird>.<Part>` under it parented as the rig.
std::array<int, motion::kPartCount> Exporter::add_rig_nodes(const ExportBird& bird,
                                                            const PartMeshes& mesh) {
  const int root = add_node(m_, bird.name);
  scene_.nodes.push_back(root);
  std::array<int, motion::kPartCount> node{};
  for (Part part : motion::kParts) {
    node[at(part)] = add_node(m_, bird.name + "." + std::string(motion::part_name(part)));
    m_.nodes[static_cast<size_t>(node[at(part)])].mesh = mesh[at(part)];
  }
  for (Part part : motion::kParts) {
    const int parent = part == Part::Body ? root : node[at(motion::part_parent(part))];
    m_.nodes[static_cast<size_t>(parent)].children.push_back(node[at(part)]);
  }
  return node;
}

std::vector<double> Exporter::animate_rig(const ExportBird& bird,
                                          const std::array<int, motion::kPartCount>& node) {
  std::vector<double> spread;
  spread.reserve(desc_.times.size());
  std::array<Track, motion::kPartCount> tracks;
  for (Part part : motion::kParts) {
    Track& tr = tracks[at(part)];
    tr.node = node[at(part)];
    tr.translation.reserve(desc_.times.size());
    tr.rotation.reserve(desc_.times.size());
  }
  for (double t : desc_.times) {
    const motion::Pose p = motion::pose(*bird.flight, t);
    spread.push_back(p.state.tail_spread);
    for (Part part : motion::kParts) {
      const motion::RigidTransform& world = p.part_to_world[at(part)];
      motion::RigidTransform local = world;
      if (part != Part::Body) {
        // A child's glTF transform is relative to its parent node (§3.5.3):
        // local = parent⁻¹ · world.
        const motion::RigidTransform& pw = p.part_to_world[at(motion::part_parent(part))];
        const glm::dquat inv = glm::conjugate(pw.rotation);
        local.rotation = inv * world.rotation;
        local.translation = inv * (world.translation - pw.translation);
      }
      tracks[at(part)].translation.push_back(local.translation);
      tracks[at(part)].rotation.push_back(glm::normalize(local.rotation));
    }
  }
  // Rest transforms are the spec's zero pose (wings spread along ±X, every
  // part unrotated at its pivot), Body where the first key has it: what an
  // importer takes for the rig (docs/gltf.md), so the file reads back in.
  for (Part part : motion::kParts) {
    motion::RigidTransform rest;
    rest.translation = part == Part::Body ? tracks[at(part)].translation.front()
                                          : bird.flight->desc.species.rig.pivot[at(part)];
    finish_track(m_, anims_[anim_], buf_, input_, tracks[at(part)], rest);
  }
  return spread;
}

// The tail's fan as the renderer picks it: at each key, weight 1 on the fan
// nearest the pose's tail spread (geometry::tail_fan_index), 0 elsewhere,
// so a reader shows wingbeat's own tail at every key and between keys
// blends the two keys' fans. No channel for a tail that never fans.
void Exporter::animate_tail_fan(const ExportBird& bird, int node,
                                const std::vector<double>& spread) {
  const size_t n = fan_targets(*bird.model);
  if (n == 0 || std::none_of(spread.begin(), spread.end(), [&](double s) {
        return geometry::tail_fan_index(*bird.model, s) >= 0;
      }))
    return;
  // n weights a key, one of them 1: stored sparse, the 1s alone.
  std::vector<unsigned> ones;
  for (size_t key = 0; key < spread.size(); ++key) {
    const int k = geometry::tail_fan_index(*bird.model, spread[key]);
    if (k >= 0) ones.push_back(static_cast<unsigned>(key * n + static_cast<size_t>(k)));
  }
  const std::vector<float> values(ones.size(), 1.0f);
  add_channel(anims_[anim_], input_, node, "weights",
              buf_.add_sparse_floats(spread.size() * n, ones, values));
}

void Exporter::add_route(const ExportBird& bird) {
  if (route_material_ < 0) route_material_ = add_material(m_, "route", desc_.route_color, 1.0);
  const int rn = add_node(m_, bird.name + ".route");
  m_.nodes[static_cast<size_t>(rn)].mesh =
      add_route_mesh(m_, buf_, bird.name + ".route", bird.flight->route, route_material_);
  scene_.nodes.push_back(rn);
}

// Which animation the next bird's channels go in: a new one after every
// birds_per_animation birds, so that no animation holds more than that many
// birds' channels (the validator's check is quadratic in them, docs/gltf.md).
void Exporter::start_bird() {
  const size_t per = desc_.birds_per_animation;
  anim_ = per == 0 ? 0 : birds_++ / per;
  while (anims_.size() <= anim_)
    anims_.emplace_back().name = desc_.clip_name + "." + std::to_string(anims_.size() + 1);
}

void Exporter::add_bird(const ExportBird& bird) {
  start_bird();
  PartMeshes none;
  none.fill(-1);
  // A user's skinned bird is always written skinned: its rigid split would
  // tear at the shoulders and wrists.
  const bool skinned = desc_.skinned || bird.model->skin;
  const auto nodes = add_rig_nodes(bird, skinned ? none : part_meshes(bird));
  const std::vector<double> spread = animate_rig(bird, nodes);
  // The fan's weights go on the node holding the tail's mesh.
  animate_tail_fan(bird, skinned ? add_skin(bird, nodes) : nodes[at(Part::Tail)], spread);
  if (desc_.routes) add_route(bird);
}

// The bind pose has Body at the origin and every part unrotated at its
// pivot (the rest pose without Body's place on the route), so one mesh and
// one set of inverse bind matrices serve every bird of a model: a joint's
// world transform times its inverse bind matrix moves a bind-pose vertex
// exactly as the part's transform moves the part-frame vertex (glTF §3.7.3).
int Exporter::add_skin(const ExportBird& bird, const std::array<int, motion::kPartCount>& joints) {
  auto [it, fresh] = skinned_meshes_.try_emplace(bird.model_key);
  if (fresh) {
    std::array<glm::dvec3, motion::kPartCount> bind{};
    for (Part part : motion::kParts)
      if (part != Part::Body)
        bind[at(part)] =
            bind[at(motion::part_parent(part))] + bird.flight->desc.species.rig.pivot[at(part)];
    std::vector<float> inverse;
    for (Part part : motion::kParts) {
      const size_t i = at(part);
      // Column-major 4×4: identity with translation −bind.
      inverse.insert(inverse.end(), {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, float(-bind[i].x),
                                     float(-bind[i].y), float(-bind[i].z), 1});
    }
    tinygltf::Mesh gm;
    gm.name = bird.flight->desc.species.name + ".skinned";
    if (bird.model->skin)
      gm.primitives.push_back(user_skin_primitive(gm.name, *bird.model->skin));
    else
      add_part_primitives(gm, bird, bind);
    m_.meshes.push_back(std::move(gm));
    it->second.mesh = static_cast<int>(m_.meshes.size() - 1);
    it->second.inverse_binds = buf_.add_floats(inverse, TINYGLTF_TYPE_MAT4, kOwnView, false);
  }
  tinygltf::Skin skin;
  skin.name = bird.name;
  skin.skeleton = joints[at(Part::Body)];
  skin.inverseBindMatrices = it->second.inverse_binds;
  skin.joints.assign(joints.begin(), joints.end());
  m_.skins.push_back(std::move(skin));
  // A skinned mesh's node stays a root without a transform of its own (the
  // joints place it; glTF §3.7.3.1).
  const int n = add_node(m_, bird.name + ".skinned");
  m_.nodes[static_cast<size_t>(n)].mesh = it->second.mesh;
  m_.nodes[static_cast<size_t>(n)].skin = static_cast<int>(m_.skins.size() - 1);
  scene_.nodes.push_back(n);
  return n;
}

// JOINTS_0 (bytes) and WEIGHTS_0 (floats) of `n` vertices, four a vertex.
void Exporter::add_influences(tinygltf::Primitive& prim, const std::vector<unsigned char>& joints,
                              const std::vector<float>& weights) {
  prim.attributes["JOINTS_0"] = buf_.add_joints(joints);
  prim.attributes["WEIGHTS_0"] =
      buf_.add_floats(weights, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false);
}

// A procedural bird: a primitive per part, moved into the bind pose, its
// vertices weighted by smooth_weights.
void Exporter::add_part_primitives(tinygltf::Mesh& gm, const ExportBird& bird,
                                   const std::array<glm::dvec3, motion::kPartCount>& bind) {
  const motion::Rig& rig = bird.flight->desc.species.rig;
  for (Part part : motion::kParts) {
    const size_t i = at(part);
    const geometry::Mesh& mesh = bird.model->parts[i];
    if (!mesh_is_usable(mesh)) continue;
    geometry::Mesh placed = mesh;
    for (glm::vec3& v : placed.positions) v = glm::vec3(glm::dvec3(v) + bind[i]);
    tinygltf::Primitive prim =
        part_primitive(m_, buf_, gm.name + "." + std::string(motion::part_name(part)), placed,
                       bird.model->materials[i]);
    std::vector<unsigned char> j(placed.positions.size() * 4, 0);
    std::vector<float> w(placed.positions.size() * 4, 0.0f);
    for (size_t v = 0; v < placed.positions.size(); ++v)
      smooth_weights(part, mesh.positions[v], rig, &j[v * 4], &w[v * 4]);
    add_influences(prim, j, w);
    if (part == Part::Tail)
      add_fan_targets(buf_, *bird.model, prim);
    else
      add_still_targets(buf_, placed.positions.size(), fan_targets(*bird.model), prim);
    gm.primitives.push_back(std::move(prim));
  }
  name_fan_targets(gm, *bird.model);
}

// A user's skinned bird: its own mesh (already in the bind pose: the bird's
// frame at rest) and its own weights, as imported.
tinygltf::Primitive Exporter::user_skin_primitive(const std::string& name,
                                                  const geometry::Skin& skin) {
  tinygltf::Primitive prim = part_primitive(m_, buf_, name, skin.mesh, skin.material);
  std::vector<unsigned char> j;
  std::vector<float> w;
  for (size_t v = 0; v < skin.part.size(); ++v)
    for (int k = 0; k < geometry::kMaxInfluences; ++k) {
      j.push_back(skin.weight[v][k] > 0 ? skin.part[v][static_cast<size_t>(k)] : 0);
      w.push_back(skin.weight[v][k]);
    }
  add_influences(prim, j, w);
  return prim;
}

void Exporter::add_prop(const ExportProp& prop) {
  auto [it, fresh] = prop_meshes_.try_emplace(prop.model_key, -1);
  if (fresh) it->second = add_prop_mesh(m_, buf_, prop.name, *prop.model);
  const int n = add_node(m_, prop.name);
  tinygltf::Node& node = m_.nodes[static_cast<size_t>(n)];
  node.mesh = it->second;
  node.translation = vec(prop.translation);
  if (glm::dot(prop.rotation, glm::dquat(1, 0, 0, 0)) < 1 - 1e-15)
    node.rotation = vec(glm::normalize(prop.rotation));
  if (prop.scale != glm::dvec3(1)) node.scale = vec(prop.scale);
  scene_.nodes.push_back(n);
}

void Exporter::add_camera(const CameraTrack& camera) {
  tinygltf::Camera cam;
  cam.name = "camera";
  cam.type = "perspective";
  cam.perspective.yfov = camera.yfov_rad;
  cam.perspective.aspectRatio = camera.aspect;
  // tinygltf always writes zfar, and glTF needs it > 0: 5 km is past any
  // scene's birds while a 24-bit depth buffer still separates wings at 50 m.
  cam.perspective.znear = 0.05;
  cam.perspective.zfar = 5000;
  m_.cameras.push_back(std::move(cam));
  Track tr;
  tr.node = add_node(m_, "camera");
  m_.nodes[static_cast<size_t>(tr.node)].camera = 0;
  for (const CameraKey& k : camera.keys) {
    tr.translation.push_back(k.position);
    tr.rotation.push_back(k.rotation);
  }
  finish_track(m_, anims_.front(), buf_, input_, tr, {tr.rotation.front(), tr.translation.front()});
  scene_.nodes.push_back(tr.node);
}

void Exporter::add_sun(const scene::SunDesc& sun) {
  tinygltf::Light light;
  light.name = "sun";
  light.type = "directional";
  light.color = {sun.color.r, sun.color.g, sun.color.b};
  light.intensity = sun.intensity;
  m_.lights.push_back(std::move(light));
  const int sn = add_node(m_, "sun");
  m_.nodes[static_cast<size_t>(sn)].rotation = vec(sun_rotation(sun.direction()));
  m_.nodes[static_cast<size_t>(sn)].extensions["KHR_lights_punctual"] = light_ref(0);
  scene_.nodes.push_back(sn);
}

tinygltf::Model Exporter::finish() {
  // The shared time accessor is unused when nothing moves; glTF then gets
  // no animation (one without channels is invalid, §3.11).
  for (tinygltf::Animation& anim : anims_)
    if (!anim.channels.empty()) m_.animations.push_back(std::move(anim));
  m_.scenes.push_back(std::move(scene_));
  m_.defaultScene = 0;
  buf_.finish();
  m_.buffers[0].data.resize((m_.buffers[0].data.size() + 3) / 4 * 4, 0);
  return std::move(m_);
}

}  // namespace

struct GltfModel::Impl {
  tinygltf::Model model;
};

GltfModel::GltfModel(const ExportDesc& desc) : impl_(std::make_unique<Impl>()) {
  if (desc.times.empty()) throw std::invalid_argument("export_gltf: no sample times");
  Exporter exporter(desc);
  for (const ExportBird& bird : desc.birds) exporter.add_bird(bird);
  for (const ExportProp& prop : desc.props) exporter.add_prop(prop);
  if (desc.camera) exporter.add_camera(*desc.camera);
  if (desc.sun) exporter.add_sun(*desc.sun);
  impl_->model = exporter.finish();
}

GltfModel::~GltfModel() = default;

void GltfModel::write(Container container, std::ostream& out) const {
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&impl_->model, out, false, container == Container::Glb))
    throw std::runtime_error("glTF serialisation failed");
}

std::vector<unsigned char> export_gltf(const ExportDesc& desc, Container container) {
  std::ostringstream out;
  GltfModel(desc).write(container, out);
  const std::string bytes = out.str();
  return {bytes.begin(), bytes.end()};
}

}  // namespace wingbeat::gltf

#include "app/mesh_hash.h"

#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "gltf/gltf_file.h"

namespace wingbeat::app {

void hash_mesh_files(scene::SceneDesc& sc) {
  std::set<std::string> paths;
  for (const scene::UserMesh& m : sc.bird_meshes)
    if (!m.path.empty()) paths.insert(m.path);
  for (const scene::PropDesc& p : sc.props)
    if (!p.mesh.path.empty()) paths.insert(p.mesh.path);
  if (paths.empty()) return;
  // FNV-1a (64 bit), continuing from the TOML's hash, over each file's
  // bytes in a fixed order (the set's, then the order the reader loads).
  std::uint64_t h = sc.content_hash;
  const auto mix = [&h](unsigned char c) {
    h ^= c;
    h *= 0x100000001b3ULL;
  };
  for (const std::string& path : paths)
    for (const std::string& file : gltf::model_files(path)) {
      std::ifstream in(file, std::ios::binary);
      for (auto it = std::istreambuf_iterator<char>(in); it != std::istreambuf_iterator<char>();
           ++it)
        mix(static_cast<unsigned char>(*it));
      mix(0xff);  // a file's end: "ab" + "c" differs from "a" + "bc"
    }
  sc.content_hash = h;
}

}  // namespace wingbeat::app

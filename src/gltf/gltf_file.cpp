#include "gltf/gltf_file.h"

#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace wingbeat::gltf {

namespace {

// --- tinygltf's file access, narrowed -------------------------------------
struct FileAccess {
  std::string base_dir;                      // "" = no external files at all
  std::vector<std::string>* read = nullptr;  // every external file read, when set
};

std::string keep_path(const std::string& path, void*) {
  return path;
}

bool inside(const FileAccess& access, const std::string& path) {
  if (access.base_dir.empty()) return false;
  std::error_code ec;
  const auto base = std::filesystem::weakly_canonical(access.base_dir, ec);
  const auto file = std::filesystem::weakly_canonical(path, ec);
  if (ec) return false;
  const auto rel = file.lexically_relative(base);
  return !rel.empty() && *rel.begin() != "..";
}

bool file_exists(const std::string& path, void* user) {
  const auto& access = *static_cast<const FileAccess*>(user);
  std::error_code ec;
  return inside(access, path) && std::filesystem::is_regular_file(path, ec);
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  const auto& access = *static_cast<const FileAccess*>(user);
  if (!inside(access, path)) {
    if (err) *err += "refused to read " + path + " (outside the model's folder)";
    return false;
  }
  if (access.read) access.read->push_back(path);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxBirdFileBytes) {
    if (err) *err += ec ? "cannot read " + path : path + " is over the size limit";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(static_cast<std::size_t>(size));
  if (!in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size))) {
    if (err) *err += "cannot read " + path;
    return false;
  }
  return true;
}

bool write_nothing(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}

// The encoded bytes as they are: the app decodes them with OpenImageIO
// (this module has none), and only for the images a material uses.
// `user_data` is the model being loaded: tinygltf hands an image stored in a
// bufferView over as &buffer.data[byteOffset] with byteLength bytes without
// checking that they lie inside the buffer (a fuzzed GLB read past it), so
// that is checked here before a byte is read.
bool keep_encoded_image(tinygltf::Image* image, const int index, std::string* err, std::string*,
                        int, int, const unsigned char* bytes, int size, void* user_data) {
  if (size < 0) return false;
  if (image->bufferView >= 0) {
    const auto& model = *static_cast<const tinygltf::Model*>(user_data);
    const auto view = static_cast<std::size_t>(image->bufferView);
    const bool inside = [&] {
      if (view >= model.bufferViews.size()) return false;
      const tinygltf::BufferView& v = model.bufferViews[view];
      if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= model.buffers.size()) return false;
      const std::size_t length = model.buffers[static_cast<std::size_t>(v.buffer)].data.size();
      return v.byteOffset <= length && v.byteLength <= length - v.byteOffset &&
             static_cast<std::size_t>(size) <= v.byteLength;
    }();
    if (!inside) {
      if (err)
        *err += "image " + std::to_string(index) + ": its bufferView lies outside its buffer\n";
      return false;
    }
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

// tinygltf's messages can span lines; ours is one.
std::string first_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (const auto nl = text.find('\n'); nl != std::string::npos) text = text.substr(0, nl);
  return text.empty() ? "unreadable glTF" : text;
}

std::string too_big(std::size_t size) {
  return "the file is " + std::to_string(size) + " bytes, over the limit of " +
         std::to_string(kMaxBirdFileBytes);
}

}  // namespace

std::vector<unsigned char> read_model_bytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ImportError("no such file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ImportError("cannot read the file");
  if (size > kMaxBirdFileBytes) throw ImportError(too_big(static_cast<std::size_t>(size)));
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    throw ImportError("cannot read the file");
  return bytes;
}

std::string model_folder(const std::string& path) {
  std::error_code ec;
  const std::string dir = std::filesystem::absolute(path, ec).parent_path().string();
  return dir.empty() ? "." : dir;
}

namespace {

tinygltf::Model parse_model_reading(const unsigned char* data, std::size_t size,
                                    const std::string& base_dir, std::vector<std::string>* read) {
  if (size > kMaxBirdFileBytes) throw ImportError(too_big(size));
  FileAccess access{base_dir, read};
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&file_exists, &keep_path, &read_whole_file, &write_nothing, &access});
  tinygltf::Model model;
  loader.SetImageLoader(&keep_encoded_image, &model);
  std::string err, warn;
  bool ok = false;
  if (size >= 4 && std::memcmp(data, "glTF", 4) == 0) {
    if (size < 20) throw ImportError("truncated GLB: " + std::to_string(size) + " bytes");
    ok = loader.LoadBinaryFromMemory(&model, &err, &warn, data, static_cast<unsigned>(size),
                                     base_dir);
  } else {
    std::size_t i = 0;
    while (i < size && std::isspace(data[i])) ++i;
    if (i == size || data[i] != '{')
      throw ImportError("not a glTF file (neither binary glTF nor JSON)");
    ok = loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(data),
                                    static_cast<unsigned>(size), base_dir);
  }
  if (!ok) throw ImportError(first_line(err.empty() ? warn : err));
  return model;
}

}  // namespace

tinygltf::Model parse_model(const unsigned char* data, std::size_t size,
                            const std::string& base_dir) {
  return parse_model_reading(data, size, base_dir, nullptr);
}

tinygltf::Model load_model(const std::string& path) {
  const std::vector<unsigned char> bytes = read_model_bytes(path);
  return parse_model(bytes.data(), bytes.size(), model_folder(path));
}

std::vector<std::string> model_files(const std::string& path) {
  std::vector<std::string> files{path};
  try {
    const std::vector<unsigned char> bytes = read_model_bytes(path);
    parse_model_reading(bytes.data(), bytes.size(), model_folder(path), &files);
  } catch (const ImportError&) {
    // The import says what is wrong; the file's own bytes are what there is.
  }
  return files;
}

}  // namespace wingbeat::gltf

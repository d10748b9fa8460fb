// Reading a glTF file with tinygltf, narrowed for untrusted input: a size
// limit before parsing, no file outside the model's folder, no '~' or $VAR
// expansion, images kept encoded (decoded by whoever needs the pixels).
#pragma once

#include <tiny_gltf.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace wingbeat::gltf {

// Larger files are refused before parsing (a bird of a million triangles is
// ~50 MB); it bounds what a hostile file can make the reader allocate.
inline constexpr std::size_t kMaxBirdFileBytes = 64u << 20;

// What is wrong with the file, one line, without the file's name.
struct ImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The whole file, checked to be a regular file under the size limit.
std::vector<unsigned char> read_model_bytes(const std::string& path);
// The folder a file's relative URIs are read from.
std::string model_folder(const std::string& path);

// Parses binary glTF or JSON glTF from memory; `base_dir` is where a .gltf's
// external buffers and images are, "" to refuse every external file. Each
// image's bytes are left as they are in the file (Image::as_is), not decoded.
tinygltf::Model parse_model(const unsigned char* data, std::size_t size,
                            const std::string& base_dir);

// The file at `path` read (read_model_bytes) and parsed with its own
// folder as the base of its relative URIs.
tinygltf::Model load_model(const std::string& path);

// The file and every external file it names that the reader loads (a
// .gltf's buffers and images beside it): what its pixels depend on.
std::vector<std::string> model_files(const std::string& path);

}  // namespace wingbeat::gltf

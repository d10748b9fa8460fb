// Reading a scene file from disk, refusing what is not a scene file before
// the TOML parser sees it.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "scene/scene.h"

namespace wingbeat::scene {

SceneDesc load_scene(const std::string& path, const LoadOptions& options) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& message) { return scene_error(path, {}, "", message); };

  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw fail(ec && ec != std::errc::no_such_file_or_directory ? "cannot open: " + ec.message()
                                                                : "no such file");
  }
  if (fs::is_directory(status)) throw fail("is a directory, not a scene file");
  // A device or pipe could stream forever; scenes are regular files.
  if (!fs::is_regular_file(status)) throw fail("not a regular file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxSceneBytes) {
    throw fail("larger than 4 MiB (" + std::to_string(size) + " bytes); not a scene");
  }

  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("cannot be read: " + std::string(std::strerror(errno)));
  // Read at most one byte past the limit, in case the file grew since stat.
  std::string text(kMaxSceneBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw fail("cannot be read: " + std::string(std::strerror(errno)));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return parse_scene(text, path, options);
}

}  // namespace wingbeat::scene

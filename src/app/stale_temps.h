// Temporary files left by a render that was killed (SIGKILL, a crash, a power
// cut) while it wrote a frame. They are hidden (".frame.0007.tmp1234.png"),
// never mistaken for frames, but they would pile up; the next run over the
// same frames removes them.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wingbeat::app {

// Who wrote a temporary: the pid, and the host (empty in the names of
// wingbeat versions before hosts were recorded, taken to be this host).
struct TempOwner {
  long pid = 0;
  std::string host;
};

// The writer in `file_name` when it is a temporary image::write_atomically
// makes for `frame_path` (image::temp_path_for's names), nullopt otherwise.
std::optional<TempOwner> temp_owner(const std::string& frame_path, const std::string& file_name);

// Removes the temporaries of these frames whose writer ran on this host and
// is no longer running; returns the paths removed. A live writer's temporary
// (a second render of the same sequence) is left alone, and so is every
// temporary another host wrote into a shared folder: from here its writer
// cannot be told alive or dead (a farm's other tasks).
std::vector<std::string> remove_stale_temps(const std::vector<std::string>& frame_paths);

}  // namespace wingbeat::app

// Temporary files left by a render that was killed (SIGKILL, a crash, a power
// cut) while it wrote a frame. They are hidden (".frame.0007.tmp1234.png"),
// never mistaken for frames, but they would pile up; the next run over the
// same frames removes them.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wingbeat::app {

// The pid in `file_name` when it is a temporary image::write_atomically makes
// for `frame_path` (image::temp_path_for's names), nullopt otherwise.
std::optional<long> temp_owner(const std::string& frame_path, const std::string& file_name);

// Removes the temporaries of these frames whose writer is no longer running
// on this machine; returns the paths removed. A live writer's temporary (a
// second render of the same sequence) is left alone. Temporaries of a writer
// on another host sharing the folder cannot be told apart from dead ones:
// do not run two renders of one sequence on two hosts at once.
std::vector<std::string> remove_stale_temps(const std::vector<std::string>& frame_paths);

}  // namespace wingbeat::app

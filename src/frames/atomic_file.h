// Writing a file so that readers only ever see nothing or all of it: a render
// killed mid-frame, or a full disk, must never leave a truncated frame that
// --resume would take for a finished one.
#pragma once

#include <functional>
#include <span>
#include <string>

namespace wingbeat::image {

// This machine as temporaries name it: the host name up to its first dot,
// every character but [A-Za-z0-9_-] made '_' ("localhost" when it has none).
// Hosts sharing a folder through NFS must have different names.
const std::string& host_tag();

// The hidden temporary next to `path` that `write_file_atomically` fills
// first: ".<stem>.tmp<pid>@<host>.<ext>", in the same folder so the final
// rename never crosses file systems; the real extension stays last so tools
// that go by extension still recognise it. `attempt` > 0 appends
// "-<attempt>" to the pid. The host makes a pid mean something on a folder
// several machines write (--resume may remove only its own host's).
std::string temp_path_for(const std::string& path, long pid, int attempt = 0,
                          const std::string& host = host_tag());

// Creates missing parent folders and a fresh temporary, has `fill` write it
// (through `fd`, or by reopening `temp` by name, as a library that insists on
// its own file does), fsyncs it, renames it over `path` (replacing an older
// file) and fsyncs the folder. Whatever fails, the temporary is removed and a
// WriteError names `path` and the reason; `fill` reports its own failures by
// throwing WriteError.
using FillTemp = std::function<void(const std::string& temp, int fd)>;
void write_atomically(const std::string& path, const FillTemp& fill);

// write_atomically with `bytes` as the content, every write() checked.
void write_file_atomically(const std::string& path, std::span<const unsigned char> bytes);

}  // namespace wingbeat::image

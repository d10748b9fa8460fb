#include "frames/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "frames/write_error.h"

namespace wingbeat::image {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const std::string& path, std::string_view what, int error) {
  throw WriteError("cannot write " + path + ": " + std::string(what) + ": " + std::strerror(error));
}

// Owns a file descriptor so that every early exit closes it.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // close() reports write-back errors on some file systems (NFS), so the
  // result matters and is returned rather than dropped in the destructor.
  int release_and_close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd);
  }

 private:
  int fd_;
};

void write_all(int fd, std::span<const unsigned char> bytes, const std::string& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, "writing", errno);
    }
    // write() returning 0 for a nonzero request means no progress is possible.
    if (n == 0) fail(path, "writing", ENOSPC);
    done += static_cast<std::size_t>(n);
  }
}

// Makes the rename itself durable; without it a crash can bring back the old
// directory entry even though the new file's data reached the disk.
void sync_folder(const fs::path& folder, const std::string& path) {
  Descriptor dir(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir.get() < 0) fail(path, "opening its folder to sync", errno);
  if (::fsync(dir.get()) != 0 && errno != EINVAL) fail(path, "syncing its folder", errno);
}

}  // namespace

const std::string& host_tag() {
  static const std::string tag = [] {
    char name[256] = {};
    std::string host;
    if (::gethostname(name, sizeof name - 1) == 0) host = name;
    host = host.substr(0, host.find('.'));
    for (char& c : host) {
      const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '-';
      if (!ok) c = '_';
    }
    return host.empty() ? std::string("localhost") : host;
  }();
  return tag;
}

std::string temp_path_for(const std::string& path, long pid, int attempt, const std::string& host) {
  const fs::path target(path);
  std::string name = "." + target.stem().string() + ".tmp" + std::to_string(pid);
  if (attempt > 0) name += "-" + std::to_string(attempt);
  name += "@" + host + target.extension().string();
  return (target.parent_path() / name).string();
}

void write_atomically(const std::string& path, const FillTemp& fill) {
  const fs::path target(path);
  if (target.filename().empty()) throw WriteError("cannot write " + path + ": not a file name");
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();

  std::error_code ec;
  // rename() would replace a device or pipe (as root, /dev/null itself).
  const fs::file_status existing = fs::symlink_status(target, ec);
  if (fs::exists(existing) && !fs::is_regular_file(existing))
    throw WriteError("cannot write " + path + ": it exists and is not a regular file");
  fs::create_directories(folder, ec);
  if (ec) throw WriteError("cannot write " + path + ": creating its folder: " + ec.message());

  // O_EXCL: a second writer of the same frame (another host on a shared
  // folder may have the same pid) gets its own temporary instead of
  // interleaving bytes with ours.
  std::string temp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    temp = temp_path_for(path, static_cast<long>(::getpid()), attempt);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt >= 99)) fail(path, "creating " + temp, errno);
  }

  try {
    {
      Descriptor file(fd);
      fill(temp, file.get());
      if (file.release_and_close() != 0) fail(path, "closing " + temp, errno);
    }
    // Synced by name: `fill` may have written through a descriptor of its own.
    Descriptor written(::open(temp.c_str(), O_RDONLY | O_CLOEXEC));
    if (written.get() < 0) fail(path, "reopening " + temp, errno);
    if (::fsync(written.get()) != 0) fail(path, "syncing " + temp, errno);
    if (written.release_and_close() != 0) fail(path, "closing " + temp, errno);
    if (::rename(temp.c_str(), path.c_str()) != 0) fail(path, "renaming " + temp, errno);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
  sync_folder(folder, path);
}

void write_file_atomically(const std::string& path, std::span<const unsigned char> bytes) {
  write_atomically(path, [&](const std::string&, int fd) { write_all(fd, bytes, path); });
}

}  // namespace wingbeat::image

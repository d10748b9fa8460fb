// SIGINT/SIGTERM: the render stops at the next tile, drops the frame in flight
// (nothing of it is on disk yet) or, when the frame is already being written,
// lets that finish; then it exits 130. Frames already written stay as they
// are. A second signal does the same as the first; SIGKILL stops at once and
// leaves at most one hidden temporary file, which the next run removes.
#pragma once

#include <atomic>

namespace wingbeat::app {

// Also ignores SIGXFSZ, so that a file-size limit (`ulimit -f`) makes a write
// fail with EFBIG, reported like a full disk, instead of killing the process
// with a temporary file left behind.
void install_interrupt_handlers();
const std::atomic<bool>& interrupted();
// The signal that interrupted (SIGINT or SIGTERM), 0 if none.
int interrupt_signal();
// "SIGINT", "SIGTERM".
const char* signal_name(int signal);

}  // namespace wingbeat::app

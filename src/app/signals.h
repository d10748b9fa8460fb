// SIGINT/SIGTERM: the render stops at the next tile, drops the frame in flight
// and exits 130; frames already written stay as they are.
#pragma once

#include <atomic>

namespace wingbeat::app {

void install_interrupt_handlers();
const std::atomic<bool>& interrupted();

}  // namespace wingbeat::app

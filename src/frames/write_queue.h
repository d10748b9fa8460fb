// Frames written while the next one renders: one writer thread runs the
// writes handed to it, one at a time and in the order given (so frames reach
// the disk in clip order), holding at most `capacity` frames (the one being
// written included), so that a fast renderer and a slow disk cannot pile up
// frames in memory.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace wingbeat::image {

class WriteQueue {
 public:
  using Write = std::function<void()>;

  explicit WriteQueue(std::size_t capacity = 1);
  WriteQueue(const WriteQueue&) = delete;
  WriteQueue& operator=(const WriteQueue&) = delete;
  // Waits for the writes already handed over (each one whole, as an
  // interrupted render requires), never throws.
  ~WriteQueue();

  // Blocks while the writer holds `capacity` writes (running or waiting). Once a write has thrown,
  // no later write runs and push() and finish() rethrow that first exception.
  void push(Write write);
  // Waits until every write handed over has run; rethrows the first failure.
  void finish();

 private:
  void run();
  void rethrow_failure();

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Write> waiting_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr failure_;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace wingbeat::image

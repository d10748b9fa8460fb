#include "frames/write_queue.h"

#include <pthread.h>

#include <csignal>
#include <utility>

namespace wingbeat::image {

WriteQueue::WriteQueue(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {
  // SIGINT and SIGTERM stay with the other threads: the render loop polls
  // the flag their handler sets; the writer only finishes what it was given.
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  thread_ = std::thread([this] { run(); });
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

WriteQueue::~WriteQueue() {
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return (waiting_.empty() && !busy_) || failure_; });
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void WriteQueue::rethrow_failure() {
  if (failure_) std::rethrow_exception(failure_);
}

void WriteQueue::push(Write write) {
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return waiting_.size() + (busy_ ? 1 : 0) < capacity_ || failure_; });
    rethrow_failure();
    waiting_.push_back(std::move(write));
  }
  changed_.notify_all();
}

void WriteQueue::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return (waiting_.empty() && !busy_) || failure_; });
  rethrow_failure();
}

void WriteQueue::run() {
  for (;;) {
    Write write;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return !waiting_.empty() || stop_; });
      if (waiting_.empty() || failure_) return;  // stop_ with nothing (more) to do
      write = std::move(waiting_.front());
      waiting_.pop_front();
      busy_ = true;
    }
    changed_.notify_all();  // a slot is free for push()
    std::exception_ptr failed;
    try {
      write();
    } catch (...) {
      failed = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
      if (failed && !failure_) {
        failure_ = failed;
        waiting_.clear();  // later frames are not written after one failed
      }
    }
    changed_.notify_all();
  }
}

}  // namespace wingbeat::image

// The writer thread of `wingbeat render` (frames/write_queue.h): frames reach
// the disk in the order they were rendered, no more than the queue's
// capacity wait in memory, and a failed write stops the later ones.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "frames/write_queue.h"

namespace wingbeat::image {
namespace {

using namespace std::chrono_literals;

TEST(WriteQueue, WritesRunInTheOrderGivenOnAnotherThread) {
  std::vector<int> order;
  std::mutex m;
  const auto caller = std::this_thread::get_id();
  std::atomic<int> on_caller{0};
  WriteQueue q(2);
  for (int i = 0; i < 50; ++i)
    q.push([&, i] {
      if (std::this_thread::get_id() == caller) ++on_caller;
      if (i % 7 == 0) std::this_thread::sleep_for(1ms);  // slow writes must not reorder
      const std::lock_guard lock(m);
      order.push_back(i);
    });
  q.finish();
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[std::size_t(i)], i);
  EXPECT_EQ(on_caller.load(), 0);
}

TEST(WriteQueue, PushWaitsWhileCapacityWritesWait) {
  std::atomic<bool> release{false};
  std::atomic<int> pushed{0};
  WriteQueue q(1);
  auto blocked = [&] {
    while (!release) std::this_thread::sleep_for(1ms);
  };
  std::thread producer([&] {
    for (int i = 0; i < 4; ++i) {
      q.push(blocked);
      ++pushed;
    }
  });
  // One write runs (blocked): the writer holds its one frame, the second push
  // must wait for it.
  for (int polls = 0; pushed < 1 && polls < 10000; ++polls) std::this_thread::sleep_for(1ms);
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(pushed.load(), 1);
  release = true;
  producer.join();
  q.finish();
  EXPECT_EQ(pushed.load(), 4);
}

TEST(WriteQueue, AFailedWriteStopsTheLaterOnesAndIsRethrown) {
  std::atomic<int> ran{0};
  WriteQueue q(8);
  std::atomic<bool> go{false};
  q.push([&] {
    while (!go) std::this_thread::sleep_for(1ms);
    throw std::runtime_error("disk full");
  });
  for (int i = 0; i < 3; ++i) q.push([&] { ++ran; });
  go = true;
  EXPECT_THROW(q.finish(), std::runtime_error);
  EXPECT_EQ(ran.load(), 0);
  EXPECT_THROW(q.push([&] { ++ran; }), std::runtime_error);
  EXPECT_EQ(ran.load(), 0);
}

TEST(WriteQueue, DestructionWaitsForEveryWriteHandedOver) {
  std::atomic<int> ran{0};
  {
    WriteQueue q(3);
    for (int i = 0; i < 3; ++i)
      q.push([&] {
        std::this_thread::sleep_for(10ms);
        ++ran;
      });
  }  // as when a render throws: the frames already rendered are written whole
  EXPECT_EQ(ran.load(), 3);
}

}  // namespace
}  // namespace wingbeat::image

// A bounded single-producer single-consumer queue of slot indices: how a camera thread hands
// filled buffers to the processing thread without ever blocking.
#pragma once

#include <atomic>
#include <cstdint>
#include <semaphore>
#include <vector>

namespace mocap::platform {

class SlotQueue {
 public:
  // Holds up to `capacity` indices. Allocates here only.
  explicit SlotQueue(int capacity);

  // Producer side. Never blocks, never allocates; false when the queue is full (the caller
  // counts the frame as dropped and requeues its buffer).
  bool try_push(int slot);
  // Consumer side. Waits up to `timeout_ns`; false on timeout.
  bool pop(int& slot, std::int64_t timeout_ns);
  int size() const;
  int capacity() const { return static_cast<int>(ring_.size()); }

 private:
  std::vector<int> ring_;
  std::atomic<std::uint32_t> head_{0};  // next to pop (consumer)
  std::atomic<std::uint32_t> tail_{0};  // next to push (producer)
  std::counting_semaphore<1 << 20> items_{0};
};

}  // namespace mocap::platform

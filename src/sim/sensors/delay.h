// A fixed-capacity FIFO of values stamped with the tick at which they become
// visible: the sensors' output buffer of thesis §4.1 (each measurement leaves
// the sensor a fixed processing delay after it was taken). Storage is
// allocated once at construction; pushing never allocates.
#pragma once

#include <cstddef>
#include <vector>

#include "common/error.h"
#include "common/types.h"

namespace rvd {

template <class T>
class SensorDelayLine {
 public:
  explicit SensorDelayLine(std::size_t capacity) : slots_(capacity) {
    if (capacity == 0) throw RuntimeError("sensor delay line: capacity must be >= 1");
  }

  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == slots_.size(); }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return slots_.size(); }

  // Release ticks must not decrease: the line is first in, first out.
  void push(Ticks release_tick, const T& value) {
    if (full())
      throw RuntimeError("sensor delay line: full (more measurements in flight than sized for)");
    if (!empty() && release_tick < last_release_) {
      throw RuntimeError("sensor delay line: release ticks must not decrease");
    }
    slots_[(head_ + size_) % slots_.size()] = Slot{release_tick, value};
    ++size_;
    last_release_ = release_tick;
  }

  // The oldest entry's release tick; only when not empty.
  Ticks front_release_tick() const { return slots_[head_].release_tick; }

  // Removes and returns the oldest entry; only when not empty.
  T pop() {
    if (empty()) throw RuntimeError("sensor delay line: pop from an empty line");
    T value = slots_[head_].value;
    head_ = (head_ + 1) % slots_.size();
    --size_;
    return value;
  }

 private:
  struct Slot {
    Ticks release_tick = 0;
    T value{};
  };
  std::vector<Slot> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  Ticks last_release_ = 0;
};

}  // namespace rvd

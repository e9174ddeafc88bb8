// What the flight software reports as events (events.log): each stage adds
// its own, stamped with the tick of the step that made them.
#pragma once

#include <string>
#include <vector>

#include "link/frames.h"

namespace rvd {

struct GncEvent {
  Ticks tick = 0;
  std::string text;
};

class GncEventLog {
 public:
  void set_tick(Ticks tick) { tick_ = tick; }
  void add(const std::string& text) { events_.push_back({tick_, text}); }
  // Events since the last call.
  std::vector<GncEvent> take() {
    std::vector<GncEvent> out;
    out.swap(events_);
    return out;
  }

 private:
  Ticks tick_ = 0;
  std::vector<GncEvent> events_;
};

}  // namespace rvd

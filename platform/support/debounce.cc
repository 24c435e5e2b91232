// Leading-edge debouncing with a lock-out window (see debounce.h).
#include "mocap/platform/debounce.h"

namespace mocap::platform {

std::optional<ButtonChange> Debouncer::on_edge(bool pressed, std::int64_t t_ns) {
  raw_ = pressed;
  last_edge_ns_ = t_ns;
  if (t_ns < locked_until_ || pressed == stable_) return std::nullopt;
  stable_ = pressed;
  locked_until_ = t_ns + window_ns_;
  return ButtonChange{pressed, t_ns};
}

std::optional<ButtonChange> Debouncer::update(std::int64_t now_ns) {
  if (now_ns < locked_until_ || raw_ == stable_) return std::nullopt;
  // The burst settled in the other state: its last edge is when the change really happened.
  stable_ = raw_;
  locked_until_ = now_ns + window_ns_;
  return ButtonChange{raw_, last_edge_ns_};
}

}  // namespace mocap::platform

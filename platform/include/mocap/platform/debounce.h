// Debouncing button edges: the first edge of a burst is the press (so its time is exact), edges
// within the lock-out window after it are bounce, and the settled state is checked when the
// window ends (a burst that ends where it started was a glitch of one edge pair at most).
#pragma once

#include <cstdint>
#include <optional>

namespace mocap::platform {

struct ButtonChange {
  bool pressed = false;
  std::int64_t t_ns = 0;  // time of the edge that started the change
};

class Debouncer {
 public:
  explicit Debouncer(std::int64_t window_ns) : window_ns_(window_ns) {}

  // A raw edge (t never decreasing). Returns the debounced change it causes, if any.
  std::optional<ButtonChange> on_edge(bool pressed, std::int64_t t_ns);
  // Call now and then (every frame): settles the state once the window after the last accepted
  // change has passed, returning the change when bouncing left the line in the other state.
  std::optional<ButtonChange> update(std::int64_t now_ns);
  bool pressed() const { return stable_; }

 private:
  std::int64_t window_ns_;
  bool stable_ = false;  // debounced state
  bool raw_ = false;     // last edge seen
  std::int64_t locked_until_ = INT64_MIN;
  std::int64_t last_edge_ns_ = 0;
};

}  // namespace mocap::platform

// Between the frame loop and the web server's threads: RECORD and MARK pressed on a phone's page,
// and the box's state for the page. The loop never waits for the web side: presses are counters
// (lock-free), and the loop publishes its state only when no reader is copying it at that moment
// (the next iteration publishes again). Allocates nothing after construction.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>

#include <nlohmann/json.hpp>

#include "mocap/firmware/state_machine.h"
#include "mocap/platform/gpio.h"

namespace mocap::firmware {

// What the page shows of the box: fixed-size, copied whole.
struct BoxStatus {
  BoxState state = BoxState::starting;
  FaultCause fault = FaultCause::none;
  std::array<char, 256> fault_reason{};  // why (state fault only): the log's line, NUL-terminated
  bool recording = false;
  double recording_s = 0;       // seconds into the take (recording only)
  std::array<char, 64> take{};  // the take's folder name (recording only)
  std::int64_t marks = 0;       // MARKs of the take being recorded (0 when not recording)
  std::int64_t published = 0;   // how many times the loop published (0: not started yet)
};

class BoxControl {
 public:
  // Web side, any thread. Queues a tap of the button (press and release); never blocks.
  void press(platform::Button button);
  // The state the loop published last. Holds a lock only for the copy.
  BoxStatus status() const;

  // Frame loop only. Taps of `button` since the last call.
  int take_presses(platform::Button button);
  // Skipped (the loop goes on) while a reader holds the lock.
  void publish(const BoxStatus& status);

 private:
  std::array<std::atomic<std::uint32_t>, platform::kButtonCount> pressed_{};
  std::array<std::uint32_t, platform::kButtonCount> taken_{};  // the loop's
  mutable std::mutex mutex_;
  BoxStatus status_;
};

// The page's view of a status (GET /api/state): {"state", "marks", and while recording
// "recording_s" and "take", in a fault "fault" (why) and "fault_cause" (camera, disk, setup)}.
// Allocates (the web side's).
nlohmann::json status_json(const BoxStatus& status);

}  // namespace mocap::firmware

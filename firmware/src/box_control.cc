// The frame loop's hand-off to the web server (see box_control.h).
#include "mocap/firmware/box_control.h"

namespace mocap::firmware {

void BoxControl::press(platform::Button button) {
  pressed_[static_cast<std::size_t>(button)].fetch_add(1, std::memory_order_release);
}

BoxStatus BoxControl::status() const {
  const std::lock_guard lock(mutex_);
  return status_;
}

int BoxControl::take_presses(platform::Button button) {
  const auto i = static_cast<std::size_t>(button);
  const std::uint32_t now = pressed_[i].load(std::memory_order_acquire);
  const std::uint32_t taps = now - taken_[i];  // unsigned: right across a wrap-around
  taken_[i] = now;
  return static_cast<int>(taps);
}

void BoxControl::publish(const BoxStatus& status) {
  const std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  status_ = status;
}

nlohmann::json status_json(const BoxStatus& status) {
  nlohmann::json j = {{"state", std::string(state_name(status.state))}, {"marks", status.marks}};
  if (status.state == BoxState::recording) {
    j["recording_s"] = status.recording_s;
    j["take"] = status.take.data();
  }
  if (status.state == BoxState::fault) {
    static constexpr const char* kCauses[] = {"none", "camera", "disk", "setup"};
    j["fault_cause"] = kCauses[static_cast<std::size_t>(status.fault)];
    j["fault"] = status.fault_reason.data();
  }
  return j;
}

}  // namespace mocap::firmware

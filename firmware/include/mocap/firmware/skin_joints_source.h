// The skin-colour tracker (core tracking, paper §3) as the box's joints source (`tracker: skin`),
// smoothed (smoothed_joints_source.h). Its background is the empty hall: learned with
// learn_background() (the simulated platform renders one empty frame), or else from the first
// frame the source sees (the box at start-up, before the dancer steps in).
#pragma once

#include <memory>

#include "mocap/core/result.h"
#include "mocap/core/tracking/tracker.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/smoothed_joints_source.h"

namespace mocap::firmware {

class SkinJointsSource final : public SmoothedJointsSource {
 public:
  // Errors: a frame size the tracker refuses.
  static Result<std::unique_ptr<SkinJointsSource>> create(const BoxConfig& config,
                                                          const tracking::SkinModel& skin);

  Status learn_background(const platform::FrameView& empty_hall);
  const char* name() const override { return "skin"; }

 protected:
  Status track(const platform::FrameView& frame, tracking::TrackedFrame& raw) override;

 private:
  SkinJointsSource(std::unique_ptr<tracking::Tracker> tracker, BodyKind body, int lag);

  std::unique_ptr<tracking::Tracker> tracker_;
  bool background_ = false;
};

}  // namespace mocap::firmware

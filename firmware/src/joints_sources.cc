// The configured joints source (see joints_sources.h).
#include "mocap/firmware/joints_sources.h"

#include "mocap/firmware/network_joints_source.h"
#include "mocap/firmware/skin_joints_source.h"

namespace mocap::firmware {

Result<std::unique_ptr<JointsSource>> make_joints_source(const BoxConfig& config,
                                                         BoxModels& models) {
  if (config.tracker == TrackerKind::skin) {
    if (!models.skin) return Error{"the skin tracker's colour model is not loaded"};
    auto s = SkinJointsSource::create(config, *models.skin);
    if (!s) return Error{s.error()};
    return std::unique_ptr<JointsSource>(std::move(*s));
  }
  if (!models.detector || !models.landmarks) return Error{"the pose networks are not loaded"};
  auto s = NetworkJointsSource::create(config, std::move(*models.detector),
                                       std::move(*models.landmarks));
  models.detector.reset();
  models.landmarks.reset();
  if (!s) return Error{models.landmarks_path + ": " + s.error()};
  return std::unique_ptr<JointsSource>(std::move(*s));
}

}  // namespace mocap::firmware

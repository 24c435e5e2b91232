// The board's camera through libcamera: 640x480 (configurable) at a fixed frame rate, buffers
// allocated and mapped once, requests requeued, frames handed to the processing thread through a
// bounded queue. Builds against libcamera 0.0.3 (Debian 12) and newer releases.
#pragma once

#include <memory>
#include <string>

#include "mocap/core/result.h"
#include "mocap/platform/camera.h"

namespace mocap::platform {

struct LibcameraOptions {
  std::string camera_id;  // "" = the first camera libcamera lists
  int width = 640;
  int height = 480;
  int fps = 30;
  int buffer_count = 6;
  bool rotate_180 = false;  // camera mounted upside down  // requests in flight plus frames waiting
                            // for the processing thread
};

// Starts libcamera's CameraManager, finds and configures the camera. Errors: no camera at all,
// no camera with that id (the ids present are listed), configuration refused.
Result<std::unique_ptr<Camera>> open_libcamera(const LibcameraOptions& options);

// "major.minor.patch" of the libcamera the box was built against.
std::string libcamera_build_version();

}  // namespace mocap::platform

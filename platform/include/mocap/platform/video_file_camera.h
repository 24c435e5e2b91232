// A recorded video file as a camera (OpenCV VideoCapture): for `mocap process` and for replaying
// rehearsals on the host. Frames are decoded into preallocated BGR slots.
#pragma once

#include <memory>
#include <string>

#include "mocap/core/result.h"
#include "mocap/platform/camera.h"

namespace mocap::platform {

struct VideoFileInfo {
  int width = 0;
  int height = 0;
  double fps = 0;
  long frames = 0;  // as the container says; may be 0 when unknown
};

class VideoFileCamera : public Camera {
 public:
  virtual VideoFileInfo info() const = 0;
  // next_frame() returns `lost` at the end of the file; this tells the end from a decode error.
  virtual bool at_end() const = 0;
};

// Opens the file. The camera's timestamps are frame index / fps. Errors: missing file, a file
// OpenCV cannot decode, no frame rate.
Result<std::unique_ptr<VideoFileCamera>> open_video_file(const std::string& path);

}  // namespace mocap::platform

// Recovery at start-up: a take folder whose take.json still says "complete": false was cut off
// (power cut, kill). Its rows up to the last flush are on disk; recovery decodes the 3D of the
// frames that were still inside the decoder's lag, rebuilds take.bvh, marks the take
// "recovered": true and complete. Complete takes are never touched.
#pragma once

#include <string>
#include <vector>

namespace mocap::firmware {

struct RecoveredTake {
  std::string dir;
  bool ok = false;
  std::string error;  // why it could not be recovered (left as it is, retried next start)
  long long frames = 0;
  // 3D rows decoded at recovery: the frames inside the decoder's lag at the cut. The box's
  // pipeline, configured as take.json's "config" says (its pose prior included), decodes the
  // take's 2D rows again from frame 0, and joints3d.csv gains the rows after its last whole one;
  // those before stay as recorded (they had the image evidence, which is not on disk). This costs
  // the decoder's time over the whole take, once, at start-up.
  long long frames_3d_decoded = 0;
  std::string not_decoded;  // why those rows were not decoded (the take is recovered without them)
};

// Looks at every take folder directly under `output_dir`. Allocates; at start-up only.
std::vector<RecoveredTake> recover_takes(const std::string& output_dir);

// The box's log line for one: "recovered take DIR (N frames, M decoded now)" or why not.
std::string describe(const RecoveredTake& take);

}  // namespace mocap::firmware

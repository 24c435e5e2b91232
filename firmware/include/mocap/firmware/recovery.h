// Recovery at start-up: a take folder whose take.json still says "complete": false was cut off
// (power cut, kill). Its rows up to the last flush are on disk; recovery rebuilds take.bvh from
// them, marks the take "recovered": true and complete. Complete takes are never touched.
#pragma once

#include <string>
#include <vector>

namespace mocap::firmware {

struct RecoveredTake {
  std::string dir;
  bool ok = false;
  std::string error;  // why it could not be recovered (left as it is, retried next start)
  long long frames = 0;
};

// Looks at every take folder directly under `output_dir`. Allocates; at start-up only.
std::vector<RecoveredTake> recover_takes(const std::string& output_dir);

}  // namespace mocap::firmware

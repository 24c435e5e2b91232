// A second pass over a closed take that had no calibration pose (or whose calibration failed):
// its 2D joints decoded again from frame 0 with the link lengths the first pass ended with, where
// online the first frames were decoded with lengths still growing toward the true ones. Runs on
// a host (`mocap redecode`), after the take is copied off the box. What it gains, and the
// commands that measure it: docs/BOX.md, "A second pass for a take without the calibration pose".
//
// The take's joints3d.csv, take.bvh and take.json are rewritten, each through a temporary file
// and a rename, in that order; take.json gains "second_pass". A run cut short leaves every file
// whole, and running it again finishes the job (the passes give the same result every time).
// The image evidence the box's tracker gave the first pass is not on disk, so the second pass
// decodes without it (what that evidence adds end to end: docs/TRACKING.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/frame_geometry.h"
#include "mocap/core/result.h"
#include "mocap/firmware/take_files.h"
#include "mocap/firmware/take_pipeline.h"

namespace mocap::firmware {

struct RedecodeOptions {
  // The learned pose prior; "" = the one the take's config names (data_file_path).
  std::string prior;
};

struct RedecodeReport {
  BodyKind body = BodyKind::full;
  std::int64_t frames = 0;
  LinkLengths lengths{};  // the first pass's final lengths, px: known in the second
};

// Errors (nothing is then changed): take.json missing, unreadable or not marked complete (the
// box closes a take after a power cut when it next starts); a calibrated take (its lengths were
// known from the first frame already); joints2d.csv missing or with a bad row; the prior; the
// disk refusing a file.
Result<RedecodeReport> redecode_take(const std::string& dir, const RedecodeOptions& options);

// The take's joints2d.csv, every row's frame its row number. Errors name the file and the row.
Result<std::vector<Joints2Row>> read_joints2d_rows(const std::string& dir, BodyKind body);
// The 3D rows of every frame in `rows` (frame order), through a pipeline whose take has begun.
// Without image evidence or face sizes: they are not on disk.
std::vector<Pose3Row> decode_joints2d_rows(TakePipeline& pipeline,
                                           const std::vector<Joints2Row>& rows);

}  // namespace mocap::firmware

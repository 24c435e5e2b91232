// take.bvh: the take's skeleton (its link lengths, in metres, Y up) and per-frame rotations that
// put every joint where the take's 3D joints are. Standard HIERARCHY/MOTION text that Blender's
// importer and three.js's BVHLoader read: position channels on the root only, rotations
// "Zrotation Xrotation Yrotation" on every joint.
//
// The model's links are independent (the head turns apart from the shoulders), so a model joint
// with several links below it gets one BVH joint per link, all at its position: the root "waist"
// carries "torso" (to the neck), "left_pelvis" and "right_pelvis" (to the hips); the neck's
// links are "neck" (to the head, whose top is the neck's End Site), "left_clavicle" and
// "right_clavicle". Rest pose: facing +z, arms out to the sides (the dancer's left at +x).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/result.h"

namespace mocap::firmware {

using LinkLengthsM = std::array<double, kMaxLinks>;

// The BVH text of a take. `frames`: model joints per frame, take coordinates (metres). Each
// joint's rotation turns its rest link onto the frame's link; positions come back exactly when
// the frame's links have `lengths_m` (the take's joints do). Allocates.
std::string take_bvh_text(BodyKind body, const LinkLengthsM& lengths_m,
                          const std::vector<Joints3>& frames, double fps);
// The same in pieces, for writing a take of any length in constant memory: the HIERARCHY and
// MOTION header lines for `frames` frames, then one line per frame appended to `out`.
std::string take_bvh_header(BodyKind body, const LinkLengthsM& lengths_m, long frames, double fps);
void append_take_bvh_frame(std::string& out, BodyKind body, const LinkLengthsM& lengths_m,
                           const Joints3& frame);
// The per-link median length over the frames (for takes without calibration).
LinkLengthsM median_link_lengths(BodyKind body, const std::vector<Joints3>& frames);
// Which BVH joint (or "X:end" End Site) stands at each model joint, as core's BVH reader names
// them; for reading take.bvh back.
std::string take_bvh_joint_name(Joint j);

}  // namespace mocap::firmware

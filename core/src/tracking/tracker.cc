// The skin-colour tracker: frames in, joints out (see tracker.h).
#include "mocap/core/tracking/tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace mocap::tracking {
namespace {
PartOptions part_options(const TrackerConfig& c) {
  PartOptions p = c.parts;
  p.body = c.body;
  return p;
}
}  // namespace

Tracker::Tracker(const TrackerConfig& config, const SkinModel& skin)
    : config_(config),
      skin_(skin),
      lut_(skin, config.gold),
      classifier_(config.width, config.height, lut_, config.background),
      masks_(make_cell_masks(config.width, config.height)),
      skin_blobs_(config.max_runs, config.max_blobs),
      gold_blobs_(config.max_runs, config.max_blobs),
      parts_(part_options(config)),
      joints_(config.body, config.joints) {}

Result<std::unique_ptr<Tracker>> Tracker::create(const TrackerConfig& config,
                                                 const SkinModel& skin) {
  if (config.width <= 0 || config.height <= 0 || config.width % 2 || config.height % 2)
    return Error{"tracker: frame size " + std::to_string(config.width) + "x" +
                 std::to_string(config.height) + " must be positive and even"};
  if (config.width > 2 * 32767 || config.height > 2 * 32767)
    return Error{"tracker: frame too large"};
  if (config.max_runs <= 0 || config.max_blobs <= 0)
    return Error{"tracker: max_runs and max_blobs must be positive"};
  return std::unique_ptr<Tracker>(new Tracker(config, skin));
}

Status Tracker::learn_background(const ImageView& view) {
  if (auto s = check_view(view, config_.width, config_.height); !s) return s;
  classifier_.learn_background(view);
  if (config_.reference_luma > 0) {
    gain_ = std::clamp(classifier_.background_luma() / config_.reference_luma, 0.2f, 5.0f);
    lut_.rebuild(skin_, config_.gold, gain_);
  }
  return Ok{};
}

Status Tracker::track(const ImageView& view, TrackedFrame& out) {
  if (auto s = check_view(view, config_.width, config_.height); !s) return s;
  classifier_.classify(view, masks_);
  const int min_cells = config_.parts.min_blob_cells;
  skin_blobs_.label(masks_.skin.data(), masks_.width, masks_.height, min_cells);
  gold_blobs_.label(masks_.gold.data(), masks_.width, masks_.height, min_cells);
  parts_.update(skin_blobs_, gold_blobs_, joints_.has_torso() ? &joints_.torso_quad() : nullptr,
                out.evidence);
  joints_.estimate(parts_, out.joints);
  out.frame = frames_++;
  out.all_parts_found = parts_.all_found();
  out.outliers = 0;
  const PartState& face = parts_.part(Part::head);
  out.face_size = face.status == PartStatus::found && !face.merged
                      ? std::sqrt(face.area_seen)
                      : std::numeric_limits<float>::quiet_NaN();
  return Ok{};
}

}  // namespace mocap::tracking

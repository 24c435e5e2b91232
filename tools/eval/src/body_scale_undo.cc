// Undoing a pinhole camera's body scale in a scene's 2D (see body_scale_undo.h).
#include "mocap/eval/body_scale_undo.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace mocap::eval {
namespace {

const Eigen::Vector2f kCentre(kImageWidth / 2.0f, kImageHeight / 2.0f);

float median(std::vector<float> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The lower ankle's row over the first second (the calibration pose's length): the true one at
// z = 0, or the observed one.
float reference_row(const Scene& scene, bool from_truth) {
  const auto frames = std::min(scene.observed.size(),
                               static_cast<std::size_t>(std::max(1.0, std::round(scene.fps))));
  std::vector<float> rows;
  for (std::size_t i = 0; i < frames; ++i) {
    float row = -1e30f;
    for (Joint j : {Joint::left_ankle, Joint::right_ankle}) {
      const auto k = index(j);
      row = std::max(row, from_truth ? -scene.truth[i][k].y() : scene.observed[i][k].y());
    }
    rows.push_back(row);
  }
  return median(std::move(rows));
}

float first_second_median(const Scene& scene, const std::vector<float>& values) {
  const auto frames =
      std::min(values.size(), static_cast<std::size_t>(std::max(1.0, std::round(scene.fps))));
  return median(
      std::vector<float>(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(frames)));
}

const char* mode_name(BodyScaleMode m) {
  switch (m) {
    case BodyScaleMode::none: return "none";
    case BodyScaleMode::truth: return "truth";
    case BodyScaleMode::floor: return "floor";
    case BodyScaleMode::face: return "face";
  }
  return "none";
}

}  // namespace

Result<nlohmann::json> undo_body_scale(Scene& scene, const BodyScaleOptions& options,
                                       bool reference_from_truth) {
  nlohmann::json report;
  if (options.mode == BodyScaleMode::none) return report;
  const double d = scene.camera_distance_px;
  if (!(d > 0))
    return Error{"undoing the body's scale needs a pinhole camera to undo (--perspective)"};
  // The magnification a pinhole camera gives the waist: what the 2D is divided by.
  std::vector<float> truth_scale(scene.observed.size());
  for (std::size_t i = 0; i < truth_scale.size(); ++i)
    truth_scale[i] = static_cast<float>(d / (d - scene.truth[i][index(Joint::waist)].z()));
  std::vector<float> scale = truth_scale;
  report["mode"] = mode_name(options.mode);
  if (options.mode == BodyScaleMode::floor || options.mode == BodyScaleMode::face) {
    const bool floor = options.mode == BodyScaleMode::floor;
    BodyScaleConfig config;
    config.source = floor ? ScaleSource::floor : ScaleSource::face;
    config.principal_point = kCentre;
    config.half_window = options.half_window;
    config.quantile = options.quantile;
    // The face: its size, as the tracker measures it, is its magnification (at the head joint)
    // with a relative error of face_error a frame; the reference, its size at z = 0 (1 px
    // there), or its median over the first second.
    std::vector<float> faces(scene.observed.size(), 0.0f);
    if (!floor) {
      std::mt19937_64 rng(options.seed);
      std::normal_distribution<double> unit(0.0, 1.0);
      for (std::size_t i = 0; i < faces.size(); ++i)
        faces[i] = static_cast<float>(d / (d - scene.truth[i][index(Joint::head)].z()) *
                                      (1.0 + options.face_error * unit(rng)));
    }
    config.reference = floor                  ? reference_row(scene, reference_from_truth)
                       : reference_from_truth ? 1.0f
                                              : first_second_median(scene, faces);
    if (auto ok = validate(config); !ok) return Error{ok.error()};
    BodyScale follower(config);
    std::size_t n = 0;
    for (std::size_t i = 0; i < scene.observed.size(); ++i)
      if (follower.push(scene.observed[i], faces[i], scale[n])) ++n;
    while (follower.flush(scale[n])) ++n;
    std::vector<float> error(scale.size());
    double sum = 0;
    for (std::size_t i = 0; i < scale.size(); ++i) {
      error[i] = std::abs(scale[i] / truth_scale[i] - 1.0f);
      sum += error[i];
    }
    std::sort(error.begin(), error.end());
    report[floor ? "reference_row_px" : "reference_size"] = config.reference;
    if (!floor) report["face_error"] = options.face_error;
    report["half_window"] = config.half_window;
    report["quantile"] = config.quantile;
    report["mean_error"] = sum / static_cast<double>(error.size());
    report["p95_error"] =
        error[static_cast<std::size_t>(0.95 * static_cast<double>(error.size() - 1))];
  }
  for (std::size_t i = 0; i < scene.observed.size(); ++i)
    BodyScale::unscale(scene.observed[i], scale[i], kCentre);
  return report;
}

}  // namespace mocap::eval

// `mocap track-eval`'s camera (see track_eval_film.h).
#include "track_eval_film.h"

#include <opencv2/imgproc.hpp>

#include "mocap/core/tracking/tracker.h"
#include "mocap/eval/drawn_dancer.h"

namespace mocap::eval {
namespace {

Eigen::Vector2f seen_at(const Eigen::Vector3f& p) { return {p.x(), -p.y()}; }

sim::StillPose empty_hall_pose() {
  Joints3 away = sim::zero_joints();
  for (auto& p : away) p = Eigen::Vector3f(-1e5f, 0, 0);
  return sim::StillPose(away, 1.0);
}

}  // namespace

TrackEvalFilm::TrackEvalFilm(const Scene& scene, std::size_t frames,
                             const TrackEvalOptions& options, double hold_s, double blend_s)
    : scene_(scene),
      options_(options),
      poses_(std::vector<Joints3>(scene.truth.begin(),
                                  scene.truth.begin() + static_cast<std::ptrdiff_t>(frames)),
             scene.fps),
      calibration_first_(poses_, hold_s, blend_s),
      empty_(empty_hall_pose()) {}

Result<std::unique_ptr<TrackEvalFilm>> TrackEvalFilm::create(const Scene& scene, std::size_t frames,
                                                             const TrackEvalOptions& options,
                                                             bool calibration_first, double hold_s,
                                                             double blend_s) {
  std::unique_ptr<TrackEvalFilm> f(new TrackEvalFilm(scene, frames, options, hold_s, blend_s));
  const tracking::TrackerConfig frame_size;
  f->background_.create(frame_size.height, frame_size.width, CV_8UC3);
  f->bgr_.create(frame_size.height, frame_size.width, CV_8UC3);
  if (options.drawn) {
    draw_background(f->background_, options.look.seed);
    return f;
  }
  sim::CameraOptions co;
  co.fps = scene.fps;
  auto tone = sim::skin_tone(options.skin_tone);
  if (!tone) return Error{tone.error()};
  auto dress = sim::costume_colour(options.costume);
  if (!dress) return Error{dress.error()};
  co.look.skin = *tone;
  co.look.costume = *dress;
  co.look.light_level = options.light_level;
  co.pinhole_distance_px = scene.camera_distance_px;
  const sim::PoseSource& filmed =
      calibration_first ? static_cast<const sim::PoseSource&>(f->calibration_first_) : f->poses_;
  auto cam = sim::SimulatedCamera::create(co, filmed);
  if (!cam) return Error{"camera: " + cam.error()};
  f->camera_.emplace(std::move(*cam));
  auto cam0 = sim::SimulatedCamera::create(co, f->empty_);
  if (!cam0) return Error{"camera: " + cam0.error()};
  f->empty_camera_.emplace(std::move(*cam0));
  sim::FrameTruth t0 = f->empty_camera_->allocate_truth();
  if (auto s = f->empty_camera_->capture(f->background_, t0); !s) return Error{s.error()};
  f->truth_frame_ = f->camera_->allocate_truth();
  return f;
}

Result<bool> TrackEvalFilm::capture(std::size_t i, Joints3& truth3, Joints2& truth2) {
  if (!camera_) {
    draw_frame(bgr_, background_, scene_.truth[i], options_.look, static_cast<int>(i));
    truth3 = scene_.truth[i];
    for (int k = 0; k < kJointCount; ++k)
      truth2[static_cast<std::size_t>(k)] = seen_at(truth3[static_cast<std::size_t>(k)]);
    return true;
  }
  if (camera_->finished()) return false;
  if (auto s = camera_->capture(bgr_, truth_frame_); !s) return Error{"camera: " + s.error()};
  truth3 = truth_frame_.joints3;
  truth2 = truth_frame_.joints2;
  return true;
}

tracking::ImageView TrackEvalFilm::view_of(const cv::Mat& m) {
  if (!options_.i420)
    return tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                                 static_cast<int>(m.step));
  cv::cvtColor(m, yuv_, cv::COLOR_BGR2YUV_I420);
  return tracking::i420_view(yuv_.data, m.cols, m.rows);
}

}  // namespace mocap::eval

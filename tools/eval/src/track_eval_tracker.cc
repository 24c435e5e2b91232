// `mocap track-eval`'s tracker (see track_eval_tracker.h).
#include "track_eval_tracker.h"

#include <array>

#include "mocap/eval/keypoint_snapshot.h"
#include "mocap/eval/track_snapshot.h"

namespace mocap::eval {

Result<std::unique_ptr<TrackEvalTracker>> TrackEvalTracker::create(
    const TrackEvalOptions& options, const tracking::SkinModel& skin) {
  auto t = std::make_unique<TrackEvalTracker>();
  t->body_ = options.body;
  tracking::TrackerConfig tc;
  tc.body = options.body;
  if (const NetworkTracking* net = options.network) {
    keypoints::KeypointTrackerConfig kc = net->config;
    kc.width = tc.width;
    kc.height = tc.height;
    kc.body = options.body;
    auto made = keypoints::KeypointTracker::create(kc, net->detector, net->landmarks);
    if (!made) return Error{made.error()};
    t->network_ = std::move(*made);
    t->smoother_ = net->smoother;
  } else {
    auto made = tracking::Tracker::create(tc, skin);
    if (!made) return Error{made.error()};
    t->skin_ = std::move(*made);
  }
  t->smoother_.body = options.body;
  t->smoother_.lag = options.lag;
  return t;
}

Status TrackEvalTracker::learn_background(const tracking::ImageView& view) {
  return skin_ ? skin_->learn_background(view) : Status(Ok{});
}

Status TrackEvalTracker::track(const tracking::ImageView& view, tracking::TrackedFrame& out) {
  return network_ ? network_->track(view, out) : skin_->track(view, out);
}

void TrackEvalTracker::add_to_fit(const tracking::TrackedFrame& r, const Joints3& truth3,
                                  const Joints2& truth2, keypoints::KeypointJointFit& fit) const {
  if (!network_ || !network_->found() || r.joints.flags[0] == tracking::JointFlag::lost) return;
  std::array<float, kJointCount> z;
  for (int k = 0; k < kJointCount; ++k)
    z[static_cast<std::size_t>(k)] = truth3[static_cast<std::size_t>(k)].z();
  fit.add(keypoints::joint_bases(network_->landmarks()), truth2, &z);
}

Status TrackEvalTracker::write_snapshot(const std::string& path, const cv::Mat& bgr,
                                        const tracking::TrackedFrame& r,
                                        const Joints2& truth2) const {
  return network_ ? write_keypoint_snapshot(path, bgr, *network_, r, body_, &truth2)
                  : write_track_snapshot(path, bgr, *skin_, r);
}

void TrackEvalTracker::report(nlohmann::json& j, float depth_weight) const {
  if (network_) {
    const keypoints::KeypointTrackerStats& ks = network_->stats();
    j["keypoints"] = {{"network_frames", ks.network_frames},
                      {"detector_runs", ks.detector_runs},
                      {"lost_frames", ks.lost_frames},
                      {"people_seen_max", ks.people_seen_max},
                      {"interval", network_->config().interval},
                      {"heatmap_refinement", network_->config().heatmap_refinement},
                      {"depth_cues", network_->config().depth_cues},
                      {"depth_weight", depth_weight},
                      {"multiply_adds_landmarks", network_->landmarker().network().multiply_adds()},
                      {"multiply_adds_detector", network_->detector().network().multiply_adds()}};
    j["smoother"] = {{"measurement_px", smoother_.measurement_px},
                     {"acceleration_px", smoother_.acceleration_px}};
    return;
  }
  j["exposure_gain"] = skin_->exposure_gain();
  const tracking::JointModel& jm = skin_->joint_estimator().model();
  j["joint_model"] = {{"head", {jm.head.h, jm.head.v}},
                      {"neck", {jm.neck.h, jm.neck.v}},
                      {"shoulder_width", jm.shoulder_width},
                      {"shoulder_drop", jm.shoulder_drop},
                      {"waist", {jm.waist.h, jm.waist.v}},
                      {"hip_width", jm.hip_width},
                      {"hip_drop", jm.hip_drop},
                      {"elbow_along", jm.elbow_along},
                      {"wrist_along", jm.wrist_along},
                      {"ankle", {jm.ankle.h, jm.ankle.v}}};
}

void write_trace_header(std::ostream& out, BodyKind body) {
  out << "frame";
  for (int p = 0; p < tracking::kPartCount; ++p)
    out << "," << tracking::part_name(static_cast<tracking::Part>(p));
  for (int k = 0; k < joint_count(body); ++k) out << "," << joint_name(static_cast<Joint>(k));
  out << ",cues\n";
}

void write_trace_row(std::ostream& out, std::size_t frame, const tracking::Tracker& tracker,
                     const TrackScores& scores, const tracking::TrackedFrame& r, BodyKind body) {
  out << frame;
  for (int p = 0; p < tracking::kPartCount; ++p) {
    const auto& ps = tracker.parts().part(static_cast<tracking::Part>(p));
    out << ","
        << "FPL"[static_cast<int>(ps.status)] << (ps.merged ? "m" : "");
  }
  for (int k = 0; k < joint_count(body); ++k) out << "," << scores.last_tracked_error(k);
  out << "," << r.evidence.cue_count << "\n";
}

}  // namespace mocap::eval

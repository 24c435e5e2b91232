// `mocap track-eval`: film, track, smooth, reconstruct, score.
#include "mocap/eval/track_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "mocap/core/body_scale.h"
#include "mocap/core/bvh.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/link_lengths.h"
#include "mocap/core/scene.h"
#include "mocap/core/skeleton_map.h"
#include "mocap/core/tracking/tracker.h"
#include "mocap/eval/keypoint_snapshot.h"
#include "mocap/eval/metrics.h"
#include "mocap/eval/part_sizes.h"
#include "mocap/eval/track_snapshot.h"
#include "mocap/firmware/calibration.h"
#include "mocap/sim/pose_source.h"
#include "mocap/sim/simulated_camera.h"

namespace mocap::eval {
namespace {

Eigen::Vector2f image_of(const Eigen::Vector3f& p) { return {p.x(), -p.y()}; }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(
      std::clamp(q * static_cast<double>(v.size() - 1), 0.0, static_cast<double>(v.size() - 1)));
  return v[i];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
}

nlohmann::json error_json(const std::vector<std::vector<double>>& per_joint, BodyKind body) {
  nlohmann::json j, joints;
  std::vector<double> all;
  for (int k = 0; k < joint_count(body); ++k) {
    const auto& e = per_joint[static_cast<std::size_t>(k)];
    all.insert(all.end(), e.begin(), e.end());
    joints[std::string(joint_name(static_cast<Joint>(k)))] = {{"mean", mean(e)},
                                                              {"p95", percentile(e, 0.95)}};
  }
  j["error_px_mean"] = mean(all);
  j["error_px_p95"] = percentile(all, 0.95);
  j["joints"] = joints;
  return j;
}

}  // namespace

bool cue_matches_truth(const OcclusionCue& cue, const Joints3& truth) {
  const auto depth_at = [&](int l) {
    const Eigen::Vector3f& a =
        truth[static_cast<std::size_t>(index(kLinks[static_cast<std::size_t>(l)].parent))];
    const Eigen::Vector3f& b =
        truth[static_cast<std::size_t>(index(kLinks[static_cast<std::size_t>(l)].child))];
    const Eigen::Vector2f a2 = image_of(a), d = image_of(b) - a2;
    const float t = d.squaredNorm() > 1e-6f
                        ? std::clamp((cue.at - a2).dot(d) / d.squaredNorm(), 0.0f, 1.0f)
                        : 0.5f;
    return a.z() + t * (b.z() - a.z());
  };
  return depth_at(cue.front) > depth_at(cue.back);
}

Result<nlohmann::json> run_track_eval(std::string_view bvh_text, const tracking::SkinModel& skin,
                                      const TrackEvalOptions& options) {
  auto clip = parse_bvh(bvh_text);
  if (!clip) return Error{"BVH: " + clip.error()};
  auto map = map_skeleton(*clip, BodyKind::full, options.map);
  if (!map) return Error{"skeleton: " + map.error()};
  SceneOptions so;
  so.body = BodyKind::full;  // the whole dancer is filmed, whatever is tracked
  so.noise_px = 0;
  so.perspective_distance_px = options.pinhole_distance_m * 1000.0 / kMmPerPx;
  auto scene = make_scene(model_positions(*clip, *map), clip->frame_time, so);
  if (!scene) return Error{"scene: " + scene.error()};
  const BodyKind body = options.body;
  std::size_t frames = scene->truth.size();
  if (options.max_frames > 0)
    frames = std::min(frames, static_cast<std::size_t>(options.max_frames));

  tracking::TrackerConfig tc;
  tc.body = body;
  const bool calibrating = options.init == InitMode::lengths;
  if (calibrating && options.drawn)
    return Error{"--init lengths films the calibration pose: it needs the simulated camera"};
  if (options.pinhole_distance_m > 0 && options.drawn)
    return Error{"a pinhole camera is the simulated camera's: not with the drawn stand-in"};
  if (options.follow_scale && !calibrating)
    return Error{
        "the body's scale is followed from the calibration pose: it needs --init "
        "lengths"};
  // The tracker: the pose network, or the skin tracker.
  const NetworkTracking* net = options.network;
  std::unique_ptr<tracking::Tracker> tracker;
  std::unique_ptr<keypoints::KeypointTracker> network;
  tracking::SmootherOptions smo;
  if (net) {
    keypoints::KeypointTrackerConfig kc = net->config;
    kc.width = tc.width;
    kc.height = tc.height;
    kc.body = body;
    auto made = keypoints::KeypointTracker::create(kc, net->detector, net->landmarks);
    if (!made) return Error{made.error()};
    network = std::move(*made);
    smo = net->smoother;
  } else {
    auto made = tracking::Tracker::create(tc, skin);
    if (!made) return Error{made.error()};
    tracker = std::move(*made);
  }
  smo.body = body;
  smo.lag = options.lag;
  tracking::FixedLagSmoother smoother(smo);
  DecoderConfig dc;
  dc.body = body;
  dc.lag = options.lag;
  dc.fps = static_cast<float>(scene->fps);
  dc.noise_px = 2.0f;
  if (net) dc.scale_evidence_weight = net->depth_weight;
  // The same tracked joints through two decoders: without the image's depth evidence and with it.
  FlipDecoder decoder(dc), decoder_ev(dc);
  const auto add_costs = [&](FlipDecoder& d) {
    for (const UnaryCost* u : options.unary_costs) d.add_unary_cost(u);
  };
  add_costs(decoder);
  add_costs(decoder_ev);

  cv::Mat background(tc.height, tc.width, CV_8UC3), bgr(tc.height, tc.width, CV_8UC3), yuv;
  const auto view_of = [&](const cv::Mat& m) {
    if (!options.i420)
      return tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                                   static_cast<int>(m.step));
    cv::cvtColor(m, yuv, cv::COLOR_BGR2YUV_I420);
    return tracking::i420_view(yuv.data, m.cols, m.rows);
  };
  // The simulated camera films the clip; an empty hall first (the dancer off stage) for the
  // background, as the box would take it before RECORD.
  sim::CameraOptions co;
  const sim::ClipPoses poses(
      std::vector<Joints3>(scene->truth.begin(),
                           scene->truth.begin() + static_cast<std::ptrdiff_t>(frames)),
      scene->fps);
  // --init lengths: the box's take. The dancer holds the calibration pose for the box's window,
  // moves into the clip's first pose, then dances; the decoder gets the lengths the box's
  // calibration measures on the tracked window. Only the clip's frames are scored.
  constexpr double kHoldS = 1.0, kBlendS = 0.5;
  const sim::CalibrationThenClip calibration_first(poses, kHoldS, kBlendS);
  const auto window = static_cast<std::size_t>(std::lround(kHoldS * scene->fps));
  const std::size_t lead =
      calibrating ? static_cast<std::size_t>(std::lround((kHoldS + kBlendS) * scene->fps)) : 0;
  const sim::PoseSource& filmed =
      calibrating ? static_cast<const sim::PoseSource&>(calibration_first) : poses;
  frames += lead;
  std::vector<Joints2> window_joints;
  std::vector<ImageEvidence> window_evidence;
  std::vector<float> window_faces;
  window_joints.reserve(window);
  window_evidence.reserve(window);
  firmware::Calibration calibration;
  Joints3 off_stage = sim::zero_joints();
  for (auto& p : off_stage) p = Eigen::Vector3f(-1e5f, 0, 0);
  const sim::StillPose empty(off_stage, 1.0);
  std::optional<sim::SimulatedCamera> camera, empty_camera;
  if (!options.drawn) {
    co.fps = scene->fps;
    auto tone = sim::skin_tone(options.skin_tone);
    if (!tone) return Error{tone.error()};
    auto dress = sim::costume_colour(options.costume);
    if (!dress) return Error{dress.error()};
    co.look.skin = *tone;
    co.look.costume = *dress;
    co.look.light_level = options.light_level;
    co.pinhole_distance_px = scene->camera_distance_px;
    auto cam = sim::SimulatedCamera::create(co, filmed);
    if (!cam) return Error{"camera: " + cam.error()};
    camera.emplace(std::move(*cam));
    auto cam0 = sim::SimulatedCamera::create(co, empty);
    if (!cam0) return Error{"camera: " + cam0.error()};
    empty_camera.emplace(std::move(*cam0));
    sim::FrameTruth t0 = empty_camera->allocate_truth();
    if (auto s = empty_camera->capture(background, t0); !s) return Error{s.error()};
  } else {
    draw_background(background, options.look.seed);
  }
  sim::FrameTruth truth_frame = camera ? camera->allocate_truth() : sim::FrameTruth{};
  std::vector<Joints3> truth3(frames);
  std::vector<Joints2> truth2(frames);  // what the camera shows (a pinhole camera's differs)
  PartSizeRecorder part_sizes;
  if (tracker)
    if (auto s = tracker->learn_background(view_of(background)); !s) return Error{s.error()};

  std::vector<std::vector<double>> err_raw(kJointCount), err_smooth(kJointCount);
  int found = 0, cues = 0, cues_right = 0, outliers = 0, predicted_joint_frames = 0;
  long long depth_cues = 0, depth_signed = 0, depth_right = 0;
  double depth_sq = 0;
  double cue_conf_right = 0, cue_conf = 0;
  double track_us = 0;
  MetricsAccumulator metrics(body, scene->mm_per_px), metrics_ev(body, scene->mm_per_px);
  std::vector<tracking::TrackedFrame> raw(frames);
  // A pinhole camera shows the calibration pose at the scale of its own distance, and the
  // decoder's lengths (and the box's metres per pixel) come from there: its poses are scored
  // after taking that scale off, as the box's metric take would be. 1 otherwise.
  const auto calibration_scale = [&] {
    const double d = scene->camera_distance_px;
    if (!calibrating || !(d > 0)) return 1.0;
    return d / (d - truth3[0][static_cast<std::size_t>(index(Joint::waist))].z());
  };
  const auto add_pose = [&](MetricsAccumulator& m, const PoseEstimate& pose) {
    if (static_cast<std::size_t>(pose.frame) < lead) return;
    Joints3 joints = pose.joints;
    const auto s = static_cast<float>(calibration_scale());
    for (Eigen::Vector3f& p : joints) p /= s;
    m.add(truth3[static_cast<std::size_t>(pose.frame)], joints);
  };
  // What the decoders were fed, for --second-pass.
  std::vector<std::pair<Joints2, ImageEvidence>> fed;
  const bool second_pass = options.second_pass && options.init == InitMode::none;
  const auto decode = [&](const Joints2& joints, const ImageEvidence& evidence) {
    if (second_pass) fed.emplace_back(joints, evidence);
    PoseEstimate pose;
    if (decoder.push(joints, nullptr, pose)) add_pose(metrics, pose);
    if (decoder_ev.push(joints, &evidence, pose)) add_pose(metrics_ev, pose);
  };
  // As the box's TakePipeline: with the body scale the frames wait for their scale.
  std::optional<BodyScale> follower;
  const Eigen::Vector2f principal_point(static_cast<float>(tc.width) / 2,
                                        static_cast<float>(tc.height) / 2);
  struct Waiting {
    Joints2 joints;
    ImageEvidence evidence;
  };
  std::deque<Waiting> waiting;
  std::vector<float> body_scales;
  const auto release = [&](float scale) {
    auto& [joints, evidence] = waiting.front();
    BodyScale::unscale(joints, scale, principal_point);
    body_scales.push_back(scale);
    decode(joints, evidence);
    waiting.pop_front();
  };
  const auto to_decoders = [&](const Joints2& joints, const ImageEvidence& evidence,
                               float face_size) {
    if (!follower) return decode(joints, evidence);
    waiting.push_back({joints, evidence});
    float scale = 1;
    if (follower->push(joints, face_size, scale)) release(scale);
  };
  const auto score_smoothed = [&](const tracking::TrackedFrame& s) {
    const auto i = static_cast<std::size_t>(s.frame);
    outliers += s.outliers;
    if (i >= lead)
      for (int k = 0; k < joint_count(body); ++k)
        err_smooth[static_cast<std::size_t>(k)].push_back(
            (s.joints.joints[static_cast<std::size_t>(k)] - truth2[i][static_cast<std::size_t>(k)])
                .norm());
    if (!calibrating || i >= window) return to_decoders(s.joints.joints, s.evidence, s.face_size);
    // As the box: the window's frames wait for the calibration, then go to the decoders.
    window_joints.push_back(s.joints.joints);
    window_evidence.push_back(s.evidence);
    window_faces.push_back(s.face_size);
    if (window_joints.size() < window) return;
    calibration = firmware::calibrate(window_joints, body, kSubjectHeightM);
    if (calibration.calibrated) {
      decoder.set_known_lengths(calibration.lengths);
      decoder_ev.set_known_lengths(calibration.lengths);
    }
    if (options.follow_scale && calibration.calibrated) {
      // As TakePipeline: the floor's row, or the face's median size from the first held frame.
      BodyScaleConfig c;
      c.source = body == BodyKind::full ? ScaleSource::floor : ScaleSource::face;
      c.principal_point = principal_point;
      const auto first =
          std::min(static_cast<std::size_t>(std::max(calibration.first_pose_frame, 0)), window);
      std::vector<float> scratch(window);
      c.reference =
          c.source == ScaleSource::floor
              ? calibration.floor_row
              : face_reference_size(
                    std::span<const float>(window_faces).subspan(first, window - first), scratch);
      if (validate(c).ok()) follower.emplace(c);
    }
    for (std::size_t f = 0; f < window; ++f)
      to_decoders(window_joints[f], window_evidence[f], window_faces[f]);
  };
  tracking::TrackedFrame smooth;
  std::ofstream trace;
  if (!options.trace_path.empty() && tracker) {
    trace.open(options.trace_path);
    trace << "frame";
    for (int p = 0; p < tracking::kPartCount; ++p)
      trace << "," << tracking::part_name(static_cast<tracking::Part>(p));
    for (int k = 0; k < joint_count(body); ++k) trace << "," << joint_name(static_cast<Joint>(k));
    trace << ",cues\n";
  }
  for (std::size_t i = 0; i < frames; ++i) {
    if (camera) {
      if (camera->finished()) {
        frames = i;
        break;
      }
      if (auto s = camera->capture(bgr, truth_frame); !s) return Error{"camera: " + s.error()};
      truth3[i] = truth_frame.joints3;
      truth2[i] = truth_frame.joints2;
    } else {
      draw_frame(bgr, background, scene->truth[i], options.look, static_cast<int>(i));
      truth3[i] = scene->truth[i];
      for (int k = 0; k < kJointCount; ++k)
        truth2[i][static_cast<std::size_t>(k)] = image_of(truth3[i][static_cast<std::size_t>(k)]);
    }
    const tracking::ImageView view = view_of(bgr);
    const auto t0 = std::chrono::steady_clock::now();
    if (auto s = network ? network->track(view, raw[i]) : tracker->track(view, raw[i]); !s)
      return Error{s.error()};
    if (tracker) part_sizes.add(tracker->parts());
    if (i >= lead)
      track_us +=
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (network && options.fit && i >= lead && network->found() &&
        raw[i].joints.flags[0] != tracking::JointFlag::lost) {
      std::array<float, kJointCount> z;
      for (int k = 0; k < kJointCount; ++k)
        z[static_cast<std::size_t>(k)] = truth3[i][static_cast<std::size_t>(k)].z();
      options.fit->add(keypoints::joint_bases(network->landmarks()), truth2[i], &z);
    }
    if (i == 0 && options.init == InitMode::truth) {
      decoder.set_initial_pose(truth3[0]);
      decoder_ev.set_initial_pose(truth3[0]);
      if (tracker) tracker->calibrate(truth2[0]);
    }
    if (!options.snapshot_path.empty() && static_cast<int>(i) == options.snapshot_frame) {
      auto s = network ? write_keypoint_snapshot(options.snapshot_path, bgr, *network, raw[i], body,
                                                 &truth2[i])
                       : write_track_snapshot(options.snapshot_path, bgr, *tracker, raw[i]);
      if (!s) return Error{s.error()};
    }
    const tracking::TrackedFrame& r = raw[i];
    if (i >= lead) found += r.all_parts_found;
    for (int k = 0; i >= lead && k < joint_count(body); ++k) {
      err_raw[static_cast<std::size_t>(k)].push_back(
          (r.joints.joints[static_cast<std::size_t>(k)] - truth2[i][static_cast<std::size_t>(k)])
              .norm());
      predicted_joint_frames +=
          r.joints.flags[static_cast<std::size_t>(k)] != tracking::JointFlag::seen;
    }
    for (int c = 0; i >= lead && c < r.evidence.cue_count; ++c) {
      const OcclusionCue& cue = r.evidence.cues[static_cast<std::size_t>(c)];
      const bool right = cue_matches_truth(cue, truth3[i]);
      ++cues;
      cues_right += right;
      cue_conf += cue.confidence;
      cue_conf_right += right ? cue.confidence : 0.0;
    }
    // The network's depth cues against the true depths: the sign, where the truth is at least a
    // tenth of the link's length out of the image plane, and the error.
    for (int c = 0; i >= lead && c < r.evidence.scale_cue_count; ++c) {
      const ScaleCue& cue = r.evidence.scale_cues[static_cast<std::size_t>(c)];
      const Eigen::Vector3f& a = truth3[i][static_cast<std::size_t>(cue.joint)];
      const Eigen::Vector3f& b = truth3[i][static_cast<std::size_t>(cue.reference)];
      const float dz = a.z() - b.z();
      depth_sq += static_cast<double>((cue.depth_px - dz) * (cue.depth_px - dz));
      ++depth_cues;
      if (std::abs(dz) < 0.1f * (a - b).norm()) continue;
      ++depth_signed;
      depth_right += (cue.depth_px > 0) == (dz > 0);
    }
    if (trace.is_open()) {
      trace << i;
      for (int p = 0; p < tracking::kPartCount; ++p) {
        const auto& ps = tracker->parts().part(static_cast<tracking::Part>(p));
        trace << ","
              << "FPL"[static_cast<int>(ps.status)] << (ps.merged ? "m" : "");
      }
      for (int k = 0; k < joint_count(body); ++k)
        trace << "," << err_raw[static_cast<std::size_t>(k)].back();
      trace << "," << r.evidence.cue_count << "\n";
    }
    if (smoother.push(r, smooth)) score_smoothed(smooth);
  }
  while (smoother.flush(smooth)) score_smoothed(smooth);
  for (float scale = 1; follower && follower->flush(scale);) release(scale);
  PoseEstimate pose;
  while (decoder.flush(pose)) add_pose(metrics, pose);
  while (decoder_ev.flush(pose)) add_pose(metrics_ev, pose);
  // As `mocap redecode`: the same joints again, the first pass's final lengths known.
  MetricsAccumulator metrics2(body, scene->mm_per_px), metrics2_ev(body, scene->mm_per_px);
  if (second_pass) {
    FlipDecoder again(dc), again_ev(dc);
    add_costs(again);
    add_costs(again_ev);
    again.set_known_lengths(decoder.lengths());
    again_ev.set_known_lengths(decoder_ev.lengths());
    for (const auto& [joints, evidence] : fed) {
      if (again.push(joints, nullptr, pose)) add_pose(metrics2, pose);
      if (again_ev.push(joints, &evidence, pose)) add_pose(metrics2_ev, pose);
    }
    while (again.flush(pose)) add_pose(metrics2, pose);
    while (again_ev.flush(pose)) add_pose(metrics2_ev, pose);
  }
  if (calibrating && frames <= lead)
    return Error{"the clip is too short to score after the calibration pose"};
  frames -= lead;  // the counts below are the clip's frames

  nlohmann::json j = error_json(err_smooth, body);
  j["raw"] = error_json(err_raw, body);
  j["clip"] = options.clip_name;
  j["tracker"] = network ? "network" : "skin";
  j["body"] = std::string(body_name(body));
  j["init"] = init_name(options.init);
  j["input"] = options.i420 ? "i420" : "bgr";
  j["camera"] = options.drawn ? "drawn" : "simulated";
  if (!options.drawn) {
    j["skin_tone"] = options.skin_tone;
    j["costume"] = options.costume;
    j["light_level"] = options.light_level;
  }
  j["frames"] = frames;
  j["lag"] = options.lag;
  if (calibrating) {
    nlohmann::json c = {{"calibrated", calibration.calibrated},
                        {"pose_frames", calibration.pose_frames},
                        {"window_frames", calibration.window_frames},
                        {"lead_frames", lead}};
    const LinkLengths truth = lengths_of(scene->truth.front(), body);
    for (int l = 0; l < link_count(body); ++l)
      c["link_lengths_px"][link_name(l)] = {{"calibrated", calibration.lengths.px[l]},
                                            {"true", truth.px[l]}};
    j["calibration"] = c;
  }
  if (scene->camera_distance_px > 0) {
    j["camera_distance_m"] = scene->camera_distance_px * scene->mm_per_px / 1000;
    if (calibrating)
      j["part_sizes"] = part_sizes.report(truth3, window, lead, scene->camera_distance_px);
  }
  if (follower) {
    // The body's scale against the truth's at the waist (1 for the orthographic camera), over
    // the clip's frames.
    std::vector<double> error;
    const double d = scene->camera_distance_px;
    for (std::size_t f = lead; f < body_scales.size() && f < truth3.size(); ++f) {
      const double truth =
          d > 0 ? d / (d - truth3[f][static_cast<std::size_t>(index(Joint::waist))].z()) /
                      calibration_scale()
                : 1.0;
      error.push_back(std::abs(body_scales[f] / truth - 1));
    }
    j["body_scale"] = {
        {"source", follower->config().source == ScaleSource::floor ? "floor" : "face"},
        {"reference", follower->config().reference},
        {"mean_error", mean(error)},
        {"p95_error", percentile(error, 0.95)}};
  }
  j["found_fraction"] =
      static_cast<double>(found) / static_cast<double>(std::max<std::size_t>(frames, 1));
  j["not_seen_joint_share"] = static_cast<double>(predicted_joint_frames) /
                              static_cast<double>(std::max<std::size_t>(frames, 1) *
                                                  static_cast<std::size_t>(joint_count(body)));
  j["smoother_outliers"] = outliers;
  if (network) {
    const keypoints::KeypointTrackerStats& ks = network->stats();
    j["keypoints"] = {{"network_frames", ks.network_frames},
                      {"detector_runs", ks.detector_runs},
                      {"lost_frames", ks.lost_frames},
                      {"people_seen_max", ks.people_seen_max},
                      {"interval", network->config().interval},
                      {"heatmap_refinement", network->config().heatmap_refinement},
                      {"depth_cues", network->config().depth_cues},
                      {"depth_weight", dc.scale_evidence_weight},
                      {"multiply_adds_landmarks", network->landmarker().network().multiply_adds()},
                      {"multiply_adds_detector", network->detector().network().multiply_adds()}};
    j["smoother"] = {{"measurement_px", smo.measurement_px},
                     {"acceleration_px", smo.acceleration_px}};
  } else {
    j["exposure_gain"] = tracker->exposure_gain();
    const tracking::JointModel& jm = tracker->joint_estimator().model();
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
  j["track_us_per_frame"] = track_us / static_cast<double>(std::max<std::size_t>(frames, 1));
  j["cues"] = {
      {"count", cues},
      {"per_frame",
       static_cast<double>(cues) / static_cast<double>(std::max<std::size_t>(frames, 1))},
      {"accuracy", cues ? static_cast<double>(cues_right) / cues : std::nan("")},
      {"confidence_weighted_accuracy", cue_conf > 0 ? cue_conf_right / cue_conf : std::nan("")}};
  if (network)
    j["depth_cues"] = {{"count", depth_cues},
                       {"sign_accuracy", depth_signed ? static_cast<double>(depth_right) /
                                                            static_cast<double>(depth_signed)
                                                      : std::nan("")},
                       {"signed_count", depth_signed},
                       {"rms_px", depth_cues ? std::sqrt(depth_sq / static_cast<double>(depth_cues))
                                             : std::nan("")}};
  const MetricsSummary m = metrics.summary();
  j["mpjpe_mm"] = m.mpjpe_mm;
  j["flip_accuracy"] = m.flip_accuracy;
  j["without_evidence"] = to_json(m, body);
  j["with_evidence"] = to_json(metrics_ev.summary(), body);
  if (second_pass)
    j["second_pass"] = {{"without_evidence", to_json(metrics2.summary(), body)},
                        {"with_evidence", to_json(metrics2_ev.summary(), body)}};
  j["unary_costs"] = options.unary_costs.size();
  return j;
}

}  // namespace mocap::eval

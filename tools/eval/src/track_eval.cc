// `mocap track-eval`: film, track, smooth, reconstruct, score. The pieces: the camera
// (track_eval_film.h), the tracker (track_eval_tracker.h), the 2D scores (track_scores.h), and the
// box's calibration window in front of the decoders (track_decoders.h).
#include "mocap/eval/track_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include "mocap/core/calibration_window.h"
#include "mocap/core/link_lengths.h"
#include "mocap/core/scene.h"
#include "mocap/core/scene_from_bvh.h"
#include "mocap/eval/part_sizes.h"
#include "track_decoders.h"
#include "track_eval_film.h"
#include "track_eval_tracker.h"
#include "track_scores.h"

namespace mocap::eval {
namespace {

// The box's take (--init lengths): the dancer holds the calibration pose for the box's window,
// moves into the clip's first pose, then dances. Only the clip's frames are scored.
constexpr double kHoldS = 1.0, kBlendS = 0.5;

Status check_options(const TrackEvalOptions& options) {
  const bool calibrating = options.init == InitMode::lengths;
  if (calibrating && options.drawn)
    return Error{"--init lengths films the calibration pose: it needs the simulated camera"};
  if (options.pinhole_distance_m > 0 && options.drawn)
    return Error{"a pinhole camera is the simulated camera's: not with the drawn stand-in"};
  if (options.follow_scale && !calibrating)
    return Error{
        "the body's scale is followed from the calibration pose: it needs --init "
        "lengths"};
  return Ok{};
}

// The calibration window in front of the decoders, as the box's TakePipeline has it; the
// window's frames keep their evidence (both decoders see the same frames).
CalibrationWindowConfig window_config(const TrackEvalOptions& options, std::size_t window) {
  const tracking::TrackerConfig frame_size;
  CalibrationWindowConfig wc;
  wc.body = options.body;
  wc.frames = options.init == InitMode::lengths ? static_cast<int>(window) : 0;
  wc.dancer_height_m = kSubjectHeightM;
  wc.follow_scale = options.follow_scale;
  wc.principal_point = {static_cast<float>(frame_size.width) / 2,
                        static_cast<float>(frame_size.height) / 2};
  wc.keep_window_evidence = true;
  return wc;
}

nlohmann::json run_json(const TrackEvalOptions& options, const TrackEvalTracker& tracker,
                        std::size_t frames) {
  nlohmann::json j;
  j["clip"] = options.clip_name;
  j["tracker"] = tracker.network() ? "network" : "skin";
  j["body"] = std::string(body_name(options.body));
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
  return j;
}

nlohmann::json calibration_json(const Calibration& calibration, const Scene& scene, BodyKind body,
                                std::size_t lead) {
  nlohmann::json c = {{"calibrated", calibration.calibrated},
                      {"pose_frames", calibration.pose_frames},
                      {"window_frames", calibration.window_frames},
                      {"lead_frames", lead}};
  const LinkLengths truth = lengths_of(scene.truth.front(), body);
  for (int l = 0; l < link_count(body); ++l)
    c["link_lengths_px"][link_name(l)] = {{"calibrated", calibration.lengths.px[l]},
                                          {"true", truth.px[l]}};
  return c;
}

}  // namespace

bool cue_matches_truth(const OcclusionCue& cue, const Joints3& truth) {
  const auto image_of = [](const Eigen::Vector3f& p) { return Eigen::Vector2f(p.x(), -p.y()); };
  const auto depth_at = [&](int l) {
    const Eigen::Vector3f& a = truth[index(kLinks[static_cast<std::size_t>(l)].parent)];
    const Eigen::Vector3f& b = truth[index(kLinks[static_cast<std::size_t>(l)].child)];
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
  SceneOptions so;
  so.body = BodyKind::full;  // the whole dancer is filmed, whatever is tracked
  so.noise_px = 0;
  so.perspective_distance_px = options.pinhole_distance_m * 1000.0 / kMmPerPx;
  BvhSceneOptions bo;
  bo.map = options.map;
  auto loaded = scene_from_bvh(bvh_text, so, bo);
  if (!loaded) return Error{loaded.error()};
  const Scene& scene = loaded->scene;
  const BodyKind body = options.body;
  std::size_t frames = scene.truth.size();
  if (options.max_frames > 0)
    frames = std::min(frames, static_cast<std::size_t>(options.max_frames));
  if (auto s = check_options(options); !s) return Error{s.error()};
  const bool calibrating = options.init == InitMode::lengths;

  auto tracker = TrackEvalTracker::create(options, skin);
  if (!tracker) return Error{tracker.error()};
  TrackEvalTracker& t = **tracker;
  tracking::FixedLagSmoother smoother(t.smoother());
  auto filming = TrackEvalFilm::create(scene, frames, options, calibrating, kHoldS, kBlendS);
  if (!filming) return Error{filming.error()};
  TrackEvalFilm& film = **filming;
  const auto window = static_cast<std::size_t>(std::lround(kHoldS * scene.fps));
  const std::size_t lead =
      calibrating ? static_cast<std::size_t>(std::lround((kHoldS + kBlendS) * scene.fps)) : 0;
  frames += lead;
  std::vector<Joints3> truth3(frames);
  std::vector<Joints2> truth2(frames);  // what the camera shows (a pinhole camera's differs)
  if (auto s = t.learn_background(film.view_of(film.background())); !s) return Error{s.error()};

  CalibrationWindow start(window_config(options, window));
  start.begin();
  TrackDecoders decoders(options, scene, truth3, lead, start);
  TrackScores scores(body, lead);
  PartSizeRecorder part_sizes;
  double track_us = 0;
  std::vector<tracking::TrackedFrame> raw(frames);
  const auto smoothed = [&](const tracking::TrackedFrame& s) {
    scores.add_smoothed(s, truth2[static_cast<std::size_t>(s.frame)]);
    start.push(s.joints.joints, s.face_size, &s.evidence, decoders);
  };
  std::ofstream trace;
  if (!options.trace_path.empty() && t.skin()) {
    trace.open(options.trace_path);
    write_trace_header(trace, body);
  }
  tracking::TrackedFrame smooth;
  for (std::size_t i = 0; i < frames; ++i) {
    auto filmed = film.capture(i, truth3[i], truth2[i]);
    if (!filmed) return Error{filmed.error()};
    if (!*filmed) {
      frames = i;
      break;
    }
    const tracking::ImageView view = film.view_of(film.frame());
    const auto t0 = std::chrono::steady_clock::now();
    if (auto s = t.track(view, raw[i]); !s) return Error{s.error()};
    if (t.skin()) part_sizes.add(t.skin()->parts());
    if (i >= lead)
      track_us +=
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (options.fit && i >= lead) t.add_to_fit(raw[i], truth3[i], truth2[i], *options.fit);
    if (i == 0 && options.init == InitMode::truth) {
      decoders.set_initial_pose(truth3[0]);
      if (t.skin()) t.skin()->calibrate(truth2[0]);
    }
    if (!options.snapshot_path.empty() && static_cast<int>(i) == options.snapshot_frame)
      if (auto s = t.write_snapshot(options.snapshot_path, film.frame(), raw[i], truth2[i]); !s)
        return Error{s.error()};
    scores.add_tracked(i, raw[i], truth3[i], truth2[i]);
    if (trace.is_open()) write_trace_row(trace, i, *t.skin(), scores, raw[i], body);
    if (smoother.push(raw[i], smooth)) smoothed(smooth);
  }
  while (smoother.flush(smooth)) smoothed(smooth);
  start.finish(decoders);
  decoders.finish();
  if (calibrating && frames <= lead)
    return Error{"the clip is too short to score after the calibration pose"};
  frames -= lead;  // the counts below are the clip's frames

  nlohmann::json j = run_json(options, t, frames);
  if (calibrating) j["calibration"] = calibration_json(start.calibration(), scene, body, lead);
  if (scene.camera_distance_px > 0) {
    j["camera_distance_m"] = scene.camera_distance_px * scene.mm_per_px / 1000;
    if (calibrating)
      j["part_sizes"] = part_sizes.report(truth3, window, lead, scene.camera_distance_px);
  }
  scores.report(j, frames, t.network() != nullptr);
  t.report(j, decoders.scale_evidence_weight());
  j["track_us_per_frame"] = track_us / static_cast<double>(std::max<std::size_t>(frames, 1));
  decoders.report(j);
  return j;
}

}  // namespace mocap::eval

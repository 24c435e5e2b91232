// One take from frames and joints to the writer (see take_recorder.h).
#include "mocap/firmware/take_recorder.h"

#include "mocap/firmware/take_naming.h"

namespace mocap::firmware {

nlohmann::json take_start_doc(const BoxConfig& config, const TakeInfo& info) {
  return {
      {"software_version", info.software_version},
      {"start_time", iso_time(info.start_unix_ms)},
      {"frame_rate", info.frame_rate},
      {"resolution", {config.camera.width, config.camera.height}},
      {"camera", info.camera},
      {"joints_source", info.joints_source},
      {"pose_prior", info.pose_prior},
      {"body", std::string(body_name(config.body))},
      {"units",
       {{"joints2d", "px, u right, v down"},
        {"joints3d", "m, x right, y up, z toward the camera"}}},
      {"time_base",
       "frame 0 is the first frame at or after the RECORD press; t is seconds since the press; "
       "row N of joints2d.csv and joints3d.csv is frame N"},
      {"config", config_to_json(config)},
      {"calibration", {{"calibrated", false}, {"pending", true}}},
  };
}

PipelineOptions pipeline_options(const BoxConfig& c, std::vector<const UnaryCost*> unary_costs) {
  PipelineOptions o;
  o.body = c.body;
  o.fps = c.camera.fps;
  o.lag = c.decoder.lag;
  o.cost = c.decoder.cost;
  o.noise_px = c.decoder.noise_px;
  o.follow_floor = c.decoder.follow_floor;
  o.follow_face = c.decoder.follow_face;
  o.calibrate = c.calibration.enabled;
  o.calibration_s = c.calibration.seconds;
  o.dancer_height_m = c.dancer_height_m;
  o.default_metres_per_pixel = c.metres_per_pixel;
  o.width = c.camera.width;
  o.height = c.camera.height;
  if (c.tracker == TrackerKind::network)
    o.scale_evidence_weight = static_cast<float>(c.keypoints.depth_weight);
  o.unary_costs = std::move(unary_costs);
  return o;
}

TakeRecorder::TakeRecorder(const BoxConfig& config, std::vector<const UnaryCost*> unary_costs,
                           int source_delay, TakeWriter& writer)
    : config_(config),
      writer_(writer),
      pipeline_(std::make_unique<TakePipeline>(pipeline_options(config, std::move(unary_costs)))) {
  rows_.resize(static_cast<std::size_t>(pipeline_->max_rows_per_push()));
  // A frame's time is needed until its 3D row: the source's delay, then the pipeline's.
  frames_ring_.resize(static_cast<std::size_t>(source_delay + pipeline_->max_rows_per_push() + 64));
}

TakeRecorder::~TakeRecorder() = default;

void TakeRecorder::begin(const std::string& dir, nlohmann::json doc) {
  TakeStart start;
  start.dir = dir;
  start.body = config_.body;
  start.fps = config_.camera.fps;
  start.review_video = config_.take.review_video;
  start.doc = std::move(doc);
  writer_.open(std::move(start));
  pipeline_->begin_take();
  active_ = true;
  frames_ = next_joints_ = 0;
  last_flush_t_ = 0;
  calibration_sent_ = false;
  lost_listed_ = 0;
  lost_frames_ = lost_spans_ = 0;
  lost_open_ = false;
}

std::int64_t TakeRecorder::add_frame(const platform::FrameView& frame, double t, bool marked) {
  const std::int64_t k = frames_++;
  frames_ring_[static_cast<std::size_t>(k) % frames_ring_.size()] = {frame.sequence, t};
  if (config_.take.review_video) writer_.stage_video(frame, k, t, marked);
  if (t - last_flush_t_ >= config_.take.flush_interval_s) {
    writer_.flush();
    last_flush_t_ = t;
  }
  return k;
}

void TakeRecorder::add_joints(const TrackedFrame& joints) {
  if (!active_) return;
  // In order: frames before the take name an earlier sequence than the take's next one.
  while (next_joints_ < frames_) {
    const std::int64_t want =
        frames_ring_[static_cast<std::size_t>(next_joints_) % frames_ring_.size()].sequence;
    if (joints.sequence < want) return;
    if (joints.sequence == want) {
      joints_row(next_joints_++, joints);
      return;
    }
    joints_row(next_joints_++, none_);  // no joints came for that frame
  }
}

void TakeRecorder::joints_row(std::int64_t k, const TrackedFrame& joints) {
  const double t = frames_ring_[static_cast<std::size_t>(k) % frames_ring_.size()].t;
  if (!joints.found) {
    ++lost_frames_;
    if (!lost_open_) {
      lost_open_ = true;
      ++lost_spans_;
      if (lost_listed_ < kListedLostSpans)
        lost_[static_cast<std::size_t>(lost_listed_++)] = {k, 0, t};
    }
    if (lost_spans_ <= kListedLostSpans) ++lost_[static_cast<std::size_t>(lost_listed_ - 1)].frames;
  } else {
    lost_open_ = false;
  }
  writer_.push_joints2d(k, t, joints.joints, joints.confidence);
  if (config_.take.review_video)
    writer_.commit_video(k, joints.joints, joints.found, &joints.confidence);
  emit_rows(pipeline_->push(joints, rows_));
}

void TakeRecorder::emit_rows(int n) {
  for (int i = 0; i < n; ++i) {
    const Pose3Row& r = rows_[static_cast<std::size_t>(i)];
    writer_.push_joints3d(r.frame,
                          frames_ring_[static_cast<std::size_t>(r.frame) % frames_ring_.size()].t,
                          r.joints_m, r.confidence);
  }
  if (calibration_sent_ || !pipeline_->calibration_decided()) return;
  calibration_sent_ = true;
  const Calibration& c = pipeline_->calibration();
  nlohmann::json j = {{"calibrated", c.calibrated},
                      {"pose_frames", c.pose_frames},
                      {"window_frames", c.window_frames},
                      {"first_pose_frame", c.first_pose_frame},
                      {"metres_per_pixel", pipeline_->metres_per_pixel()},
                      {"follows_scale", pipeline_->follows_scale()}};
  if (pipeline_->follows_scale()) {
    const bool floor = pipeline_->scale_source() == ScaleSource::floor;
    j["scale_source"] = floor ? "floor" : "face";
    j[floor ? "floor_row_px" : "face_size_px"] = pipeline_->scale_reference();
  }
  if (c.calibrated) {
    nlohmann::json lengths, lengths_px;
    for (int l = 0; l < link_count(config_.body); ++l) {
      lengths[link_name(l)] =
          c.lengths.px[static_cast<std::size_t>(l)] * pipeline_->metres_per_pixel();
      lengths_px[link_name(l)] = c.lengths.px[static_cast<std::size_t>(l)];
    }
    j["link_lengths_m"] = lengths;
    j["link_lengths_px"] = lengths_px;
  }
  writer_.set_calibration(std::move(j));
}

void TakeRecorder::finish(JointsSource* source, nlohmann::json end) {
  if (!active_) return;
  while (source && source->flush(flushed_)) add_joints(flushed_);
  while (next_joints_ < frames_) joints_row(next_joints_++, none_);
  int n = 0;
  do {
    n = pipeline_->finish(rows_);
    emit_rows(n);
  } while (n == static_cast<int>(rows_.size()));
  end["dancer_lost"] = dancer_lost_json();
  writer_.close(std::move(end));
  active_ = false;
}

nlohmann::json TakeRecorder::dancer_lost_json() const {
  const double fps = config_.camera.fps;
  nlohmann::json spans = nlohmann::json::array();
  for (int i = 0; i < lost_listed_; ++i) {
    const LostSpan& s = lost_[static_cast<std::size_t>(i)];
    spans.push_back({{"first_frame", s.first},
                     {"start_s", s.start_s},
                     {"frames", s.frames},
                     {"seconds", static_cast<double>(s.frames) / fps}});
  }
  return {{"frames", lost_frames_},
          {"seconds", static_cast<double>(lost_frames_) / fps},
          {"spans", std::move(spans)},
          {"spans_not_listed", lost_spans_ - lost_listed_}};
}

}  // namespace mocap::firmware

// One take from camera frames and their joints to the take writer, shared by the box and
// `mocap process`: take frame numbers and times (frame 0 = the first frame at or after the start),
// the joints source's delay (a frame's joints come `delay` frames after its image: they are paired
// by the camera frame they name, so row N of joints2d.csv and joints3d.csv is frame N), the take
// pipeline (calibration, decoder), take.json's calibration, the review video and the flushes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/firmware/config.h"
#include "mocap/firmware/joints_source.h"
#include "mocap/firmware/take_pipeline.h"
#include "mocap/firmware/take_writer.h"

namespace mocap::firmware {

// What take.json says at the start of a take, box and `mocap process` alike.
struct TakeInfo {
  std::string software_version;
  std::int64_t start_unix_ms = 0;
  double frame_rate = 30;
  std::string camera;
  std::string joints_source;
  std::string pose_prior;
};
nlohmann::json take_start_doc(const BoxConfig& config, const TakeInfo& info);
// The take pipeline's options from the box's config.
PipelineOptions pipeline_options(const BoxConfig& config,
                                 std::vector<const UnaryCost*> unary_costs);

class TakeRecorder {
 public:
  // Allocates the pipeline and the frame ring. `source_delay`: the joints source's delay().
  TakeRecorder(const BoxConfig& config, std::vector<const UnaryCost*> unary_costs, int source_delay,
               TakeWriter& writer);
  ~TakeRecorder();

  // Starts a take in `dir` (the writer creates it). Allocates (once per take).
  void begin(const std::string& dir, nlohmann::json doc);
  // The take's next camera frame, `t` s after the start: its take frame number. Stages the review
  // image and flushes the writer every take.flush_interval_s. Allocates nothing.
  std::int64_t add_frame(const platform::FrameView& frame, double t, bool marked);
  // Joints from the source: the rows of their frame when it is one of this take's (frames before
  // the take are ignored; a take frame passed over gets a row with zero confidence). Allocates
  // nothing (except take.json's calibration once).
  void add_joints(const TrackedFrame& joints);
  // Ends the take: the source's held-back frames, the decoder's last frames, then the writer
  // closes the take with `end` (stop_reason, ...) and `dancer_lost`: when and for how long the
  // source found no dancer.
  void finish(JointsSource* source, nlohmann::json end);

  bool active() const { return active_; }
  std::int64_t frames() const { return frames_; }
  // Frames whose 2D row is written.
  std::int64_t frames_2d() const { return next_joints_; }
  bool calibration_decided() const { return calibration_sent_; }
  const Calibration& calibration() const { return pipeline_->calibration(); }

 private:
  void joints_row(std::int64_t k, const TrackedFrame& joints);
  void emit_rows(int n);
  nlohmann::json dancer_lost_json() const;

  BoxConfig config_;
  TakeWriter& writer_;
  std::unique_ptr<TakePipeline> pipeline_;
  std::vector<Pose3Row> rows_;
  struct FrameSlot {
    std::int64_t sequence = -1;
    double t = 0;
  };
  std::vector<FrameSlot> frames_ring_;  // by take frame % size: sequence and time
  TrackedFrame none_{};                 // a frame's row when no joints came for it
  TrackedFrame flushed_{};              // scratch for the source's held-back frames
  bool active_ = false;
  std::int64_t frames_ = 0, next_joints_ = 0;
  double last_flush_t_ = 0;
  bool calibration_sent_ = false;
  // When the dancer was lost (rows without her), for take.json: the first spans, and the totals.
  struct LostSpan {
    std::int64_t first = 0, frames = 0;
    double start_s = 0;  // the first frame's time
  };
  static constexpr int kListedLostSpans = 64;
  std::array<LostSpan, kListedLostSpans> lost_{};
  int lost_listed_ = 0;
  std::int64_t lost_frames_ = 0, lost_spans_ = 0;
  bool lost_open_ = false;
};

}  // namespace mocap::firmware

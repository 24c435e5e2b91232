// The simulated camera: frame clock, drops and repeats, and the sensor (gain drift, noise).
#include "mocap/sim/simulated_camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "hash.h"

namespace mocap::sim {

namespace {
constexpr std::size_t kNoiseTableSize = std::size_t{1} << 18;
constexpr int kNoiseFraction = 16;  // noise table values are in 1/16 levels

// A uniform [0, 1) draw that depends only on (seed, frame, purpose), so any frame's randomness is
// the same whatever was captured before it.
double uniform(std::uint64_t seed, std::int64_t frame, std::uint64_t purpose) {
  const std::uint64_t h =
      detail::mix(detail::mix(seed ^ purpose) ^ static_cast<std::uint64_t>(frame));
  return detail::unit_interval(h);
}
bool listed(const std::vector<std::int64_t>& frames, std::int64_t f) {
  return std::find(frames.begin(), frames.end(), f) != frames.end();
}
Status range_error(const std::string& field, double value, const std::string& range) {
  char shown[32];
  std::snprintf(shown, sizeof shown, "%g", value);
  return Error{field + " = " + shown + " is outside " + range};
}
// BGR -> I420 with BT.601 limited-range coefficients, the fixed-point ones of OpenCV's
// COLOR_BGR2YUV_I420 (so COLOR_YUV2BGR_I420 inverts it), chroma from the mean of each 2x2 block.
// Written out because cv::cvtColor may start its thread pool and allocate in the frame loop.
void bgr_to_i420(const cv::Mat& bgr, cv::Mat& yuv) {
  const int w = bgr.cols, h = bgr.rows;
  std::uint8_t* y_plane = yuv.data;
  std::uint8_t* u_plane = y_plane + static_cast<std::size_t>(w) * h;
  std::uint8_t* v_plane = u_plane + static_cast<std::size_t>(w / 2) * (h / 2);
  for (int row = 0; row < h; row += 2) {
    const std::uint8_t* p[2] = {bgr.ptr<std::uint8_t>(row), bgr.ptr<std::uint8_t>(row + 1)};
    std::uint8_t* y[2] = {y_plane + static_cast<std::size_t>(row) * w,
                          y_plane + static_cast<std::size_t>(row + 1) * w};
    std::uint8_t* u = u_plane + static_cast<std::size_t>(row / 2) * (w / 2);
    std::uint8_t* v = v_plane + static_cast<std::size_t>(row / 2) * (w / 2);
    for (int col = 0; col < w; col += 2) {
      int b = 0, g = 0, r = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const std::uint8_t* px = p[dy] + 3 * (col + dx);
          y[dy][col + dx] =
              static_cast<std::uint8_t>(((66 * px[2] + 129 * px[1] + 25 * px[0] + 128) >> 8) + 16);
          b += px[0];
          g += px[1];
          r += px[2];
        }
      // Sums of four pixels: the shift grows by 2.
      u[col / 2] = static_cast<std::uint8_t>(((-38 * r - 74 * g + 112 * b + 512) >> 10) + 128);
      v[col / 2] = static_cast<std::uint8_t>(((112 * r - 94 * g - 18 * b + 512) >> 10) + 128);
    }
  }
}

bool same_buffer_shape(const cv::Mat& m, int rows, int cols, int type) {
  return m.rows == rows && m.cols == cols && m.type() == type;
}
}  // namespace

Status validate(const CameraOptions& o) {
  if (o.width < 16 || o.width > 8192 || o.width % 2)
    return range_error("width", o.width, "[16, 8192] (even)");
  if (o.height < 16 || o.height > 8192 || o.height % 2)
    return range_error("height", o.height, "[16, 8192] (even)");
  if (!(o.fps > 0 && o.fps <= 1000)) return range_error("fps", o.fps, "(0, 1000]");
  const SensorOptions& s = o.sensor;
  if (!(s.noise_sigma >= 0 && s.noise_sigma <= 50))
    return range_error("noise sigma", s.noise_sigma, "[0, 50]");
  if (!(s.drift >= 0 && s.drift <= 0.5)) return range_error("lighting drift", s.drift, "[0, 0.5]");
  if (!(s.drift_period_s > 0)) return range_error("drift period", s.drift_period_s, "(0, inf)");
  if (!(s.drop_probability >= 0 && s.drop_probability <= 0.5))
    return range_error("drop probability", s.drop_probability, "[0, 0.5]");
  if (!(s.repeat_probability >= 0 && s.repeat_probability <= 0.5))
    return range_error("repeat probability", s.repeat_probability, "[0, 0.5]");
  if (!(o.pose_width > 0 && o.pose_height > 0)) return Error{"pose frame size must be positive"};
  if (!(o.body_height_px > 0)) return range_error("body height", o.body_height_px, "(0, inf) px");
  if (!(o.pinhole_distance_px == 0 || o.pinhole_distance_px >= o.pose_height))
    return range_error("pinhole distance", o.pinhole_distance_px,
                       "0 (orthographic) or >= the pose frame's height");
  return validate(o.look);
}

Result<SimulatedCamera> SimulatedCamera::create(const CameraOptions& options,
                                                const PoseSource& poses) {
  if (Status s = validate(options); !s) return Error{"camera options: " + s.error()};
  return SimulatedCamera(options, poses);
}

SimulatedCamera::SimulatedCamera(const CameraOptions& options, const PoseSource& poses)
    : options_(options),
      poses_(&poses),
      renderer_(options.width, options.height, options.look, options.sensor.blur),
      noise_table_(kNoiseTableSize) {
  std::mt19937_64 rng(detail::mix(options.seed ^ 0x6e6f697365ULL));
  std::normal_distribution<float> normal(0.0f, options.sensor.noise_sigma * kNoiseFraction);
  for (auto& n : noise_table_)
    n = static_cast<std::int16_t>(std::clamp(std::lround(normal(rng)), -32000L, 32000L));
  std::uniform_real_distribution<double> phase(0, 2 * std::numbers::pi);
  for (auto& p : drift_phase_) p = phase(rng);
  bgr_ = cv::Mat(options.height, options.width, CV_8UC3, cv::Scalar::all(0));
  if (options.format == PixelFormat::yuv420)
    yuv_ = cv::Mat(options.height * 3 / 2, options.width, CV_8UC1, cv::Scalar(0));
  last_ = allocate_truth();
}

cv::Mat SimulatedCamera::allocate_frame() const {
  if (options_.format == PixelFormat::yuv420)
    return {options_.height * 3 / 2, options_.width, CV_8UC1, cv::Scalar(0)};
  return {options_.height, options_.width, CV_8UC3, cv::Scalar::all(0)};
}

FrameTruth SimulatedCamera::allocate_truth() const {
  FrameTruth t;
  t.joints3 = zero_joints();
  t.joints2.fill(Eigen::Vector2f::Zero());
  t.labels = cv::Mat(options_.height, options_.width, CV_8UC1, cv::Scalar(0));
  return t;
}

bool SimulatedCamera::finished() const {
  return static_cast<double>(next_) / options_.fps > poses_->duration_s() + 1e-9;
}

float SimulatedCamera::gain_at(double t_s) const {
  const double w = 2 * std::numbers::pi * t_s / options_.sensor.drift_period_s;
  const double wave =
      0.6 * std::sin(w + drift_phase_[0]) + 0.4 * std::sin(2.7 * w + drift_phase_[1]);
  return static_cast<float>(options_.look.light_level * (1 + options_.sensor.drift * wave));
}

bool SimulatedCamera::dropped(std::int64_t sequence) const {
  const SensorOptions& s = options_.sensor;
  return listed(s.drop_frames, sequence) ||
         uniform(options_.seed, sequence, 1) < s.drop_probability;
}

bool SimulatedCamera::repeats(std::int64_t sequence) const {
  const SensorOptions& s = options_.sensor;
  return listed(s.repeat_frames, sequence) ||
         uniform(options_.seed, sequence, 2) < s.repeat_probability;
}

void SimulatedCamera::to_image(const Joints3& pose, Joints3& ortho, Joints3& seen,
                               Magnification& m) const {
  const bool legs = has_legs(pose);
  const int joints = legs ? kJointCount : kUpperJointCount;
  const double d = options_.pinhole_distance_px;
  const double cx = options_.pose_width / 2, cy = -options_.pose_height / 2;
  const double scale = options_.height / options_.pose_height;
  ortho = zero_joints();
  seen = zero_joints();
  m = no_magnification();
  for (int j = 0; j < joints; ++j) {
    const Eigen::Vector3d p = pose[j].cast<double>();
    const double k = d > 0 ? d / std::max(d - p.z(), 0.1 * d) : 1.0;
    m[j] = static_cast<float>(k);
    const auto image = [&](double enlarge) -> Eigen::Vector3f {
      return Eigen::Vector3d(options_.width / 2.0 + (p.x() - cx) * enlarge * scale,
                             -options_.height / 2.0 + (p.y() - cy) * enlarge * scale, p.z() * scale)
          .cast<float>();
    };
    ortho[j] = image(1.0);
    seen[j] = image(k);
  }
}

void SimulatedCamera::expose(std::int64_t sequence) {
  const double t = static_cast<double>(sequence) / options_.fps;
  Joints3 ortho, seen;
  Magnification magnification;
  to_image(poses_->pose_at(t), ortho, seen, magnification);
  const double scale = options_.height / options_.pose_height;
  if (options_.draw_dancer)
    renderer_.render(seen, static_cast<float>(options_.body_height_px * scale), magnification);

  // Sensor: out = clamp(in * gain + noise), in fixed point (12 fractional bits), each row reading
  // the pre-drawn noise from its own random place.
  const auto gain = static_cast<std::int32_t>(std::lround(gain_at(t) * 4096.0));
  std::uint64_t state =
      detail::mix(options_.seed ^ detail::mix(static_cast<std::uint64_t>(sequence) + 17));
  const cv::Mat& src = renderer_.image();
  const int row_bytes = options_.width * 3;
  const std::size_t span = kNoiseTableSize - static_cast<std::size_t>(row_bytes);
  for (int row = 0; row < options_.height; ++row) {
    state = detail::mix(state);
    const std::int16_t* noise = noise_table_.data() + state % span;
    const auto* in = src.ptr<std::uint8_t>(row);
    auto* out = bgr_.ptr<std::uint8_t>(row);
    for (int i = 0; i < row_bytes; ++i) {
      const std::int32_t v = (in[i] * gain + noise[i] * (4096 / kNoiseFraction) + 2048) >> 12;
      out[i] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
    }
  }
  if (options_.format == PixelFormat::yuv420) bgr_to_i420(bgr_, yuv_);

  last_.sequence = sequence;
  last_.timestamp_s = t;
  last_.repeated = false;
  last_.pose_time_s = t;
  last_.joints3 = ortho;
  last_.legs = has_legs(ortho);
  for (int j = 0; j < kJointCount; ++j)
    last_.joints2[j] = Eigen::Vector2f(seen[j].x(), -seen[j].y());
  last_.visible = renderer_.visible();
  renderer_.labels().copyTo(last_.labels);
  have_exposure_ = true;
}

Status SimulatedCamera::capture(cv::Mat& frame, FrameTruth& truth) {
  const bool yuv = options_.format == PixelFormat::yuv420;
  const int rows = yuv ? options_.height * 3 / 2 : options_.height;
  if (!same_buffer_shape(frame, rows, options_.width, yuv ? CV_8UC1 : CV_8UC3))
    return Error{"capture: frame buffer is " + std::to_string(frame.cols) + "x" +
                 std::to_string(frame.rows) + " type " + std::to_string(frame.type()) +
                 ", expected what allocate_frame() gives"};
  if (!same_buffer_shape(truth.labels, options_.height, options_.width, CV_8UC1))
    return Error{"capture: truth labels are not preallocated (use allocate_truth())"};
  // A camera that keeps dropping still delivers eventually; cap the skip so a probability near
  // the limit cannot stall the caller.
  std::int64_t sequence = next_++;
  for (int skipped = 0; dropped(sequence) && skipped < 1000; ++skipped) sequence = next_++;
  const bool repeat = have_exposure_ && repeats(sequence);
  if (!repeat) expose(sequence);
  (yuv ? yuv_ : bgr_).copyTo(frame);
  truth.sequence = sequence;
  truth.timestamp_s = static_cast<double>(sequence) / options_.fps;
  truth.repeated = repeat;
  truth.pose_time_s = last_.pose_time_s;
  truth.joints2 = last_.joints2;
  truth.joints3 = last_.joints3;
  truth.visible = last_.visible;
  truth.legs = last_.legs;
  last_.labels.copyTo(truth.labels);
  return Ok{};
}

}  // namespace mocap::sim

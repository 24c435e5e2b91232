// The box's configuration file (/etc/mocapbox/mocapbox.conf, JSON): every key has a default, bad
// values are refused naming the key ("camera.fps: ..."), unknown keys are refused by name.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "mocap/core/body_model.h"
#include "mocap/core/flip_decoder.h"
#include "mocap/core/result.h"

namespace mocap::firmware {

inline constexpr const char* kDefaultConfigPath = "/etc/mocapbox/mocapbox.conf";

struct CameraConfig {
  std::string id;  // libcamera id; "" = the first camera
  int width = 640;
  int height = 480;
  int fps = 30;  // 30 or 60
  int buffers = 6;
  bool rotate_180 = false;
  double stall_timeout_s = 0.5;   // no frame for this long: the camera is stalled (FAULT blinks)
  double retry_interval_s = 2.0;  // after a camera loss, reopen it this often (0: never)
};

struct GpioConfig {
  std::string chip = "gpiochip0";
  int record_line = 17;  // BCM numbers on a Pi's 40-pin header (gpiochip0 on a Pi 4)
  int mark_line = 27;
  int ready_led_line = 5;
  int rec_led_line = 6;
  int fault_led_line = 13;
  bool buttons_active_low = true;
  double debounce_ms = 30;
  double hold_to_shutdown_s = 3.0;
};

struct DecoderOptions {
  int lag = 10;
  CostKind cost = CostKind::velocity;
  double noise_px = 1.0;
  // Follow the dancer's scale from the feet (full body, the camera level) and from the face
  // (upper body); PipelineOptions. Both off by default: through the tracker the feet trade sign
  // accuracy for MPJPE and the face gains nothing (docs/TRACKING.md).
  bool follow_floor = false;
  bool follow_face = false;
};

// Where the 2D joints come from: the pose network (the default; works on real video), or the
// paper's skin-colour tracker (needs the paper's costume: bare forearms, a golden belt).
enum class TrackerKind : std::uint8_t { network, skin };
std::string_view tracker_name(TrackerKind kind);

// The pose network (core keypoints/; docs/TRACKING.md).
struct KeypointsConfig {
  std::string model = "lite";  // lite or full: BlazePose GHUM's landmark networks
  // The model files and their SHA256SUMS; "" = the installed share/mocapbox/models or, in a
  // build tree, the source tree's data/models.
  std::string models_dir;
  int threads = 0;   // the engine's worker threads; 0 = one per core (at most 4)
  int interval = 1;  // run the network every this many frames (2 for a board too slow for all)
  bool heatmap_refinement = true;
  bool depth_cues = true;  // the network's depths as the decoder's evidence
  // The depth cues' weight in the decoder (its scale_evidence_weight): chosen on the training
  // dance clips with the priors on (1-256 tried; flat from 64 up: docs/TRACKING.md).
  double depth_weight = 256;
  double presence_threshold = 0.5;  // below it the dancer is lost and the detector runs
};

struct CalibrationConfig {
  bool enabled = true;
  double seconds = 1.0;  // the calibration pose is looked for in the take's first `seconds`
};

struct TakeConfig {
  bool review_video = true;       // MJPG .avi with the stick figure drawn
  double flush_interval_s = 0.5;  // data reach the disk at least this often
  double max_seconds = 4 * 3600;  // a take longer than this is stopped (disk and memory bounds)
  // review.mp4 (H.264) for phones' browsers, made from review.avi after the take closes, on an
  // idle-priority thread (review_video.h); needs review_video.
  bool browser_video = true;
};

// The web server for phones (docs/BOX.md, Takes from a phone): the takes and the box's state
// behind a password, RECORD and MARK from the page.
struct WebConfig {
  bool enabled = true;
  std::string bind = "0.0.0.0";  // an IPv4 or IPv6 address of the box (0.0.0.0: every one)
  int port = 80;                 // 0: any free port (the log says which)
  std::string password_file = "/var/lib/mocapbox/web-password";  // `mocap passwd` writes it
  // A one-line clear password put on the SD card's boot partition (first boot without a screen):
  // hashed into password_file, then removed. "" = none.
  std::string first_boot_password_file = "/boot/firmware/mocapbox-password.txt";
};

struct BoxConfig {
  std::string output_dir = "/var/lib/mocapbox/takes";
  BodyKind body = BodyKind::full;
  double dancer_height_m = 1.70;      // sets the scale (metres per pixel) at calibration
  double metres_per_pixel = 0.00425;  // the scale of takes without calibration
  std::string shutdown_command;       // run after a hold-to-shutdown, e.g. "sudo /sbin/poweroff"
  TrackerKind tracker = TrackerKind::network;
  // Data files; "" = the installed share/mocapbox/... or, if absent, the source tree's data/.
  std::string skin_model;  // the skin tracker's colour model (default.skin)
  std::string prior;       // the learned pose prior (cmu_pose_prior.bin), weight prior_weight
  // Chosen with the decoder's re-acquisition on training clips (docs/PRIOR.md).
  double prior_weight = 64;
  bool anatomical_prior = true;
  CameraConfig camera;
  KeypointsConfig keypoints;
  GpioConfig gpio;
  DecoderOptions decoder;
  CalibrationConfig calibration;
  TakeConfig take;
  WebConfig web;
};

// Parses a config file's text; `source` names it in errors. Missing keys keep their defaults.
Result<BoxConfig> parse_config(const std::string& text, const std::string& source);
// The engine's thread count for `keypoints.threads` (0: the cores, at most 4).
int keypoint_threads(const KeypointsConfig& k);
// Reads and parses the file.
Result<BoxConfig> load_config(const std::string& path);
// Every key with its value (what take.json records as "config").
nlohmann::json config_to_json(const BoxConfig& config);

}  // namespace mocap::firmware

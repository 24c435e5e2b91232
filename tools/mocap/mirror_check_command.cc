// `mocap mirror-check`: which tensor-coordinate convention the landmark network was trained with,
// measured on a video. Each frame's region is run on the frame and, mirrored, on the mirrored
// frame; the mirrored points are mirrored back (left and right swapped). The box maps a tensor
// coordinate x to the image as "x = i + 1/2 at tensor pixel i's centre" (region.h); were the
// network's convention "x = i at pixel i's centre", every point would sit half a tensor step to
// the left in both runs' own frames, and the frame minus its mirror would average -1 step in x.
// A network trained with flipped images has little left-right bias of its own on real people
// (not on the simulated dancer: 2 px there), so the mean says which convention holds
// (docs/TRACKING.md, "Pixel coordinates").
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "cli_support.h"
#include "command.h"
#include "mocap/core/keypoints/pose_landmarks.h"
#include "mocap/firmware/box_models.h"
#include "mocap/firmware/config.h"
#include "mocap/firmware/model_files.h"

namespace mocap::cli {

namespace {
struct MirrorCheckArgs {
  std::string video;
  firmware::KeypointsConfig keypoints;  // the box's model and models folder
  int frames = 0;
  bool json = false;
};

// BlazePose's landmark i on a mirrored person is landmark mirrored[i].
constexpr int kMirrored[keypoints::kLandmarks] = {0,  4,  5,  6,  1,  2,  3,  8,  7,  10, 9,
                                                  12, 11, 14, 13, 16, 15, 18, 17, 20, 19, 22,
                                                  21, 24, 23, 26, 25, 28, 27, 30, 29, 32, 31};

struct Sums {
  double x = 0, y = 0, xx = 0, yy = 0, step = 0;
  long frames = 0;
  void add(const Eigen::Vector2f& d, float step_px) {
    x += d.x(), y += d.y(), xx += d.x() * d.x(), yy += d.y() * d.y(), step += step_px, ++frames;
  }
  double se(double sum, double squares) const {
    const double mean = sum / static_cast<double>(frames);
    return std::sqrt((squares / static_cast<double>(frames) - mean * mean) /
                     static_cast<double>(frames));
  }
};

tracking::ImageView view_of(const cv::Mat& m) {
  return tracking::packed_view(tracking::PixelFormat::bgr, m.data, m.cols, m.rows,
                               static_cast<int>(m.step));
}

int run_mirror_check(const MirrorCheckArgs& a) {
  firmware::BoxConfig config;
  config.keypoints = a.keypoints;
  auto graph = firmware::load_model_file(firmware::models_dir(config),
                                         firmware::landmark_model_file(a.keypoints.model));
  if (!graph) return fail(graph.error());
  auto landmarker = keypoints::PoseLandmarker::create(std::move(*graph), {});
  if (!landmarker) return fail(landmarker.error());
  // FFmpeg, as the box's video files (platform video_file_camera.cc): other backends guess.
  cv::VideoCapture capture(
      a.video, cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY);
  if (!capture.isOpened()) return fail(a.video + ": OpenCV cannot decode this file");

  cv::Mat frame, mirrored;
  keypoints::Region region;
  keypoints::PoseLandmarks seen, seen_mirrored;
  Sums sums;
  int read = 0;
  for (; (a.frames == 0 || read < a.frames) && capture.read(frame); ++read) {
    const float width = static_cast<float>(frame.cols);
    // The region follows the person as the box's tracker does; the first frame settles it from
    // the whole frame in a few runs.
    if (read == 0) region = keypoints::letterbox_region(frame.cols, frame.rows);
    for (int settle = 0; settle < (read == 0 ? 4 : 1); ++settle) {
      if (auto s = (*landmarker)->run(view_of(frame), region, seen); !s) return fail(s.error());
      if (settle + 1 < (read == 0 ? 4 : 1)) region = seen.next_region();
    }
    cv::flip(frame, mirrored, 1);
    keypoints::Region region_mirrored = region;
    region_mirrored.centre.x() = width - region.centre.x();  // image x is continuous: 0 to width
    region_mirrored.rotation = -region.rotation;
    if (auto s = (*landmarker)->run(view_of(mirrored), region_mirrored, seen_mirrored); !s)
      return fail(s.error());
    if (seen.presence > 0.9f && seen_mirrored.presence > 0.9f) {
      Eigen::Vector2f mean_difference(0, 0);
      for (int i = 0; i < keypoints::kLandmarks; ++i) {
        const Eigen::Vector2f m =
            seen_mirrored.points[static_cast<std::size_t>(kMirrored[i])].image;
        mean_difference +=
            seen.points[static_cast<std::size_t>(i)].image - Eigen::Vector2f(width - m.x(), m.y());
      }
      mean_difference /= static_cast<float>(keypoints::kLandmarks);
      // In the region's own axes, where the convention's offset lies.
      sums.add(Eigen::Rotation2Df(-region.rotation) * mean_difference, region.size / 256.0f);
    }
    region = seen.next_region();
  }
  if (sums.frames == 0)
    return fail(a.video + ": nobody found in both the frames and their mirrors");
  const double n = static_cast<double>(sums.frames);
  const nlohmann::json out = {{"video", a.video},
                              {"model", a.keypoints.model},
                              {"frames", sums.frames},
                              {"tensor_step_px", sums.step / n},
                              {"difference_x_px", sums.x / n},
                              {"difference_x_se_px", sums.se(sums.x, sums.xx)},
                              {"difference_y_px", sums.y / n},
                              {"difference_y_se_px", sums.se(sums.y, sums.yy)},
                              {"expected_x_px_if_box_convention", 0.0},
                              {"expected_x_px_if_pixel_centre_convention", -sums.step / n}};
  if (a.json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf(
      "%s (%s, %ld frames): frame minus mirror %.2f +- %.2f px in x, %.2f +- %.2f in y;\n"
      "expected in x: 0 for the box's convention, %.2f (one tensor step) for the pixel-centre "
      "one\n",
      a.video.c_str(), a.keypoints.model.c_str(), sums.frames, sums.x / n, sums.se(sums.x, sums.xx),
      sums.y / n, sums.se(sums.y, sums.yy), -sums.step / n);
  return 0;
}
}  // namespace

Command add_mirror_check_command(CLI::App& app) {
  auto args = std::make_shared<MirrorCheckArgs>();
  CLI::App* c = app.add_subcommand(
      "mirror-check",
      "Which pixel convention the pose network was trained with: a video's frames against their "
      "mirror images");
  c->add_option("video", args->video, "video file")->required()->check(CLI::ExistingFile);
  c->add_option("--model", args->keypoints.model, "the landmark network: lite | full")
      ->check(CLI::IsMember({"lite", "full"}));
  c->add_option("--models-dir", args->keypoints.models_dir,
                "folder of the model files and SHA256SUMS (default: the shipped data/models)");
  c->add_option("--frames", args->frames, "frames to read (default: all)")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--json", args->json, "print JSON");
  return {c, [args] { return run_mirror_check(*args); }};
}

}  // namespace mocap::cli

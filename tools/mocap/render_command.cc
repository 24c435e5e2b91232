// `mocap render`: film a BVH clip with the simulated camera, writing a video and the true joints.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli_support.h"
#include "command.h"
#include "mocap/core/scene.h"
#include "mocap/core/scene_from_bvh.h"
#include "mocap/sim/simulated_camera.h"

namespace mocap::cli {

namespace {
struct RenderArgs {
  std::string bvh, out, truth, map_path, body = "upper", skin = "medium", costume = "magenta";
  std::string size = "640x480", format = "bgr", png, empty_hall;
  int frames = 0, png_frame = 0;
  bool calibrate = false;
  sim::CameraOptions camera;
};

// The dancer's truth in the protocol frame. The scene is always made for the full body when the
// clip has legs, so that an upper-body take still shows legs (untracked) and the body is placed
// to fit the image; the upper body's joints are then the first nine.
Result<Scene> film_scene(const RenderArgs& a, BodyKind body) {
  std::string text, error;
  if (!read_file(a.bvh, text, error)) return Error{error};
  BvhSceneOptions bo;
  bo.source = a.bvh;
  if (!a.map_path.empty() && !read_map(a.map_path, bo.map, error)) return Error{error};
  SceneOptions so;
  so.fps = a.camera.fps;
  so.noise_px = 0;
  so.body = BodyKind::full;
  auto loaded = scene_from_bvh(text, so, bo);
  if (!loaded && body == BodyKind::upper) {  // a clip without legs
    so.body = bo.map_body = BodyKind::upper;
    loaded = scene_from_bvh(text, so, bo);
  }
  if (!loaded) return Error{loaded.error()};
  return std::move(loaded->scene);
}

std::optional<std::pair<int, int>> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x') return std::nullopt;
  return std::pair{w, h};
}

void write_truth_header(std::ostream& csv, BodyKind body) {
  csv << "frame,sequence,time_s,repeated";
  for (int j = 0; j < joint_count(body); ++j) {
    const auto name = std::string(joint_name(static_cast<Joint>(j)));
    csv << ',' << name << "_u," << name << "_v," << name << "_visible";
  }
  csv << '\n';
}

void write_truth_row(std::ostream& csv, int frame, const sim::FrameTruth& t, BodyKind body) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%d,%lld,%.6f,%d", frame, static_cast<long long>(t.sequence),
                t.timestamp_s, t.repeated ? 1 : 0);
  csv << buf;
  for (int j = 0; j < joint_count(body); ++j) {
    std::snprintf(buf, sizeof buf, ",%.3f,%.3f,%d", t.joints2[j].x(), t.joints2[j].y(),
                  t.visible[j] ? 1 : 0);
    csv << buf;
  }
  csv << '\n';
}

// The hall as the same camera sees it without the dancer (far off stage): the background a box
// learns at start-up, for `mocap process --background`.
Status write_empty_hall(const RenderArgs& a) {
  Joints3 off_stage = sim::zero_joints();
  for (auto& p : off_stage) p = Eigen::Vector3f(-1e5f, 0, 0);
  const sim::StillPose still(off_stage, 1.0);
  auto camera = sim::SimulatedCamera::create(a.camera, still);
  if (!camera) return Error{camera.error()};
  cv::Mat frame = camera->allocate_frame(), bgr;
  sim::FrameTruth truth = camera->allocate_truth();
  if (Status s = camera->capture(frame, truth); !s) return s;
  if (a.camera.format == sim::PixelFormat::yuv420)
    cv::cvtColor(frame, bgr, cv::COLOR_YUV2BGR_I420);
  else
    bgr = frame;
  if (!cv::imwrite(a.empty_hall, bgr)) return Error{"cannot write PNG '" + a.empty_hall + "'"};
  return Ok{};
}

int run_render_command(RenderArgs& a) {
  const BodyKind body = *body_from_name(a.body);
  const auto size = parse_size(a.size);
  if (!size) return fail("--size '" + a.size + "': expected WIDTHxHEIGHT, e.g. 640x480");
  a.camera.width = size->first;
  a.camera.height = size->second;
  a.camera.format = a.format == "yuv420" ? sim::PixelFormat::yuv420 : sim::PixelFormat::bgr;
  auto skin = sim::skin_tone(a.skin);
  if (!skin) return fail("--skin: " + skin.error());
  a.camera.look.skin = *skin;
  auto costume = sim::costume_colour(a.costume);
  if (!costume) return fail("--costume: " + costume.error());
  a.camera.look.costume = *costume;
  if (Status s = sim::validate(a.camera); !s) return fail(s.error());

  auto scene = film_scene(a, body);
  if (!scene) return fail(scene.error());
  if (body == BodyKind::full && !sim::has_legs(scene->truth.front()))
    return fail(a.bvh + ": the full body needs hips, knees and ankles");
  const sim::ClipPoses clip(scene->truth, scene->fps);
  const sim::CalibrationThenClip calibrated(clip);
  const sim::PoseSource& poses = a.calibrate ? static_cast<const sim::PoseSource&>(calibrated)
                                             : static_cast<const sim::PoseSource&>(clip);
  auto camera = sim::SimulatedCamera::create(a.camera, poses);
  if (!camera) return fail(camera.error());
  if (!a.empty_hall.empty())
    if (Status s = write_empty_hall(a); !s) return fail(s.error());

  cv::VideoWriter video;
  video.open(a.out, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), a.camera.fps,
             cv::Size(a.camera.width, a.camera.height), true);
  if (!video.isOpened())
    return fail("cannot write video '" + a.out + "' (MJPG; use a writable path ending in .avi)");
  std::ofstream csv;
  if (!a.truth.empty()) {
    csv.open(a.truth);
    if (!csv) return fail("cannot write truth CSV '" + a.truth + "'");
    write_truth_header(csv, body);
  }
  cv::Mat frame = camera->allocate_frame(), bgr;
  sim::FrameTruth truth = camera->allocate_truth();
  const bool progress = isatty(STDERR_FILENO) != 0;
  const auto total = static_cast<long long>(std::floor(poses.duration_s() * a.camera.fps)) + 1;
  const long long wanted = a.frames > 0 ? std::min<long long>(a.frames, total) : total;
  int written = 0;
  while (written < wanted && !camera->finished()) {
    if (Status s = camera->capture(frame, truth); !s) return fail(s.error());
    if (a.camera.format == sim::PixelFormat::yuv420) {
      cv::cvtColor(frame, bgr, cv::COLOR_YUV2BGR_I420);
    } else {
      bgr = frame;
    }
    video.write(bgr);
    if (csv.is_open()) write_truth_row(csv, written, truth, body);
    if (!a.png.empty() && written == a.png_frame && !cv::imwrite(a.png, bgr))
      return fail("cannot write PNG '" + a.png + "'");
    ++written;
    if (progress && written % 10 == 0)
      std::fprintf(stderr, "\rmocap render: frame %d / %lld", written, wanted);
  }
  if (progress) std::fprintf(stderr, "\n");
  if (csv.is_open() && !csv.flush()) return fail("writing truth CSV '" + a.truth + "' failed");
  std::fprintf(stderr, "mocap render: %d frames, %dx%d at %g fps -> %s\n", written, a.camera.width,
               a.camera.height, a.camera.fps, a.out.c_str());
  return 0;
}
}  // namespace

Command add_render_command(CLI::App& app) {
  auto* render = app.add_subcommand(
      "render",
      "Film a BVH clip with the simulated camera: a video a person can watch and the "
      "true joints of every frame");
  auto a = std::make_shared<RenderArgs>();
  auto& c = a->camera;
  render->add_option("--bvh", a->bvh, "BVH file")->required()->check(CLI::ExistingFile);
  render->add_option("--out", a->out, "video to write (MJPG; .avi)")->required();
  render->add_option("--truth", a->truth, "CSV of true 2D joints and visibility per frame");
  render->add_option("--frames", a->frames, "frames to write (default: the whole clip)")
      ->check(CLI::Range(1, 10000000));
  render->add_option("--map", a->map_path, "JSON object: model joint name -> BVH joint name")
      ->check(CLI::ExistingFile);
  render
      ->add_option("--body", a->body,
                   "upper | full (joints in the truth CSV; legs are drawn "
                   "whenever the clip has them)")
      ->check(CLI::IsMember({"upper", "full"}));
  render->add_option("--skin", a->skin, "light | medium | dark | palette index (0 = lightest)");
  render->add_option("--costume", a->costume,
                     "magenta | maroon | red | green | blue | purple | orange | yellow | #RRGGBB");
  render->add_option("--light", c.look.light_level, "global lighting level (1 = normal)")
      ->check(CLI::Range(0.05, 4.0));
  render->add_option("--seed", c.seed, "sensor noise, drift, drops and repeats");
  render->add_option("--size", a->size, "WIDTHxHEIGHT (even)");
  render->add_option("--fps", c.fps, "frame rate")->check(CLI::Range(1.0, 1000.0));
  render->add_option("--format", a->format, "bgr | yuv420: the camera's pixel format")
      ->check(CLI::IsMember({"bgr", "yuv420"}));
  render->add_option("--noise", c.sensor.noise_sigma, "sensor noise, 8-bit levels (std. dev.)")
      ->check(CLI::Range(0.0, 50.0));
  render->add_option("--drop", c.sensor.drop_probability, "probability of a dropped frame")
      ->check(CLI::Range(0.0, 0.5));
  render->add_option("--repeat", c.sensor.repeat_probability, "probability of a repeated frame")
      ->check(CLI::Range(0.0, 0.5));
  render->add_flag("--calibrate", a->calibrate, "stand in the T-pose for 1 s first, as the box");
  render->add_option("--png", a->png, "also write one frame as a PNG");
  render->add_option(
      "--empty-hall", a->empty_hall,
      "also write the hall without the dancer as a PNG (mocap process --background)");
  render->add_option("--png-frame", a->png_frame, "which frame --png writes (default 0)")
      ->check(CLI::Range(0, 10000000));
  return {render, [a] { return run_render_command(*a); }};
}

}  // namespace mocap::cli

// A take on the tracker's joints, end to end in this process: row N of joints2d.csv and
// joints3d.csv is camera frame N (the smoother's delay taken out), the last frames are flushed
// rather than lost, and the calibration pose at the RECORD press is recognised (and not when
// the dancer does not take it).
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "box_test_support.h"
#include "emulation.h"
#include "mocap/core/scene.h"
#include "mocap/firmware/sim_box.h"
#include "mocap/platform/dancer_motion.h"

namespace mocap::firmware {
namespace {

using namespace testing;
using nlohmann::json;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return static_cast<int>(c);
    return -1;
  }
};

Csv read_csv(const std::filesystem::path& p) {
  Csv csv;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) csv.header.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream r(line);
    for (std::string c; std::getline(r, c, ',');) row.push_back(std::stod(c));
    csv.rows.push_back(row);
  }
  return csv;
}

constexpr double kPressS = 0.5;

struct TrackerTake {
  json take;
  Csv joints2d, joints3d;
  std::map<std::int64_t, Joints2> truth;  // by camera timestamp, ns
  std::filesystem::path dir;
};

// One take (RECORD at 0.5 s, again at `stop_s`) on the tracker, with every frame's truth.
TrackerTake record(double stop_s, bool review_video, bool calibration_pose = true,
                   TrackerKind tracker = TrackerKind::network) {
  TrackerTake t;
  const auto dir = scratch_dir();
  json events = json::array();
  click(events, kPressS, "record");
  click(events, stop_s, "record");
  json s = scenario(stop_s + 0.5, events);
  s.erase("joints");  // the tracker
  s["calibration_pose"] = calibration_pose;
  write_text(dir / "s.json", s.dump());
  BoxConfig config;
  config.take.review_video = review_video;
  config.tracker = tracker;
  SimRunOptions o;
  o.scenario_path = (dir / "s.json").string();
  o.out_dir = (dir / "takes").string();
  o.hooks.log = [](const char*) {};
  o.on_camera_frame = [&t](const platform::FrameView& f, const platform::SimTruth& truth) {
    t.truth[f.timestamp_ns] = truth.joints2;
  };
  EXPECT_EQ(run_sim_box(config, o), 0);
  const auto found = takes(dir);
  EXPECT_EQ(found.size(), 1u);
  if (found.size() != 1) return t;
  t.dir = found[0];
  t.take = take_json(found[0]);
  t.joints2d = read_csv(found[0] / "joints2d.csv");
  t.joints3d = read_csv(found[0] / "joints3d.csv");
  return t;
}

// The truth of take frame `row` shifted by `offset` camera frames.
const Joints2* truth_of(const TrackerTake& t, const std::vector<double>& row, int offset) {
  const long long camera_frame = std::llround((kPressS + row[1]) * 30.0) + offset;
  const auto it = t.truth.find(std::llround(static_cast<double>(camera_frame) * 1e9 / 30.0));
  return it == t.truth.end() ? nullptr : &it->second;
}

// Mean 2D error (px) of the take's rows against the truth `offset` frames away, over the head,
// neck, waist and wrists (the joints the tracker sees directly).
double mean_error(const TrackerTake& t, int offset, int first_row = 0) {
  double sum = 0;
  int n = 0;
  for (std::size_t r = static_cast<std::size_t>(first_row); r < t.joints2d.rows.size(); ++r) {
    const auto& row = t.joints2d.rows[r];
    const Joints2* truth = truth_of(t, row, offset);
    if (!truth) continue;
    for (Joint j :
         {Joint::head, Joint::neck, Joint::waist, Joint::left_wrist, Joint::right_wrist}) {
      const std::string name(joint_name(j));
      const int c = t.joints2d.column(name + "_x");
      const Eigen::Vector2f p(static_cast<float>(row[static_cast<std::size_t>(c)]),
                              static_cast<float>(row[static_cast<std::size_t>(c) + 1]));
      sum += (p - (*truth)[index(j)]).norm();
      ++n;
    }
  }
  return n > 0 ? sum / n : 1e9;
}

// On the skin tracker (cheap under emulation): the alignment is the take recorder's, whatever
// the source (both are a tracker and the same smoother: smoothed_joints_source.h).
TEST(BoxTrackerTake, RowNIsFrameNAndTheLastFramesAreFlushedNotLost) {
  const TrackerTake t = record(3.5, /*review_video=*/true, true, TrackerKind::skin);
  ASSERT_FALSE(t.take.is_null());
  const int frames = t.take["frames"].get<int>();
  EXPECT_EQ(frames, 90);  // 3 s at 30 fps
  EXPECT_EQ(t.take["frames_3d"], frames);
  EXPECT_EQ(t.take["review_video_dropped"], 0);
  ASSERT_EQ(t.joints2d.rows.size(), static_cast<std::size_t>(frames));
  ASSERT_EQ(t.joints3d.rows.size(), static_cast<std::size_t>(frames));
  for (int k = 0; k < frames; ++k) {
    EXPECT_EQ(t.joints2d.rows[static_cast<std::size_t>(k)][0], k);
    EXPECT_EQ(t.joints3d.rows[static_cast<std::size_t>(k)][0], k);
    EXPECT_NEAR(t.joints2d.rows[static_cast<std::size_t>(k)][1], k / 30.0, 1e-3);
  }
  // Row N against frame N's truth, and against the frames the smoother's lag (10) would give.
  const double aligned = mean_error(t, 0);
  const double early = mean_error(t, -10), late = mean_error(t, 10);
  std::printf("2D error against frame N: %.1f px, N-10: %.1f px, N+10: %.1f px\n", aligned, early,
              late);
  EXPECT_LT(aligned, 8.0);
  EXPECT_LT(aligned * 2, early);
  EXPECT_LT(aligned * 2, late);
  // The last 10 frames (still in the smoother at the stop) are there and tracked.
  const double tail = mean_error(t, 0, frames - 10);
  EXPECT_LT(tail, 10.0);
}

// The calibration on the take's tracked joints: each link within `link_share` of the clip's (left
// and right averaged, as the calibration does), and the chains that set the scale and the
// decoder's geometry (neck to wrist, head to waist, hip to ankle) within `chain_share`.
void expect_dancers_lengths(const TrackerTake& t, double link_share, double chain_share) {
  ASSERT_FALSE(t.take.is_null());
  const json& c = t.take["calibration"];
  ASSERT_TRUE(c["calibrated"].get<bool>()) << c.dump();
  EXPECT_LE(c["first_pose_frame"].get<int>(), 2) << c.dump();
  // The body's scale is not followed unless asked (decoder.follow_floor).
  EXPECT_FALSE(c["follows_scale"].get<bool>()) << c.dump();
  auto dancer = platform::DancerMotion::from_bvh(
      read_text(std::string(MOCAP_FIXTURES_DIR) + "/cmu_05_02.bvh"), {});
  ASSERT_TRUE(dancer.ok());
  const auto want = [&](int l) {
    const auto& px = dancer->lengths().px;
    const int mirror = l == link::left_clavicle    ? link::right_clavicle
                       : l == link::left_upper_arm ? link::right_upper_arm
                       : l == link::left_forearm   ? link::right_forearm
                       : l == link::left_thigh     ? link::right_thigh
                       : l == link::left_shank     ? link::right_shank
                       : l == link::left_pelvis    ? link::right_pelvis
                                                   : l;
    return 0.5 * (px[static_cast<std::size_t>(l)] + px[static_cast<std::size_t>(mirror)]);
  };
  const auto got = [&](int l) { return c["link_lengths_px"][link_name(l)].get<double>(); };
  for (int l = 0; l < link_count(BodyKind::full); ++l) {
    std::printf("%-24s tracker %6.1f px, clip %6.1f px\n", link_name(l).data(), got(l),
                dancer->lengths().px[static_cast<std::size_t>(l)]);
    if (l == link::right_clavicle || l == link::right_upper_arm || l == link::right_forearm ||
        l == link::right_thigh || l == link::right_shank || l == link::right_pelvis)
      continue;  // the same as the left (paired)
    EXPECT_NEAR(got(l), want(l), link_share * want(l)) << link_name(l);
  }
  const auto chain = [](auto f, std::initializer_list<int> links) {
    double sum = 0;
    for (int l : links) sum += f(l);
    return sum;
  };
  for (const auto& links :
       {std::initializer_list<int>{link::left_clavicle, link::left_upper_arm, link::left_forearm},
        std::initializer_list<int>{link::head, link::torso},
        std::initializer_list<int>{link::left_thigh, link::left_shank}}) {
    const double w = chain(want, links);
    EXPECT_NEAR(chain(got, links), w, chain_share * w) << link_name(*links.begin());
  }
  // The scale from the dancer's height: the simulated camera's own (kMmPerPx) within 3 %.
  EXPECT_NEAR(c["metres_per_pixel"].get<double>(), kMmPerPx / 1000.0, 0.03 * kMmPerPx / 1000.0);
}

TEST(BoxTrackerTake, TheCalibrationPoseIsRecognisedOnTheNetworksJoints) {
  // On the simulated dancer in the calibration pose the network puts her elbows a third of the
  // way up her sleeves and her knees high on her straight trouser legs (docs/TRACKING.md), so her
  // links are not measured to 20 %: the pose is recognised, and the scale set from her height.
  if (test::kUnderEmulation) GTEST_SKIP() << test::kTooSlowUnderEmulation;
  const TrackerTake t = record(2.5, /*review_video=*/false);
  ASSERT_FALSE(t.take.is_null());
  const json& c = t.take["calibration"];
  ASSERT_TRUE(c["calibrated"].get<bool>()) << c.dump();
  EXPECT_LE(c["first_pose_frame"].get<int>(), 2) << c.dump();
  std::printf("metres per pixel %.5f, the simulated camera's %.5f\n",
              c["metres_per_pixel"].get<double>(), kMmPerPx / 1000.0);
  EXPECT_NEAR(c["metres_per_pixel"].get<double>(), kMmPerPx / 1000.0, 0.1 * kMmPerPx / 1000.0);
}

TEST(BoxTrackerTake, TheCalibrationPoseGivesTheDancersLinkLengthsOnTheSkinTracker) {
  // The skin tracker's joints are not the skeleton's either: its shoulders sit out by the belt's
  // width (the paper's heuristic: clavicles ~17 % long, upper arms ~12 % short) and its knees
  // halfway down the leg (thighs ~10 % long, shanks ~9 % short).
  expect_dancers_lengths(record(2.5, /*review_video=*/false, true, TrackerKind::skin), 0.2, 0.03);
}

TEST(BoxTrackerTake, WithoutTheCalibrationPoseTheTakeIsNotCalibrated) {
  const TrackerTake t =
      record(2.5, /*review_video=*/false, /*calibration_pose=*/false, TrackerKind::skin);
  ASSERT_FALSE(t.take.is_null());
  const json& c = t.take["calibration"];
  EXPECT_FALSE(c["calibrated"].get<bool>()) << c.dump();
  EXPECT_EQ(c["metres_per_pixel"].get<double>(), BoxConfig{}.metres_per_pixel);
  EXPECT_EQ(t.take["frames"], 60);
  EXPECT_EQ(t.take["frames_3d"], 60);
}

}  // namespace
}  // namespace mocap::firmware

// The box's start-up data files (see box_models.h).
#include "mocap/firmware/box_models.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "mocap/firmware/model_files.h"

namespace mocap::firmware {
namespace {

Result<std::string> read_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot read the " + what + " (set its path in the config)"};
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return Error{path + ": read error (" + what + ")"};
  return s.str();
}

}  // namespace

std::string data_file_path(const std::string& configured, const std::string& relative) {
  if (!configured.empty()) return configured;
  // Installed: <prefix>/bin/mocapbox next to <prefix>/share/mocapbox/ (whatever the prefix).
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::string installed = (ec ? std::filesystem::path(MOCAP_INSTALL_DATA_DIR)
                              : exe.parent_path().parent_path() / "share" / "mocapbox")
                              .string() +
                          "/" + relative;
  std::string source = std::string(MOCAP_SOURCE_DATA_DIR) + "/" + relative;
  if (!std::filesystem::exists(installed, ec) && std::filesystem::exists(source, ec)) return source;
  return installed;
}

std::string models_dir(const BoxConfig& config) {
  return config.keypoints.models_dir.empty() ? data_file_path("", "models")
                                             : config.keypoints.models_dir;
}

Result<std::unique_ptr<BoxModels>> load_box_models(const BoxConfig& config, bool with_tracker) {
  auto m = std::make_unique<BoxModels>();
  if (!with_tracker) {
    // Nothing to track with.
  } else if (config.tracker == TrackerKind::skin) {
    m->skin_path = data_file_path(config.skin_model, "skin/default.skin");
    auto skin_text = read_file(m->skin_path, "skin colour model");
    if (!skin_text) return Error{skin_text.error()};
    auto skin = tracking::SkinModel::parse(*skin_text);
    if (!skin) return Error{m->skin_path + ": skin colour model: " + skin.error()};
    m->skin.emplace(std::move(*skin));
  } else {
    const std::string dir = models_dir(config);
    m->detector_path = dir + "/" + kDetectorModel;
    auto detector = load_model_file(dir, kDetectorModel);
    if (!detector) return Error{detector.error()};
    m->detector.emplace(std::move(*detector));
    const std::string landmarks = landmark_model_file(config.keypoints.model);
    m->landmarks_path = dir + "/" + landmarks;
    auto graph = load_model_file(dir, landmarks);
    if (!graph) return Error{graph.error()};
    m->landmarks.emplace(std::move(*graph));
  }

  m->prior_path = data_file_path(config.prior, "prior/cmu_pose_prior.bin");
  auto prior_bytes = read_file(m->prior_path, "pose prior");
  if (!prior_bytes) return Error{prior_bytes.error()};
  auto prior = PosePrior::parse(std::span<const std::uint8_t>(
      reinterpret_cast<const std::uint8_t*>(prior_bytes->data()), prior_bytes->size()));
  if (!prior) return Error{m->prior_path + ": pose prior: " + prior.error()};
  m->prior = std::move(*prior);
  if (config.prior_weight > 0) {
    m->prior_cost = std::make_unique<PosePriorCost>(m->prior, config.body,
                                                    static_cast<float>(config.prior_weight));
    m->unary_costs.push_back(m->prior_cost.get());
  }
  if (config.anatomical_prior) {
    AnatomyOptions options;
    options.body = config.body;
    m->anatomy = std::make_unique<AnatomicalPrior>(options);
    m->unary_costs.push_back(m->anatomy.get());
  }
  return m;
}

}  // namespace mocap::firmware

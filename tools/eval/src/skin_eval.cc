// Skin model files and their scores.
#include "mocap/eval/skin_eval.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mocap/core/tracking/colour_lut.h"

namespace mocap::eval {

std::string default_skin_model_path() {
  std::error_code ec;
  const auto exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share/mocapbox/skin/default.skin";
    if (std::filesystem::exists(installed, ec)) return installed.string();
  }
  return MOCAP_DEFAULT_SKIN_MODEL;
}

Result<tracking::SkinModel> load_skin_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{"cannot open skin model " + path};
  std::ostringstream s;
  s << in.rdbuf();
  auto model = tracking::SkinModel::parse(s.str());
  if (!model) return Error{path + ": " + model.error()};
  return model;
}

nlohmann::json score_skin(const tracking::SkinModel& model,
                          const std::vector<tracking::SkinSample>& samples) {
  // Gold disabled: these are plain skin / non-skin samples.
  tracking::GoldColour none;
  none.min_value = 2.0f;
  const tracking::ColourLut lut(model, none);
  double tp = 0, fp = 0, fn = 0, skin = 0;
  for (const auto& s : samples) {
    const bool yes = lut.rgb(s.r, s.g, s.b) == tracking::kSkin;
    skin += s.skin;
    if (yes && s.skin)
      ++tp;
    else if (yes)
      ++fp;
    else if (s.skin)
      ++fn;
  }
  const double precision = tp + fp > 0 ? tp / (tp + fp) : 0;
  const double recall = tp + fn > 0 ? tp / (tp + fn) : 0;
  const double f1 = precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0;
  return {{"precision", precision},
          {"recall", recall},
          {"f1", f1},
          {"samples", samples.size()},
          {"skin_samples", skin}};
}

}  // namespace mocap::eval

// Skin model files and scores: what `mocap skin-train`, `mocap skin-eval` and `mocap track-eval`
// share.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/result.h"
#include "mocap/core/tracking/skin_model.h"

namespace mocap::eval {

// The shipped model (data/skin/default.skin): installed beside the tool
// (<prefix>/share/mocapbox/skin), else the source tree's.
std::string default_skin_model_path();
// Reads and parses a model file; errors name the file.
Result<tracking::SkinModel> load_skin_model(const std::string& path);

// {"precision", "recall", "f1", "samples", "skin_samples"} of the model as the tracker applies
// it (through the RGB lookup table).
nlohmann::json score_skin(const tracking::SkinModel& model,
                          const std::vector<tracking::SkinSample>& samples);

}  // namespace mocap::eval

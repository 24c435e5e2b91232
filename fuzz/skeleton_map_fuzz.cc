// libFuzzer target: a skeleton map file (`mocap eval --map FILE`): a JSON object from model joint
// name to BVH joint name ("X:end" for an End Site), read the way the mocap command reads it
// (nlohmann-json, string values only), then applied to a real CMU skeleton by map_skeleton for
// both bodies. Any names must give a mapping or an error naming the bad ones, never a crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap/core/body_model.h"
#include "mocap/core/bvh.h"
#include "mocap/core/skeleton_map.h"

namespace {

const mocap::BvhClip& clip() {
  static const mocap::BvhClip parsed = [] {
    std::ifstream in(MOCAP_FUZZ_CLIP, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    auto result = mocap::parse_bvh(text.str());
    if (!result.ok()) std::abort();  // the fixture must parse
    return std::move(result).value();
  }();
  return parsed;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return 0;
  std::vector<std::pair<std::string, std::string>> overrides;
  for (const auto& [key, value] : j.items()) {
    if (!value.is_string()) return 0;
    overrides.emplace_back(key, value.get<std::string>());
  }
  for (const auto body : {mocap::BodyKind::upper, mocap::BodyKind::full}) {
    const auto map = mocap::map_skeleton(clip(), body, overrides);
    if (map.ok()) {
      for (const int source : map->source) {
        if (source < -1 || source >= static_cast<int>(clip().joints.size())) std::abort();
      }
    } else if (map.error().empty()) {
      std::abort();  // errors must say what is wrong
    }
  }
  return 0;
}

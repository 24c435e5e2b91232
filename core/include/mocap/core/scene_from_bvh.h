// A BVH clip's text as the evaluation protocol's scene: parsed (bvh.h), its skeleton mapped onto
// the body model (skeleton_map.h), the scene made (scene.h). The one way the tools load a clip.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mocap/core/body_model.h"
#include "mocap/core/result.h"
#include "mocap/core/scene.h"

namespace mocap {

struct BvhSceneOptions {
  std::string source;  // names the clip (its file) at the start of errors; "" for none
  std::vector<std::pair<std::string, std::string>> map;  // model joint -> clip joint overrides
  // The joints the skeleton must give: the full body by default, since the scene's scale needs
  // the ankles even for the upper body.
  BodyKind map_body = BodyKind::full;
  int skip_first = 0;  // clip frames dropped from the start (e.g. an added T-pose)
};

struct BvhScene {
  Scene scene;
  std::string_view skeleton;  // the naming convention that matched (SkeletonMap::convention)
};

// Errors say which step failed: "<source>: BVH: ...", "<source>: skeleton: ...", "<source>:
// scene: ...", "<source>: too few frames" (with skip_first). Allocates.
Result<BvhScene> scene_from_bvh(std::string_view bvh_text, const SceneOptions& scene,
                                const BvhSceneOptions& options = {});

}  // namespace mocap

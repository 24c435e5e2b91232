// A BVH clip's text as a scene (see scene_from_bvh.h).
#include "mocap/core/scene_from_bvh.h"

#include "mocap/core/bvh.h"
#include "mocap/core/skeleton_map.h"

namespace mocap {

Result<BvhScene> scene_from_bvh(std::string_view bvh_text, const SceneOptions& scene,
                                const BvhSceneOptions& options) {
  const std::string at = options.source.empty() ? "" : options.source + ": ";
  auto clip = parse_bvh(bvh_text);
  if (!clip) return Error{at + "BVH: " + clip.error()};
  auto map = map_skeleton(*clip, options.map_body, options.map);
  if (!map) return Error{at + "skeleton: " + map.error()};
  std::vector<Joints3> positions = model_positions(*clip, *map);
  if (options.skip_first > 0) {
    const auto skip = static_cast<std::size_t>(options.skip_first);
    if (positions.size() <= skip + 1) return Error{at + "too few frames"};
    positions.erase(positions.begin(), positions.begin() + static_cast<std::ptrdiff_t>(skip));
  }
  auto made = make_scene(positions, clip->frame_time, scene);
  if (!made) return Error{at + "scene: " + made.error()};
  return BvhScene{std::move(*made), map->convention};
}

}  // namespace mocap

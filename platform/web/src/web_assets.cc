// The pages' URLs (see web_assets.h).
#include "mocap/web/web_assets.h"

#include <array>

namespace mocap::web {
namespace {

constexpr std::array kAssets = {
    WebAsset{"/", "index.html", "text/html; charset=utf-8", true},
    WebAsset{"/take.html", "take.html", "text/html; charset=utf-8", true},
    WebAsset{kLoginPage, "login.html", "text/html; charset=utf-8", false},
    WebAsset{"/login.js", "login.js", "text/javascript; charset=utf-8", false},
    WebAsset{"/style.css", "style.css", "text/css; charset=utf-8", false},
    // The pages' modules (data/web/*.js) and three.js (data/web/vendor/three, SOURCE.md there).
    WebAsset{"/app.js", "app.js", "text/javascript; charset=utf-8", true},
    WebAsset{"/takes.js", "takes.js", "text/javascript; charset=utf-8", true},
    WebAsset{"/state_bar.js", "state_bar.js", "text/javascript; charset=utf-8", true},
    WebAsset{"/take.js", "take.js", "text/javascript; charset=utf-8", true},
    WebAsset{"/playhead.js", "playhead.js", "text/javascript; charset=utf-8", true},
    WebAsset{"/timeline.js", "timeline.js", "text/javascript; charset=utf-8", true},
    WebAsset{"/skeleton_view.js", "skeleton_view.js", "text/javascript; charset=utf-8", true},
    WebAsset{"/vendor/three/three.module.js", "vendor/three/three.module.js",
             "text/javascript; charset=utf-8", true},
    WebAsset{"/vendor/three/three.core.js", "vendor/three/three.core.js",
             "text/javascript; charset=utf-8", true},
    WebAsset{"/vendor/three/BVHLoader.js", "vendor/three/BVHLoader.js",
             "text/javascript; charset=utf-8", true},
    WebAsset{"/vendor/three/OrbitControls.js", "vendor/three/OrbitControls.js",
             "text/javascript; charset=utf-8", true},
};

}  // namespace

const WebAsset* web_asset(std::string_view url) {
  for (const auto& asset : kAssets)
    if (url == asset.url) return &asset;
  return nullptr;
}

}  // namespace mocap::web

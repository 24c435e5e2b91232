// The pages' URLs (see web_assets.h).
#include "mocap/web/web_assets.h"

#include <array>

namespace mocap::web {
namespace {

constexpr std::array kAssets = {
    WebAsset{"/", "index.html", "text/html; charset=utf-8", true},
    WebAsset{"/take.html", "take.html", "text/html; charset=utf-8", true},
    WebAsset{kLoginPage, "login.html", "text/html; charset=utf-8", false},
    WebAsset{"/app.js", "app.js", "text/javascript; charset=utf-8", false},
    WebAsset{"/style.css", "style.css", "text/css; charset=utf-8", false},
};

}  // namespace

const WebAsset* web_asset(std::string_view url) {
  for (const auto& asset : kAssets)
    if (url == asset.url) return &asset;
  return nullptr;
}

}  // namespace mocap::web

// The pages, their scripts and styles and three.js, files of the assets folder (data/web in the
// source tree, share/mocapbox/web installed), each at a fixed URL: nothing else of that folder
// is served. Only the login page and what it needs are served without a session. Pure.
#pragma once

#include <string_view>

namespace mocap::web {

struct WebAsset {
  const char* url;   // "/"
  const char* file;  // "index.html", "vendor/three/three.module.js"
  const char* content_type;
  bool needs_session;  // without one: 303 to the login page
};

inline constexpr const char* kLoginPage = "/login.html";

// The asset at `url` (the path exactly as sent), or nullptr.
const WebAsset* web_asset(std::string_view url);

}  // namespace mocap::web

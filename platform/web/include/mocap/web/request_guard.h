// Cross-site request checks for state-changing requests. Browsers send Origin (or at least
// Referer) with a POST; a page on another site cannot make them name this server's Host. Clients
// that send neither (curl, scripts) are not browsers, so no other site is acting through them.
// The session's CSRF token (sessions.h) is the second, independent check. Pure.
#pragma once

#include <string_view>

namespace mocap::web {

// The host[:port] of an absolute http(s) URL ("http://10.0.0.2:8080/x" -> "10.0.0.2:8080"); empty
// when it is not one (including Origin: null).
std::string_view url_authority(std::string_view url);
// Whether a request with these headers (empty: absent) comes from this server's own pages: Origin
// when present, else Referer when present, must have the authority `host` (compared without
// case). Neither present: true. A present Origin or Referer with no Host: false.
bool same_origin(std::string_view host, std::string_view origin, std::string_view referer);

}  // namespace mocap::web

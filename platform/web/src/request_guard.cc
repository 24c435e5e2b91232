// Cross-site request checks (see request_guard.h).
#include "mocap/web/request_guard.h"

#include <algorithm>
#include <cctype>

namespace mocap::web {
namespace {

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

std::string_view url_authority(std::string_view url) {
  std::string_view rest;
  if (url.size() > 7 && equal_ignoring_case(url.substr(0, 7), "http://"))
    rest = url.substr(7);
  else if (url.size() > 8 && equal_ignoring_case(url.substr(0, 8), "https://"))
    rest = url.substr(8);
  else
    return {};
  return rest.substr(0, rest.find_first_of("/?#"));
}

bool same_origin(std::string_view host, std::string_view origin, std::string_view referer) {
  const std::string_view claimed = !origin.empty() ? origin : referer;
  if (claimed.empty()) return true;
  const std::string_view authority = url_authority(claimed);
  return !host.empty() && !authority.empty() && equal_ignoring_case(authority, host);
}

}  // namespace mocap::web

// What the web server answers, apart from HTTP plumbing (web_server.h):
//   POST /login    form field `password`: a session cookie (and its CSRF token in the JSON), or
//                  303 to / for a browser's form; 401 wrong, 429 too many tries (Retry-After)
//   POST /logout   ends the session (needs the CSRF token: header X-CSRF-Token or field csrf_token)
//   GET /api/takes the closed takes, newest first (take_catalog.h)
//   GET /api/state what serves and the CSRF token: a folder of takes (mocap serve), or the box's
//                  state, free space and takes left (mocapbox: RoutesOptions::box_state)
//   POST /api/record, /api/mark  a tap of the box's button (needs the CSRF token, as /logout);
//                  404 under mocap serve
//   GET /takes/NAME/FILE  a take's file (one byte range when asked)
//   GET /takes/NAME/take.zip  the whole take as one zip, made while it is sent (take_archive.h)
//   GET /, /take.html, /login.html, /app.js, /style.css  the pages (web_assets.h)
// Without a valid session each but /login and the login page's files answers 401 (the pages:
// 303 to the login page) and names no take. POSTs whose Origin or
// Referer is another site answer 403 and change nothing. Thread-safe.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mocap/core/result.h"
#include "mocap/web/login_limiter.h"
#include "mocap/web/sessions.h"
#include "mocap/web/take_catalog.h"

namespace mocap::web {

inline constexpr const char* kSessionCookie = "mocap_session";
inline constexpr const char* kCsrfHeader = "X-CSRF-Token";

struct Request {
  std::string method, path;  // path exactly as sent (not percent-decoded)
  std::string client;        // the peer's address
  std::string host, origin, referer, accept, range, csrf_header;  // headers; empty when absent
  std::string cookie;                                             // the session cookie's value
  std::string body;
};

struct Reply {
  int status = 200;
  std::string content_type = "application/json";
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  std::optional<TakeFile> file;  // served from `offset`, `length` bytes, instead of body
  std::uint64_t offset = 0, length = 0;
  // A body made while it is sent (a take's zip), instead of body, its length unknown: each call
  // puts the next bytes, at most `max`, into `out` and says how many, 0 at the end; an Error cuts
  // the connection off. Called on the server's threads, one call at a time.
  std::function<Result<std::size_t>(char* out, std::size_t max)> stream;
};

enum class BoxButton : std::uint8_t { record, mark };

struct RoutesOptions {
  std::string password_file;  // read at each login, so `mocap passwd` takes effect at once
  std::string assets_dir;     // the pages' files (web_assets.h)
  std::int64_t session_lifetime_ms = 12 * 3600 * 1000LL;
  LoginLimits login;
  std::function<std::int64_t()> now_ms;         // steady clock, ms
  std::function<void(const std::string&)> log;  // refused logins, password file errors
  // Set by the box (mocapbox), unset under `mocap serve` (a folder, not a box). Both are called on
  // the server's threads and must not block. box_state: {"state", and when they apply
  // "recording_s", "take", "fault"; "marks"}; press: queues a tap for the frame loop.
  std::function<nlohmann::json()> box_state;
  std::function<void(BoxButton)> press;
};

class Routes {
 public:
  Routes(TakeCatalog catalog, RoutesOptions options);
  Reply handle(const Request& request);

 private:
  Reply login(const Request& request);
  Reply logout(const Request& request, const std::string& csrf);
  Reply press(const Request& request, const std::string& csrf);
  // A state-changing request from another site, or without this session's CSRF token: the 403.
  std::optional<Reply> refuse_cross_site(const Request& request, const std::string& csrf) const;
  Reply take_file(const Request& request);
  Reply state(const std::string& csrf);
  Reply asset(const Request& request, bool logged_in) const;

  TakeCatalog catalog_;
  RoutesOptions options_;
  Sessions sessions_;
  std::mutex login_mutex_;  // one password check at a time (each costs 64 MiB and ~0.1 s)
  LoginLimiter limiter_;
};

}  // namespace mocap::web

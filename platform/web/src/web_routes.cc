// What the web server answers (see web_routes.h).
#include "mocap/web/web_routes.h"

#include <fstream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mocap/web/byte_range.h"
#include "mocap/web/form_body.h"
#include "mocap/web/password_file.h"
#include "mocap/web/request_guard.h"
#include "mocap/web/take_archive.h"
#include "mocap/web/takes_space.h"
#include "mocap/web/web_assets.h"

namespace mocap::web {
namespace {

Reply json_reply(int status, const nlohmann::json& j) {
  Reply r;
  r.status = status;
  r.body = j.dump() + "\n";
  return r;
}

Reply error_reply(int status, const std::string& message) {
  return json_reply(status, {{"error", message}});
}

bool wants_html(const Request& request) {
  return request.accept.find("text/html") != std::string::npos;
}

std::string session_cookie(const std::string& value, std::int64_t max_age_s) {
  return std::string(kSessionCookie) + "=" + value +
         "; Path=/; Max-Age=" + std::to_string(max_age_s) + "; HttpOnly; SameSite=Strict";
}

bool is_read(const std::string& method) { return method == "GET" || method == "HEAD"; }

Reply redirect(const std::string& location) {
  Reply r = json_reply(303, {{"location", location}});
  r.headers.emplace_back("Location", location);
  return r;
}

// The whole take as one zip, pulled by the server piece by piece; the archive (its files open)
// lives until the server frees the reply: the end, or the client hanging up.
Reply take_zip(const TakeCatalog& catalog, const std::string& name,
               const std::function<void(const std::string&)>& log) {
  auto zip = TakeArchive::open(catalog, name);
  if (!zip) return error_reply(404, zip.error());
  Reply r;
  r.content_type = "application/zip";
  r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + name + ".zip\"");
  r.stream = [zip = std::shared_ptr<TakeArchive>(std::move(*zip)), log](
                 char* out, std::size_t max) -> Result<std::size_t> {
    auto n = zip->read(out, max);
    if (!n && log) log("zip cut off: " + n.error());
    return n;
  };
  return r;
}

}  // namespace

Routes::Routes(TakeCatalog catalog, RoutesOptions options)
    : catalog_(std::move(catalog)),
      options_(std::move(options)),
      sessions_(options_.session_lifetime_ms),
      limiter_(options_.login) {}

Reply Routes::handle(const Request& request) {
  const std::string& path = request.path;
  if (path == "/login") {
    if (request.method != "POST") return error_reply(405, "POST the form field password");
    return login(request);
  }
  // Before anything else, so that nothing about the takes is told to a stranger.
  const auto csrf = sessions_.find(request.cookie, options_.now_ms());
  if (web_asset(path)) return asset(request, csrf.has_value());
  const bool is_press = path == "/api/record" || path == "/api/mark";
  const bool known = path == "/logout" || path == "/api/takes" || path == "/api/state" ||
                     is_press || path.starts_with("/takes/");
  if (!known) return error_reply(404, "not found");
  if (!csrf) return error_reply(401, "log in first: POST /login");
  if (path == "/logout") {
    if (request.method != "POST") return error_reply(405, "POST /logout");
    return logout(request, *csrf);
  }
  if (is_press) {
    if (request.method != "POST") return error_reply(405, "POST " + path);
    return press(request, *csrf);
  }
  if (!is_read(request.method)) return error_reply(405, "GET only");
  if (path == "/api/takes") return json_reply(200, catalog_.list());
  if (path == "/api/state") return state(*csrf);
  return take_file(request);
}

Reply Routes::login(const Request& request) {
  if (!same_origin(request.host, request.origin, request.referer))
    return error_reply(403, "cross-site login refused");
  const auto password = form_field(request.body, "password");
  if (!password) return error_reply(400, "the form field password is missing");
  const std::lock_guard lock(login_mutex_);
  const std::int64_t now = options_.now_ms();
  if (const std::int64_t wait = limiter_.wait_ms(request.client, now); wait > 0) {
    Reply r = wants_html(request) ? redirect(std::string(kLoginPage) + "#wait")
                                  : error_reply(429, "too many failed logins: wait");
    r.headers.emplace_back("Retry-After", std::to_string((wait + 999) / 1000));
    return r;
  }
  const auto hash = read_password_file(options_.password_file);
  if (!hash) {
    if (options_.log) options_.log("login refused: " + hash.error());
    return error_reply(500, "the server's password file cannot be read");
  }
  if (!verify_password(*hash, *password)) {
    limiter_.failed(request.client, now);
    if (options_.log) options_.log("wrong password from " + request.client);
    if (wants_html(request)) return redirect(std::string(kLoginPage) + "#wrong");
    return error_reply(401, "wrong password");
  }
  limiter_.succeeded(request.client);
  const SessionTokens tokens = sessions_.create(now);
  Reply r = json_reply(200, {{"csrf_token", tokens.csrf}});
  if (wants_html(request)) {
    r.status = 303;
    r.headers.emplace_back("Location", "/");
  }
  r.headers.emplace_back("Set-Cookie",
                         session_cookie(tokens.cookie, options_.session_lifetime_ms / 1000));
  return r;
}

std::optional<Reply> Routes::refuse_cross_site(const Request& request,
                                               const std::string& csrf) const {
  if (!same_origin(request.host, request.origin, request.referer))
    return error_reply(403, "cross-site request refused");
  const std::string token = !request.csrf_header.empty()
                                ? request.csrf_header
                                : form_field(request.body, "csrf_token").value_or("");
  if (!equal_constant_time(token, csrf))
    return error_reply(403, "the CSRF token is missing or wrong");
  return std::nullopt;
}

Reply Routes::logout(const Request& request, const std::string& csrf) {
  if (auto refused = refuse_cross_site(request, csrf)) return std::move(*refused);
  sessions_.end(request.cookie);
  Reply r = json_reply(200, {{"logged_out", true}});
  r.headers.emplace_back("Set-Cookie", session_cookie("", 0));
  return r;
}

Reply Routes::press(const Request& request, const std::string& csrf) {
  if (!options_.press || !options_.box_state)
    return error_reply(404, "not a box: mocap serve serves a folder of takes");
  if (auto refused = refuse_cross_site(request, csrf)) return std::move(*refused);
  options_.press(request.path == "/api/record" ? BoxButton::record : BoxButton::mark);
  // The state before the loop has seen the tap (it does within a frame or two): pages poll.
  return json_reply(200, {{"state", options_.box_state().value("state", "")}});
}

Reply Routes::state(const std::string& csrf) {
  const nlohmann::json takes = catalog_.list();
  if (!options_.box_state)
    return json_reply(
        200, {{"box", false}, {"state", "folder"}, {"takes", takes.size()}, {"csrf_token", csrf}});
  nlohmann::json j = options_.box_state();
  j["box"] = true;
  const auto free = free_bytes(catalog_.dir());
  if (!free && options_.log) options_.log(free.error());
  const TakesSpace space = takes_space(free ? *free : 0, takes);
  j["free_bytes"] = space.free_bytes;
  j["takes_left"] = space.takes_left ? nlohmann::json(*space.takes_left) : nlohmann::json();
  j["seconds_left"] = space.seconds_left ? nlohmann::json(*space.seconds_left) : nlohmann::json();
  j["takes"] = takes.size();
  j["csrf_token"] = csrf;
  return json_reply(200, j);
}

Reply Routes::asset(const Request& request, bool logged_in) const {
  const WebAsset& a = *web_asset(request.path);
  if (!is_read(request.method)) return error_reply(405, "GET only");
  if (a.needs_session && !logged_in) return redirect(kLoginPage);
  std::ifstream in(options_.assets_dir + "/" + a.file, std::ios::binary);
  if (!in) {
    if (options_.log) options_.log("page missing: " + options_.assets_dir + "/" + a.file);
    return error_reply(500, "the server's pages are missing");
  }
  std::ostringstream text;
  text << in.rdbuf();
  Reply r;
  r.content_type = a.content_type;
  r.body = text.str();
  return r;
}

Reply Routes::take_file(const Request& request) {
  // /takes/NAME/FILE, the path as sent: a name or file needing percent-encoding is no take's.
  const std::string rest = request.path.substr(std::string("/takes/").size());
  const auto slash = rest.find('/');
  if (slash == std::string::npos) return error_reply(404, "no such take file");
  if (rest.substr(slash + 1) == kTakeArchiveFile)
    return take_zip(catalog_, rest.substr(0, slash), options_.log);
  auto file = catalog_.open_file(rest.substr(0, slash), rest.substr(slash + 1));
  if (!file) return error_reply(404, file.error());
  Reply r;
  const std::uint64_t size = file->size();
  const ByteRange range = parse_byte_range(request.range, size);
  if (range.kind == ByteRange::unsatisfiable) {
    r = error_reply(416, "range not satisfiable");
    r.headers.emplace_back("Content-Range", "bytes */" + std::to_string(size));
    return r;
  }
  r.content_type = file->kind().content_type;
  r.headers.emplace_back("Accept-Ranges", "bytes");
  r.headers.emplace_back("Content-Disposition",
                         std::string(file->kind().download ? "attachment" : "inline") +
                             "; filename=\"" + rest.substr(0, slash) + "-" + file->kind().name +
                             "\"");
  r.offset = range.kind == ByteRange::part ? range.first : 0;
  r.length = range.kind == ByteRange::part ? range.length : size;
  if (range.kind == ByteRange::part) {
    r.status = 206;
    r.headers.emplace_back("Content-Range", "bytes " + std::to_string(range.first) + "-" +
                                                std::to_string(range.first + range.length - 1) +
                                                "/" + std::to_string(size));
  }
  r.file.emplace(std::move(*file));
  return r;
}

}  // namespace mocap::web

// The web server of the box and of `mocap serve`: libmicrohttpd's event loop on a pool of
// threads (a slow client holds a connection slot, never a thread), answering what web_routes.h
// says. Limits: an idle connection is closed after `timeout_s`; a request whose headers do not
// fit `connection_memory_bytes` is refused (431/413) and its connection closed; only POST /login
// may carry a body, of at most `max_body_bytes` (larger: 413, or the connection is cut off when a
// chunked body grows past it); at most `max_connections` at once, `per_ip_connections` from one
// address. Runs from start() to destruction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "mocap/core/result.h"
#include "mocap/web/login_limiter.h"
#include "mocap/web/web_routes.h"

struct MHD_Daemon;

namespace mocap::web {

struct WebLimits {
  unsigned threads = 2;
  unsigned max_connections = 32;
  unsigned per_ip_connections = 8;
  unsigned timeout_s = 10;
  std::size_t connection_memory_bytes = 16 * 1024;
  std::size_t max_body_bytes = 4096;
};

struct WebServerOptions {
  std::string takes_dir;
  std::string password_file;
  std::string assets_dir;        // the pages; empty: default_assets_dir()
  std::string bind = "0.0.0.0";  // an IPv4 or IPv6 address of this machine
  int port = 8080;               // 0: any free port (port() says which)
  WebLimits limits;
  // The server's threads run at this nice value (Linux: per thread), so that a box's frame loop
  // comes first when phones download while it records (docs/BOX.md, Under load).
  int nice = 0;
  std::int64_t session_lifetime_ms = 12 * 3600 * 1000LL;
  LoginLimits login;
  std::function<std::int64_t()> now_ms;         // steady clock in ms; default: the real one
  std::function<void(const std::string&)> log;  // refused logins, server errors; default: none
  // The box's state and its buttons (RoutesOptions); unset: a folder of takes (mocap serve).
  std::function<nlohmann::json()> box_state;
  std::function<void(BoxButton)> press;
};

class Routes;

// The pages installed beside the running binary (<prefix>/share/mocapbox/web), else the source
// tree's data/web.
std::string default_assets_dir();

class WebServer {
 public:
  // Errors name what: the takes folder missing, the password file unreadable or not a hash, the
  // address not this machine's, the port in use or privileged.
  static Result<std::unique_ptr<WebServer>> start(WebServerOptions options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;
  int port() const { return port_; }

 private:
  WebServer() = default;
  std::unique_ptr<Routes> routes_;
  WebLimits limits_;
  std::function<void(const std::string&)> log_;
  MHD_Daemon* daemon_ = nullptr;
  int port_ = 0;

  friend struct WebServerCallbacks;
};

}  // namespace mocap::web

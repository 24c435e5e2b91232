// The box's web server (see box_web.h). MOCAP_BOX_WEB: built with platform/web.
#include "mocap/firmware/box_web.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>

#include <sys/stat.h>

#if MOCAP_BOX_WEB
#include "mocap/web/password_file.h"
#include "mocap/web/web_server.h"
#endif

namespace mocap::firmware {
namespace {

#if !MOCAP_BOX_WEB
constexpr const char* kNotBuilt =
    "web: not built (libmicrohttpd, libsodium or libarchive missing when the box was built): the "
    "box records without it";
#else

bool exists(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0;
}

// Overwrites a string's bytes where the compiler cannot drop the writes.
void wipe(std::string& s) {
  volatile char* p = s.data();
  for (std::size_t i = 0; i < s.size(); ++i) p[i] = 0;
  s.clear();
}

// The clear file's bytes overwritten on the card before it is unlinked (a FAT file system
// rewrites a file's clusters in place; a card's wear levelling may still keep old copies).
Status remove_clear_file(const std::string& path, std::size_t size) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd >= 0) {
    const std::string zeros(size, '\0');
    const bool written =
        ::write(fd, zeros.data(), zeros.size()) == static_cast<ssize_t>(zeros.size()) &&
        ::fsync(fd) == 0;
    ::close(fd);
    (void)written;  // removed all the same
  }
  if (::unlink(path.c_str()) != 0) return Error{path + ": " + std::strerror(errno)};
  return Ok{};
}

// Run as root (the unit's start-up step), the file goes to the user the box runs as: the owner
// of the password file's folder (/var/lib/mocapbox).
void give_to_folder_owner(const std::string& path) {
  if (::geteuid() != 0) return;
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  struct stat st {};
  if (::stat(dir.c_str(), &st) == 0) (void)::chown(path.c_str(), st.st_uid, st.st_gid);
}

#endif

}  // namespace

bool settle_first_boot_password(const WebConfig& web, const LogLine& log) {
#if MOCAP_BOX_WEB
  const std::string& clear = web.first_boot_password_file;
  if (clear.empty()) return exists(web.password_file);
  const int fd = ::open(clear.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    if (errno != ENOENT)
      log("web: first-boot password file " + clear + ": " + std::strerror(errno));
    return exists(web.password_file);
  }
  std::string text(4096, '\0');
  std::size_t n = 0;
  for (ssize_t r; n < text.size() && (r = ::read(fd, text.data() + n, text.size() - n)) != 0;) {
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    n += static_cast<std::size_t>(r);
  }
  ::close(fd);
  const std::size_t size = n;
  text.resize(n);
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a Windows editor's BOM
  if (const auto nl = text.find('\n'); nl != std::string::npos) text.resize(nl);
  if (!text.empty() && text.back() == '\r') text.pop_back();
  if (text.empty()) {
    log("web: first-boot password file " + clear +
        " has no password on its first line: " + "not used");
    return exists(web.password_file);
  }
  auto hash = web::hash_password(text);
  wipe(text);
  if (!hash) {
    log("web: first-boot password not set: " + hash.error());
    return exists(web.password_file);
  }
  const bool replaced = exists(web.password_file);
  if (auto s = web::write_password_file(web.password_file, *hash); !s) {
    log("web: first-boot password not set: " + s.error());
    return exists(web.password_file);
  }
  give_to_folder_owner(web.password_file);
  if (auto s = remove_clear_file(clear, size); !s) {
    log("web: password " + std::string(replaced ? "replaced" : "set") + " from " + clear +
        " (hashed into " + web.password_file + "), but the clear file could not be removed (" +
        s.error() + "): remove it by hand");
    return true;
  }
  log("web: password " + std::string(replaced ? "replaced" : "set") + " from the first-boot file " +
      clear + " (hashed into " + web.password_file + "; the clear file overwritten and removed)");
  return true;
#else
  (void)web;
  log(kNotBuilt);
  return false;
#endif
}

#if MOCAP_BOX_WEB

struct BoxWeb::Server {
  std::mutex log_mutex;  // the server's threads log one line at a time
  LogLine log;
  std::unique_ptr<web::WebServer> server;
};

BoxWeb::BoxWeb(std::unique_ptr<Server> server) : server_(std::move(server)) {}
BoxWeb::~BoxWeb() = default;
int BoxWeb::port() const { return server_->server->port(); }

std::unique_ptr<BoxWeb> BoxWeb::start(const BoxConfig& config, BoxControl& control,
                                      const LogLine& log) {
  const WebConfig& w = config.web;
  if (!w.enabled) {
    log("web: off (web.enabled is false)");
    return nullptr;
  }
  const char* records = "; the box records without it";
  if (!settle_first_boot_password(w, log)) {
    log("web: not started: no password set. Set one with `sudo -u mocapbox mocap passwd " +
        w.password_file + "` (then restart the box), or put a one-line " +
        std::filesystem::path(w.first_boot_password_file.empty()
                                  ? std::string("mocapbox-password.txt")
                                  : w.first_boot_password_file)
            .filename()
            .string() +
        " on the SD card's boot partition" + records);
    return nullptr;
  }
  std::error_code ec;
  std::filesystem::create_directories(config.output_dir, ec);  // the box makes it at a take too
  auto server = std::make_unique<Server>();
  server->log = log;
  web::WebServerOptions o;
  o.takes_dir = config.output_dir;
  o.password_file = w.password_file;
  o.bind = w.bind;
  o.port = w.port;
  o.nice =
      10;  // the frame loop first: downloads share what CPU it leaves (docs/BOX.md, Under load)
  Server* s = server.get();
  o.log = [s](const std::string& line) {
    const std::lock_guard lock(s->log_mutex);
    s->log("web: " + line);
  };
  o.box_state = [&control] { return status_json(control.status()); };
  o.press = [&control](web::BoxButton b) {
    control.press(b == web::BoxButton::record ? platform::Button::record : platform::Button::mark);
  };
  auto started = web::WebServer::start(std::move(o));
  if (!started) {
    log("web: not started: " + started.error() + records);
    return nullptr;
  }
  server->server = std::move(*started);
  const std::string host = w.bind.find(':') != std::string::npos ? "[" + w.bind + "]" : w.bind;
  {
    const std::lock_guard lock(s->log_mutex);
    log("web: http://" + host + ":" + std::to_string(server->server->port()) + "/ serves " +
        config.output_dir + " behind the password in " + w.password_file);
  }
  return std::unique_ptr<BoxWeb>(new BoxWeb(std::move(server)));
}

#else

struct BoxWeb::Server {};

BoxWeb::BoxWeb(std::unique_ptr<Server> server) : server_(std::move(server)) {}
BoxWeb::~BoxWeb() = default;
int BoxWeb::port() const { return 0; }

std::unique_ptr<BoxWeb> BoxWeb::start(const BoxConfig& config, BoxControl&, const LogLine& log) {
  if (config.web.enabled) log(kNotBuilt);
  return nullptr;
}

#endif

}  // namespace mocap::firmware

// libmicrohttpd plumbing of the web server (see web_server.h): requests in, web_routes.h's replies
// out.
#include "mocap/web/web_server.h"

#include <microhttpd.h>
#include <unistd.h>

#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/resource.h>

#include "listen_socket.h"
#include "mocap/web/password_file.h"
#include "mocap/web/web_routes.h"

namespace mocap::web {

// A request being received: its body so far (only POST /login has one).
struct PendingRequest {
  std::string body;
};

// What a streamed reply's body comes from (Reply::stream), owned by its MHD response.
using StreamBody = std::function<Result<std::size_t>(char*, std::size_t)>;
// The most a streamed body is asked for at a time (MHD asks for less when its buffer is fuller).
constexpr std::size_t kStreamBlockBytes = 32 * 1024;

struct WebServerCallbacks {
  static std::string header(MHD_Connection* c, const char* name,
                            MHD_ValueKind kind = MHD_HEADER_KIND) {
    const char* v = MHD_lookup_connection_value(c, kind, name);
    return v ? v : "";
  }

  static std::string client_address(MHD_Connection* c) {
    const MHD_ConnectionInfo* info = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
    if (!info || !info->client_addr) return "?";
    char text[INET6_ADDRSTRLEN] = "?";
    const sockaddr* a = info->client_addr;
    if (a->sa_family == AF_INET)
      ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a)->sin_addr, text, sizeof text);
    else if (a->sa_family == AF_INET6)
      ::inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(a)->sin6_addr, text,
                  sizeof text);
    return text;
  }

  static MHD_Result queue(MHD_Connection* c, Reply reply) {
    MHD_Response* response = nullptr;
    if (reply.file) {
      const int fd = reply.file->release();
      response = MHD_create_response_from_fd_at_offset64(reply.length, fd,
                                                         static_cast<int64_t>(reply.offset));
      if (!response) ::close(fd);
    } else if (reply.stream) {
      // Chunked: the length is known only at the end. MHD frees the body when the response
      // goes, also when the client hangs up midway.
      auto* body = new StreamBody(std::move(reply.stream));
      response = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, kStreamBlockBytes,
                                                   &WebServerCallbacks::pull, body,
                                                   &WebServerCallbacks::free_stream);
      if (!response) delete body;
    } else {
      response = MHD_create_response_from_buffer(reply.body.size(), reply.body.data(),
                                                 MHD_RESPMEM_MUST_COPY);
    }
    if (!response) return MHD_NO;
    MHD_add_response_header(response, "Content-Type", reply.content_type.c_str());
    // Nothing is cached, sniffed, framed by another site or leaks its URL in a Referer.
    MHD_add_response_header(response, "Cache-Control", "no-store");
    MHD_add_response_header(response, "X-Content-Type-Options", "nosniff");
    MHD_add_response_header(response, "X-Frame-Options", "DENY");
    MHD_add_response_header(response, "Referrer-Policy", "same-origin");
    MHD_add_response_header(response, "Content-Security-Policy",
                            "default-src 'self'; frame-ancestors 'none'");
    for (const auto& [name, value] : reply.headers)
      MHD_add_response_header(response, name.c_str(), value.c_str());
    const MHD_Result queued = MHD_queue_response(c, static_cast<unsigned>(reply.status), response);
    MHD_destroy_response(response);
    return queued;
  }

  static ssize_t pull(void* cls, std::uint64_t /*pos*/, char* out, std::size_t max) {
    auto n = (*static_cast<StreamBody*>(cls))(out, max);
    if (!n) return MHD_CONTENT_READER_END_WITH_ERROR;
    if (*n == 0) return MHD_CONTENT_READER_END_OF_STREAM;
    return static_cast<ssize_t>(*n);
  }

  static void free_stream(void* cls) { delete static_cast<StreamBody*>(cls); }

  static MHD_Result refuse(MHD_Connection* c, int status, const char* message) {
    Reply r;
    r.status = status;
    r.body = std::string("{\"error\":\"") + message + "\"}\n";
    return queue(c, std::move(r));
  }

  static MHD_Result on_request(void* cls, MHD_Connection* c, const char* url, const char* method,
                               const char* /*version*/, const char* upload_data,
                               std::size_t* upload_size, void** context) {
    auto* server = static_cast<WebServer*>(cls);
    auto* pending = static_cast<PendingRequest*>(*context);
    if (!pending) {
      // The headers are in: refuse a body that is not a small login form before reading it.
      const std::string length = header(c, "Content-Length");
      const bool chunked = !header(c, "Transfer-Encoding").empty();
      const bool has_body = chunked || (!length.empty() && length != "0");
      const bool may_have_body = std::strcmp(method, "POST") == 0;
      if (has_body &&
          (!may_have_body || (!length.empty() && std::strtoull(length.c_str(), nullptr, 10) >
                                                     server->limits_.max_body_bytes)))
        return refuse(c, 413, "request body too large");
      *context = new PendingRequest;
      return MHD_YES;
    }
    if (*upload_size != 0) {
      // A chunked body growing past the limit: cut the connection off.
      if (pending->body.size() + *upload_size > server->limits_.max_body_bytes) return MHD_NO;
      pending->body.append(upload_data, *upload_size);
      *upload_size = 0;
      return MHD_YES;
    }
    Request request;
    request.method = method;
    request.path = url;
    request.client = client_address(c);
    request.host = header(c, "Host");
    request.origin = header(c, "Origin");
    request.referer = header(c, "Referer");
    request.accept = header(c, "Accept");
    request.range = header(c, "Range");
    request.csrf_header = header(c, kCsrfHeader);
    request.cookie = header(c, kSessionCookie, MHD_COOKIE_KIND);
    request.body = std::move(pending->body);
    return queue(c, server->routes_->handle(request));
  }

  static void on_completed(void* /*cls*/, MHD_Connection* /*c*/, void** context,
                           MHD_RequestTerminationCode /*code*/) {
    delete static_cast<PendingRequest*>(*context);
    *context = nullptr;
  }

  // The path is kept as sent: a take name or file that needs percent-decoding is no take's, and
  // decoding would turn %2e%2e%2f into ../ or %00 into an early end.
  static std::size_t keep_escaped(void* /*cls*/, MHD_Connection* /*c*/, char* s) {
    return std::strlen(s);
  }

  static void on_log(void* cls, const char* format, va_list args) {
    auto* server = static_cast<WebServer*>(cls);
    char text[512];
    std::vsnprintf(text, sizeof text, format, args);
    std::string line(text);
    while (!line.empty() && line.back() == '\n') line.pop_back();
    if (server->log_) server->log_("web server: " + line);
  }
};

std::string default_assets_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share/mocapbox/web";
    if (std::filesystem::is_directory(installed, ec)) return installed.string();
  }
  return MOCAP_SOURCE_WEB_DIR;
}

Result<std::unique_ptr<WebServer>> WebServer::start(WebServerOptions options) {
  if (options.assets_dir.empty()) options.assets_dir = default_assets_dir();
  auto catalog = TakeCatalog::open(options.takes_dir);
  if (!catalog) return Error{catalog.error()};
  if (auto hash = read_password_file(options.password_file); !hash) return Error{hash.error()};
  auto socket = open_listen_socket(options.bind, options.port);
  if (!socket) return Error{socket.error()};

  std::unique_ptr<WebServer> server(new WebServer);
  server->limits_ = options.limits;
  server->log_ = options.log;
  server->port_ = socket->port;
  if (!options.now_ms)
    options.now_ms = [] {
      return std::chrono::duration_cast<std::chrono::milliseconds>(
                 std::chrono::steady_clock::now().time_since_epoch())
          .count();
    };
  server->routes_ = std::make_unique<Routes>(
      std::move(*catalog),
      RoutesOptions{options.password_file, options.assets_dir, options.session_lifetime_ms,
                    options.login, options.now_ms, options.log, options.box_state, options.press});
  const WebLimits& l = options.limits;
  // The logger first: libmicrohttpd reports errors in the options after it through it.
  // Started from a thread of its own at the asked nice value: the pool's threads, created by
  // MHD_start_daemon, inherit it (a Linux thread's nice value is its own, copied to the threads
  // it creates), and the caller's priority stays as it was.
  std::thread([&] {
    if (options.nice != 0) ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), options.nice);
    server->daemon_ = MHD_start_daemon(
        MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_EPOLL | MHD_USE_ERROR_LOG, 0, nullptr, nullptr,
        &WebServerCallbacks::on_request, server.get(), MHD_OPTION_EXTERNAL_LOGGER,
        &WebServerCallbacks::on_log, server.get(), MHD_OPTION_LISTEN_SOCKET, socket->fd,
        MHD_OPTION_THREAD_POOL_SIZE, l.threads, MHD_OPTION_CONNECTION_LIMIT, l.max_connections,
        MHD_OPTION_PER_IP_CONNECTION_LIMIT, l.per_ip_connections, MHD_OPTION_CONNECTION_TIMEOUT,
        l.timeout_s, MHD_OPTION_CONNECTION_MEMORY_LIMIT, l.connection_memory_bytes,
        MHD_OPTION_UNESCAPE_CALLBACK, &WebServerCallbacks::keep_escaped, nullptr,
        MHD_OPTION_STRICT_FOR_CLIENT, 1, MHD_OPTION_NOTIFY_COMPLETED,
        &WebServerCallbacks::on_completed, nullptr, MHD_OPTION_END);
  }).join();
  if (!server->daemon_) {
    ::close(socket->fd);
    return Error{"the web server on port " + std::to_string(socket->port) + " did not start"};
  }
  return server;
}

WebServer::~WebServer() {
  if (daemon_) MHD_stop_daemon(daemon_);  // closes the listening socket too
}

}  // namespace mocap::web

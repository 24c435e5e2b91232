// A plain-socket HTTP/1.1 client for the web server's tests: it sends exactly the bytes it is
// given (no normalising of `..` or percent-encoding, as curl and browsers would do), so the
// tests see what the server does with hostile requests.
#pragma once

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

namespace mocap::web::test {

// A connected socket to 127.0.0.1:port (closed on destruction); fd < 0 when connecting failed.
struct Connection {
  int fd = -1;
  explicit Connection(int port) {
    fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      fd = -1;
    }
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  Connection(Connection&& o) noexcept : fd(std::exchange(o.fd, -1)) {}
  ~Connection() {
    if (fd >= 0) ::close(fd);
  }
  // False when the server has closed or reset the connection.
  bool send(const std::string& bytes) const {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t w = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (w <= 0) return false;
      done += static_cast<std::size_t>(w);
    }
    return true;
  }
  // Everything until the server closes, or until `timeout_ms` pass without a byte.
  std::string receive_all(int timeout_ms = 5000) const {
    std::string out;
    char buf[65536];
    for (;;) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, timeout_ms) <= 0) break;
      const ssize_t r = ::recv(fd, buf, sizeof buf, 0);
      if (r <= 0) break;
      out.append(buf, static_cast<std::size_t>(r));
    }
    return out;
  }
  // Whether the server closed the connection within `timeout_ms` (EOF or reset).
  bool closed_within(int timeout_ms) const {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    char buf[4096];
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      if (::recv(fd, buf, sizeof buf, 0) <= 0) return true;
    }
    return false;
  }
};

struct HttpReply {
  int status = 0;  // 0: no answer at all
  std::string head, body;
  // The first header `name` (case-insensitive), or "".
  std::string header(const std::string& name) const {
    std::size_t pos = head.find("\r\n");
    while (pos != std::string::npos && pos + 2 < head.size()) {
      const std::size_t end = head.find("\r\n", pos + 2);
      const std::string line = head.substr(pos + 2, end - pos - 2);
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos && colon == name.size() &&
          std::equal(name.begin(), name.end(), line.begin(),
                     [](char a, char b) { return std::tolower(a) == std::tolower(b); }))
        return line.substr(line.find_first_not_of(' ', colon + 1));
      pos = end;
    }
    return "";
  }
};

inline HttpReply parse_reply(const std::string& raw) {
  HttpReply r;
  const std::size_t split = raw.find("\r\n\r\n");
  if (raw.rfind("HTTP/1.", 0) != 0 || split == std::string::npos) return r;
  r.head = raw.substr(0, split);
  r.body = raw.substr(split + 4);
  r.status = std::stoi(raw.substr(9, 3));
  return r;
}

// Sends `raw` as it is and reads the answer until the server closes.
inline HttpReply exchange_raw(int port, const std::string& raw, int timeout_ms = 5000) {
  const Connection c(port);
  if (c.fd < 0 || !c.send(raw)) return {};
  return parse_reply(c.receive_all(timeout_ms));
}

// One request with Host, Connection: close, the given headers and body (Content-Length when the
// body is not empty).
inline HttpReply request(int port, const std::string& method, const std::string& target,
                         const std::vector<std::pair<std::string, std::string>>& headers = {},
                         const std::string& body = "") {
  std::string raw = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                    "\r\nConnection: close\r\n";
  for (const auto& [name, value] : headers) raw += name + ": " + value + "\r\n";
  if (!body.empty()) raw += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  raw += "\r\n" + body;
  return exchange_raw(port, raw);
}

}  // namespace mocap::web::test

// The web server's listening socket (see listen_socket.h).
#include "listen_socket.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

namespace mocap::web {

Result<ListenSocket> open_listen_socket(const std::string& address, int port) {
  const std::string where = "port " + std::to_string(port) + " on " + address;
  if (port < 0 || port > 65535) return Error{where + ": the port is not 0-65535"};
  sockaddr_storage storage{};
  socklen_t length = 0;
  int family = AF_INET;
  auto* v4 = reinterpret_cast<sockaddr_in*>(&storage);
  auto* v6 = reinterpret_cast<sockaddr_in6*>(&storage);
  if (::inet_pton(AF_INET, address.c_str(), &v4->sin_addr) == 1) {
    v4->sin_family = AF_INET;
    v4->sin_port = htons(static_cast<std::uint16_t>(port));
    length = sizeof *v4;
  } else if (::inet_pton(AF_INET6, address.c_str(), &v6->sin6_addr) == 1) {
    family = AF_INET6;
    v6->sin6_family = AF_INET6;
    v6->sin6_port = htons(static_cast<std::uint16_t>(port));
    length = sizeof *v6;
  } else {
    return Error{"'" + address + "' is not an IPv4 or IPv6 address to listen on"};
  }
  const int fd = ::socket(family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return Error{where + ": socket: " + std::strerror(errno)};
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&storage), length) != 0) {
    const int e = errno;
    ::close(fd);
    if (e == EADDRINUSE) return Error{where + " is in use (another server? choose --port)"};
    if (e == EACCES) return Error{where + ": permission denied (ports below 1024 need root)"};
    if (e == EADDRNOTAVAIL)
      return Error{where + ": " + address + " is not an address of this machine"};
    return Error{where + ": " + std::strerror(e)};
  }
  if (::listen(fd, 64) != 0) {
    const int e = errno;
    ::close(fd);
    return Error{where + ": listen: " + std::strerror(e)};
  }
  sockaddr_storage bound{};
  socklen_t bound_length = sizeof bound;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &bound_length);
  const int actual = family == AF_INET ? ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port)
                                       : ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port);
  return ListenSocket{fd, actual};
}

}  // namespace mocap::web

// The web server's listening socket, opened here rather than by libmicrohttpd so that a failure
// says exactly what is wrong (port in use, privileged port, an address not this machine's).
#pragma once

#include <string>

#include "mocap/core/result.h"

namespace mocap::web {

struct ListenSocket {
  int fd = -1;
  int port = 0;  // the port bound (the one asked for, or the kernel's choice for 0)
};

// A TCP socket bound to `address` (IPv4 or IPv6) and `port`, listening. Errors name both.
Result<ListenSocket> open_listen_socket(const std::string& address, int port);

}  // namespace mocap::web

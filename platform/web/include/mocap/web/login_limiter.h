// Limits password guessing: per client address, after a few free failures each further attempt
// waits twice as long as the last (up to a cap); and over all addresses, at most so many failures
// in a sliding window (so many addresses cannot guess fast either). A success clears its address.
// Times are passed in (ms on a steady clock). Not thread-safe: the caller serializes logins.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>

namespace mocap::web {

struct LoginLimits {
  int free_failures = 3;                  // per address, before any wait
  std::int64_t first_wait_ms = 1000;      // after the first failure beyond those, doubling
  std::int64_t max_wait_ms = 5 * 60'000;  // the cap of the per-address wait
  int window_failures = 20;               // over all addresses, within window_ms
  std::int64_t window_ms = 60'000;
  std::size_t max_addresses = 4096;  // addresses remembered (the oldest are forgotten first)
};

class LoginLimiter {
 public:
  explicit LoginLimiter(LoginLimits limits = {}) : limits_(limits) {}
  // How long `address` must wait before its next attempt is looked at; 0: now.
  std::int64_t wait_ms(const std::string& address, std::int64_t now_ms);
  void failed(const std::string& address, std::int64_t now_ms);
  void succeeded(const std::string& address);

 private:
  struct Record {
    int failures = 0;
    std::int64_t last_ms = 0;
  };
  LoginLimits limits_;
  std::unordered_map<std::string, Record> addresses_;
  std::deque<std::int64_t> recent_failures_;  // times of failures within the window
};

}  // namespace mocap::web

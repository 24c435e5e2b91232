// Login sessions of the web server: each a random 256-bit token (the cookie) and a second one
// that state-changing requests must carry (the CSRF token), both from libsodium's CSPRNG, kept in
// memory only (a restart logs everyone out) and expiring a fixed time after login. Times are
// passed in (ms on a steady clock), so tests move them. Thread-safe; allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace mocap::web {

struct SessionTokens {
  std::string cookie;  // 64 hex digits
  std::string csrf;    // 64 hex digits
};

class Sessions {
 public:
  // `lifetime_ms` after login a session ends; at most `capacity` live at once (a new login
  // beyond it ends the one that would expire first).
  explicit Sessions(std::int64_t lifetime_ms, std::size_t capacity = 32);

  SessionTokens create(std::int64_t now_ms);
  // The session's CSRF token when `cookie` names a live session (compared in constant time).
  std::optional<std::string> find(const std::string& cookie, std::int64_t now_ms);
  // Ends the session; false when there was none.
  bool end(const std::string& cookie);
  std::size_t live(std::int64_t now_ms);
  std::int64_t lifetime_ms() const { return lifetime_ms_; }

 private:
  struct Entry {
    SessionTokens tokens;
    std::int64_t expires_ms = 0;
  };
  // The entry for `cookie`, or end(); drops expired entries first. Caller holds mutex_.
  std::vector<Entry>::iterator locate(const std::string& cookie, std::int64_t now_ms);

  std::int64_t lifetime_ms_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

// 32 random bytes as 64 lower-case hex digits.
std::string random_token();
// Whether two strings are equal, in time that depends only on their lengths.
bool equal_constant_time(const std::string& a, const std::string& b);

}  // namespace mocap::web

// Login sessions (see sessions.h).
#include "mocap/web/sessions.h"

#include <sodium.h>

#include <algorithm>
#include <array>
#include <limits>

namespace mocap::web {

std::string random_token() {
  if (sodium_init() < 0) std::abort();  // no randomness: nothing safe to hand out
  std::array<unsigned char, 32> bytes{};
  randombytes_buf(bytes.data(), bytes.size());
  std::array<char, 2 * 32 + 1> hex{};
  sodium_bin2hex(hex.data(), hex.size(), bytes.data(), bytes.size());
  return {hex.data(), 2 * bytes.size()};
}

bool equal_constant_time(const std::string& a, const std::string& b) {
  return a.size() == b.size() && sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

Sessions::Sessions(std::int64_t lifetime_ms, std::size_t capacity)
    : lifetime_ms_(lifetime_ms), capacity_(std::max<std::size_t>(capacity, 1)) {}

std::vector<Sessions::Entry>::iterator Sessions::locate(const std::string& cookie,
                                                        std::int64_t now_ms) {
  std::erase_if(entries_, [now_ms](const Entry& e) { return e.expires_ms <= now_ms; });
  auto found = entries_.end();
  // Every entry is compared, so the time taken does not say which one matched.
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (equal_constant_time(it->tokens.cookie, cookie)) found = it;
  return found;
}

SessionTokens Sessions::create(std::int64_t now_ms) {
  const std::lock_guard lock(mutex_);
  locate("", now_ms);
  if (entries_.size() >= capacity_)
    entries_.erase(std::min_element(
        entries_.begin(), entries_.end(),
        [](const Entry& a, const Entry& b) { return a.expires_ms < b.expires_ms; }));
  Entry entry{{random_token(), random_token()}, now_ms + lifetime_ms_};
  entries_.push_back(entry);
  return entry.tokens;
}

std::optional<std::string> Sessions::find(const std::string& cookie, std::int64_t now_ms) {
  const std::lock_guard lock(mutex_);
  const auto it = locate(cookie, now_ms);
  if (it == entries_.end()) return std::nullopt;
  return it->tokens.csrf;
}

bool Sessions::end(const std::string& cookie) {
  const std::lock_guard lock(mutex_);
  const auto it = locate(cookie, std::numeric_limits<std::int64_t>::min());
  if (it == entries_.end()) return false;
  entries_.erase(it);
  return true;
}

std::size_t Sessions::live(std::int64_t now_ms) {
  const std::lock_guard lock(mutex_);
  locate("", now_ms);
  return entries_.size();
}

}  // namespace mocap::web

// Login rate limits (see login_limiter.h).
#include "mocap/web/login_limiter.h"

#include <algorithm>

namespace mocap::web {

std::int64_t LoginLimiter::wait_ms(const std::string& address, std::int64_t now_ms) {
  while (!recent_failures_.empty() && recent_failures_.front() + limits_.window_ms <= now_ms)
    recent_failures_.pop_front();
  std::int64_t wait = 0;
  if (static_cast<int>(recent_failures_.size()) >= limits_.window_failures)
    wait = recent_failures_.front() + limits_.window_ms - now_ms;
  const auto it = addresses_.find(address);
  if (it != addresses_.end() && it->second.failures >= limits_.free_failures) {
    const int doublings = std::min(it->second.failures - limits_.free_failures, 30);
    const std::int64_t backoff = std::min(limits_.max_wait_ms, limits_.first_wait_ms << doublings);
    wait = std::max(wait, it->second.last_ms + backoff - now_ms);
  }
  return std::max<std::int64_t>(wait, 0);
}

void LoginLimiter::failed(const std::string& address, std::int64_t now_ms) {
  recent_failures_.push_back(now_ms);
  if (addresses_.size() >= limits_.max_addresses && !addresses_.contains(address)) {
    const auto oldest = std::min_element(
        addresses_.begin(), addresses_.end(),
        [](const auto& a, const auto& b) { return a.second.last_ms < b.second.last_ms; });
    addresses_.erase(oldest);
  }
  Record& r = addresses_[address];
  ++r.failures;
  r.last_ms = now_ms;
}

void LoginLimiter::succeeded(const std::string& address) { addresses_.erase(address); }

}  // namespace mocap::web

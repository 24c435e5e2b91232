// Stateless randomness (internal): splitmix64, so that any frame's or pixel's random draw depends
// only on its seed and index, never on what was drawn before.
#pragma once

#include <cstdint>

namespace mocap::sim::detail {

constexpr std::uint64_t mix(std::uint64_t x) {  // splitmix64's step and finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from a hash.
constexpr double unit_interval(std::uint64_t h) {
  return static_cast<double>(h >> 11) / 9007199254740992.0;  // 2^53
}

}  // namespace mocap::sim::detail

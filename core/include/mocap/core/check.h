// MOCAP_CHECK: the one handler for programming errors (broken invariants), never for bad input.
#pragma once

namespace mocap {
[[noreturn]] void check_failed(const char* condition, const char* message, const char* file,
                               int line);
}  // namespace mocap

#define MOCAP_CHECK(condition, message)                                               \
  do {                                                                                \
    if (!(condition)) ::mocap::check_failed(#condition, message, __FILE__, __LINE__); \
  } while (false)

// libFuzzer target: a pose prior file (share/mocapbox/prior/*.bin, `mocap eval --prior FILE`),
// read by PosePrior::parse. Bytes from anywhere must give a prior or an error naming what is
// wrong, never a crash or an out-of-bounds read; a prior it accepts serializes back to the same
// bytes and can be evaluated on any pose.
//
// The file ends in an FNV-1a checksum, which random mutations almost never match, so when the
// first byte is odd the target rewrites the last 8 bytes with the checksum of the rest (as a
// well-formed writer would) and parses that instead: the fuzzer then reaches the shape and value
// checks behind the checksum too.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mocap/core/body_model.h"
#include "mocap/core/pose_prior.h"

namespace {

std::uint64_t fnv1a(std::span<const std::uint8_t> bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const std::uint8_t b : bytes) h = (h ^ b) * 1099511628211ULL;
  return h;
}

void check(std::span<const std::uint8_t> bytes) {
  auto prior = mocap::PosePrior::parse(bytes);
  if (!prior.ok()) {
    if (prior.error().empty()) std::abort();  // errors must say what is wrong
    return;
  }
  const std::vector<std::uint8_t> again = prior->serialize();
  if (again.size() != bytes.size() || std::memcmp(again.data(), bytes.data(), bytes.size()) != 0)
    std::abort();  // a file it accepts round-trips exactly
  mocap::Joints3 pose;
  for (std::size_t j = 0; j < pose.size(); ++j) {
    // Some joints apart, some on top of each other (degenerate frames), from the input bytes.
    const auto b = static_cast<float>(bytes[j % bytes.size()]);
    pose[j] = Eigen::Vector3f(b, static_cast<float>(j % 3), -b * 0.5f);
  }
  for (const auto body : {mocap::BodyKind::upper, mocap::BodyKind::full}) {
    const float cost = prior->cost(pose, body);
    static_cast<void>(cost);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  check(bytes);
  if (size > 8 && (data[0] & 1U) != 0) {
    std::vector<std::uint8_t> fixed(data, data + size);
    const std::uint64_t sum = fnv1a(std::span(fixed).first(size - 8));
    for (std::size_t i = 0; i < 8; ++i) {
      fixed[size - 8 + i] = static_cast<std::uint8_t>(sum >> (8 * i));
    }
    check(fixed);
  }
  return 0;
}

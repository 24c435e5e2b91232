// The shipped pose networks (data/models) for tests: read and parsed once per process.
#pragma once

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocap/core/keypoints/tflite_graph.h"

namespace mocap::test {

inline std::string model_path(const std::string& name) {
  return std::string(MOCAP_SOURCE_DIR) + "/data/models/" + name;
}

inline std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

// A shipped model's graph (a copy: networks take theirs).
inline keypoints::Graph shipped_graph(const std::string& name) {
  static std::vector<std::pair<std::string, keypoints::Graph>> cache;
  for (const auto& [n, g] : cache)
    if (n == name) return g;
  auto g = keypoints::read_tflite(file_bytes(model_path(name)));
  EXPECT_TRUE(g.ok()) << name << ": " << (g.ok() ? "" : g.error());
  cache.emplace_back(name, g.ok() ? *g : keypoints::Graph{});
  return cache.back().second;
}

}  // namespace mocap::test

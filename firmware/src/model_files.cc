// Loading and checking the pose networks' files (see model_files.h).
#include "mocap/firmware/model_files.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include <openssl/evp.h>

namespace mocap::firmware {
namespace {

// The checksum SHA256SUMS gives `name` ("" when it lists none): `sha256sum` lines,
// "<64 hex digits>  <name>" (or " *<name>", binary mode).
Result<std::string> listed_checksum(const std::string& list_path, const std::string& name) {
  std::ifstream in(list_path);
  if (!in) return Error{list_path + ": cannot read the models' checksum list"};
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() < 66 || line[64] != ' ') continue;
    std::string file = line.substr(65);
    if (!file.empty() && (file[0] == '*' || file[0] == ' ')) file.erase(0, 1);
    if (file == name) return line.substr(0, 64);
  }
  return std::string();
}

}  // namespace

std::string landmark_model_file(const std::string& model) {
  return "pose_landmark_" + model + ".tflite";
}

std::string sha256_hex(std::span<const std::uint8_t> bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1)
    return "";
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < length; ++i) {
    std::snprintf(two, sizeof two, "%02x", digest[i]);
    hex += two;
  }
  return hex;
}

Result<keypoints::Graph> load_model_file(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Error{path + ": cannot read the pose network (missing? set keypoints.models_dir)"};
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) return Error{path + ": read error"};
  if (bytes.empty()) return Error{path + ": the pose network file is empty"};
  auto expected = listed_checksum(dir + "/" + kChecksumFile, name);
  if (!expected) return Error{expected.error()};
  if (expected->empty()) return Error{path + ": not listed in " + dir + "/" + kChecksumFile};
  const std::string actual = sha256_hex(bytes);
  if (actual != *expected)
    return Error{path + ": checksum mismatch (SHA-256 " + actual + ", expected " + *expected +
                 "): the file is damaged or is not the shipped model; reinstall the package or run "
                 "scripts/fetch-models"};
  auto graph = keypoints::read_tflite(bytes);
  if (!graph) return Error{path + ": " + graph.error()};
  return std::move(*graph);
}

}  // namespace mocap::firmware

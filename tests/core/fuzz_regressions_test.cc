// Inputs that the fuzz targets (fuzz/) once found mishandled, kept in tests/fixtures/fuzz/<target>/
// (scripts/fuzz replays them too). Each test says what went wrong and checks the clear error.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "mocap/core/pose_prior.h"

namespace {

std::vector<std::uint8_t> read_fixture(const std::string& name) {
  std::ifstream in(std::string(MOCAP_FIXTURES_DIR) + "/fuzz/" + name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A prior with a valid checksum and a nonzero reserved header field parsed, and serialized back
// to different bytes (the reserved field was ignored, then written as 0).
TEST(FuzzRegressions, PosePriorWithNonzeroReservedFieldIsRefusedByName) {
  const auto bytes = read_fixture("pose_prior/reserved_field_nonzero.bin");
  ASSERT_EQ(bytes.size(), 368U);
  const auto prior = mocap::PosePrior::parse(bytes);
  ASSERT_FALSE(prior.ok());
  EXPECT_NE(prior.error().find("reserved field is 9"), std::string::npos) << prior.error();
}

}  // namespace

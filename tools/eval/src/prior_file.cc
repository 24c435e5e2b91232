// Reading and writing the learned pose prior's file.
#include "mocap/eval/prior_file.h"

#include <fstream>
#include <iterator>
#include <vector>

namespace mocap::eval {

Result<PosePrior> load_pose_prior(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the pose prior file"};
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  if (in.bad()) return Error{path + ": read error"};
  auto prior = PosePrior::parse(bytes);
  if (!prior) return Error{path + ": " + prior.error()};
  return prior;
}

Status save_pose_prior(const PosePrior& prior, const std::string& path) {
  const std::vector<std::uint8_t> bytes = prior.serialize();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Error{path + ": cannot create the file"};
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return Error{path + ": write error"};
  return Ok{};
}

}  // namespace mocap::eval

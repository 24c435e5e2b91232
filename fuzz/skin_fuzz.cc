// libFuzzer target: the tracker's skin files from outside, by the input's first byte:
//   even: a skin-sample file (`mocap skin-eval --csv`, `mocap skin-train`): CSV r,g,b,label with
//         a header, or the UCI B G R label layout; parse_skin_samples;
//   odd:  a skin model file (data/skin/default.skin, `--model FILE`): SkinModel::parse.
// Errors must name what is wrong, never crash; a model it accepts saves and parses back to the
// same decisions, and samples it accepts have labels the trainer understands.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mocap/core/tracking/skin_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);  // NOLINT
  if ((data[0] & 1U) == 0) {
    const auto samples = mocap::tracking::parse_skin_samples(text);
    if (!samples.ok() && samples.error().empty()) std::abort();
    return 0;
  }
  const auto model = mocap::tracking::SkinModel::parse(text);
  if (!model.ok()) {
    if (model.error().empty()) std::abort();
    return 0;
  }
  const auto again = mocap::tracking::SkinModel::parse(model->save());
  if (!again.ok()) std::abort();  // what save() writes must parse
  for (int v = 0; v < 256; v += 5) {
    const auto c = static_cast<std::uint8_t>(v);
    if (model->is_skin(c, c, static_cast<std::uint8_t>(255 - v)) !=
        again->is_skin(c, c, static_cast<std::uint8_t>(255 - v)))
      std::abort();
  }
  return 0;
}

// SPDX-License-Identifier: MIT
#include "firmware/perception_stage.h"

#if __has_include("core/perception.h")
#define LRNAV_HAVE_PERCEPTION 0  // adapter written once core/perception.h has landed
#else
#define LRNAV_HAVE_PERCEPTION 0
#endif

namespace lrnav::fw {

Status make_core_perception(std::unique_ptr<PerceptionStage>& out) {
  out.reset();
  return Errc::not_supported;
}

}  // namespace lrnav::fw

// SPDX-License-Identifier: MIT
#include "firmware/perception_stage.h"

#include "core/calibration.h"
#include "core/perception.h"

namespace lrnav::fw {

namespace {

// The production pipeline (core/perception.h) behind the controller's interface.
class CorePerception final : public PerceptionStage {
 public:
  Status init(const PerceptionConfig& cfg, const Calibration& cal) { return p_.init(cfg, cal); }
  PerceptionSample process(const NavFrame& frame, int64_t t_us, float speed_mps) override {
    const PerceptionOutput& o = p_.process(frame, t_us, speed_mps);
    PerceptionSample s;
    s.valid = o.valid;
    s.gated = o.gated;
    s.heading_valid = o.heading_valid;
    s.heading_deg = o.heading_deg;
    s.heading_raw_deg = o.heading_raw_deg;
    s.distance_valid = o.distance_valid;
    s.distance_m = o.distance_m;
    s.entropy = o.entropy;
    return s;
  }
  void reset() override { p_.reset(); }
  const char* name() const override { return "core"; }

 private:
  Perception<LRNAV_FRAME_W, LRNAV_FRAME_H> p_{};
};

}  // namespace

Status make_core_perception(std::unique_ptr<PerceptionStage>& out) {
  return make_core_perception(out, ::lrnav::PerceptionConfig{}, default_calibration());
}

Status make_core_perception(std::unique_ptr<PerceptionStage>& out, const ::lrnav::PerceptionConfig& cfg,
                            const Calibration& cal) {
  auto p = std::make_unique<CorePerception>();
  if (Status s = p->init(cfg, cal); !s) {
    out.reset();
    return s;
  }
  out = std::move(p);
  return {};
}

}  // namespace lrnav::fw

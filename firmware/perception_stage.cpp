// SPDX-License-Identifier: MIT
#include "firmware/perception_stage.h"

#include "core/calibration.h"
#include "core/corridor_geometry.h"
#include "core/floor_homography.h"
#include "core/perception.h"
#include "firmware/explorer_input.h"
#include "firmware/geometry_stage.h"

namespace lrnav::fw {

namespace {

// The production pipeline (core/perception.h) behind the controller's interface, with the
// three-line geometry (core/corridor_geometry.h) of the same frame for the lateral cue. The
// floor homography is the level camera of the configuration's field of view at the Pioneer's
// camera height (GeometryOptions).
class CorePerception final : public PerceptionStage {
 public:
  Status init(const PerceptionConfig& cfg, const Calibration& cal) {
    if (Status s = p_.init(cfg, cal); !s) return s;
    const GeometryOptions g{};
    has_floor_ = floor_homography_from_camera(g.camera_height_m, g.pitch_deg, cfg.hfov_deg, 32, 24, floor_).ok();
    params_ = g.params;
    return {};
  }
  PerceptionSample process(const NavFrame& frame, int64_t t_us, float speed_mps) override {
    const PerceptionOutput& o = p_.process(frame, t_us, speed_mps);
    CorridorGeometry geo{};
    if (has_floor_ && o.valid && !o.gated) geo = compute_geometry(frame, o, floor_, params_);
    return make_perception_sample(o, geo);
  }
  void reset() override { p_.reset(); }
  void reset_heading() override { p_.reset_heading(); }
  const char* name() const override { return "core"; }

 private:
  Perception<LRNAV_FRAME_W, LRNAV_FRAME_H> p_{};
  FloorHomography floor_{};
  GeometryParams params_{};
  bool has_floor_ = false;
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

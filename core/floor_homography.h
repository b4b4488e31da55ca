// SPDX-License-Identifier: MIT
// The homography between the image and the floor (dissertation section 7.2.2, Figure 7.3).
// Image points are in 32-pixel frame coordinates (pixel i's centre at i, as every column in
// lrnav); floor points (X, Z) are metres in the robot's frame: X to the right, Z forward,
// origin under the camera. [X, Z, 1]^T ~ H [u, v, 1]^T.
//  - From the camera: height h above the floor, pitch p (positive looking down), horizontal
//    field of view over W pixels (f = (W/2) / tan(hfov/2), centre ((W-1)/2, (H-1)/2)). A pixel's
//    ray d = R_x(p) ((u - cx)/f, (v - cy)/f, 1) meets the floor y = h at X = h d_x / d_y,
//    Z = h d_z / d_y, so
//        H = [ h/f   0            -h cx/f                  ]
//            [ 0    -h sin p / f   h (cos p + cy sin p / f) ]
//            [ 0     cos p / f     sin p - cy cos p / f     ]
//  - From four image points of a floor square (or any four floor points, no three collinear)
//    with their floor coordinates: the direct linear transform with H(2,2) = 1 (8x8 solve).
// Points at or above the horizon (third homogeneous coordinate <= 0) have no floor point.
#pragma once

#include <array>

#include <Eigen/Core>

#include "core/status.h"

namespace lrnav {

struct FloorHomography {
  Eigen::Matrix3f h = Eigen::Matrix3f::Zero();  // image -> floor
  bool valid = false;
};

struct ImagePoint {
  float u = 0, v = 0;
};
struct FloorPoint {
  float x = 0, z = 0;
};

// invalid_argument when height is not in (0, 10] m, |pitch| >= 80 deg, hfov not in (10, 170)
// deg or the frame size is not positive.
Status floor_homography_from_camera(float height_m, float pitch_deg, float hfov_deg, int width_px,
                                    int height_px, FloorHomography& out);

// invalid_argument when a value is not finite or the points are degenerate (three collinear).
Status floor_homography_from_points(const std::array<ImagePoint, 4>& image, const std::array<FloorPoint, 4>& floor,
                                    FloorHomography& out);

// The floor point seen at image point p; false at or above the horizon or when h is invalid.
bool image_to_floor(const FloorHomography& h, ImagePoint p, FloorPoint& out);

}  // namespace lrnav

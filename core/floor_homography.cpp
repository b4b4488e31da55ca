// SPDX-License-Identifier: MIT
#include "core/floor_homography.h"

#include <cmath>

#include <Eigen/LU>

namespace lrnav {

Status floor_homography_from_camera(float height_m, float pitch_deg, float hfov_deg, int width_px, int height_px,
                                    FloorHomography& out) {
  out = FloorHomography{};
  if (!std::isfinite(height_m) || !std::isfinite(pitch_deg) || !std::isfinite(hfov_deg) || height_m <= 0.0f ||
      height_m > 10.0f || std::fabs(pitch_deg) >= 80.0f || hfov_deg <= 10.0f || hfov_deg >= 170.0f ||
      width_px <= 0 || height_px <= 0) {
    return Errc::invalid_argument;
  }
  constexpr float kDeg = 3.14159265358979f / 180.0f;
  const float f = 0.5f * static_cast<float>(width_px) / std::tan(0.5f * hfov_deg * kDeg);
  const float cx = 0.5f * static_cast<float>(width_px - 1);
  const float cy = 0.5f * static_cast<float>(height_px - 1);
  const float s = std::sin(pitch_deg * kDeg), c = std::cos(pitch_deg * kDeg);
  const float h = height_m;
  out.h << h / f, 0.0f, -h * cx / f,            //
      0.0f, -h * s / f, h * (c + cy * s / f),   //
      0.0f, c / f, s - cy * c / f;
  out.valid = true;
  return {};
}

Status floor_homography_from_points(const std::array<ImagePoint, 4>& image, const std::array<FloorPoint, 4>& floor,
                                    FloorHomography& out) {
  out = FloorHomography{};
  for (int i = 0; i < 4; ++i) {
    const ImagePoint& p = image[static_cast<size_t>(i)];
    const FloorPoint& q = floor[static_cast<size_t>(i)];
    if (!std::isfinite(p.u) || !std::isfinite(p.v) || !std::isfinite(q.x) || !std::isfinite(q.z)) {
      return Errc::invalid_argument;
    }
  }
  // Three collinear points on either side make the transform degenerate.
  auto collinear = [](float ax, float ay, float bx, float by, float cx, float cy, float scale) {
    const float cross = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    return std::fabs(cross) <= 1e-6f * scale * scale;
  };
  for (int skip = 0; skip < 4; ++skip) {
    int k[3], n = 0;
    for (int i = 0; i < 4; ++i) {
      if (i != skip) k[n++] = i;
    }
    const auto& a = image[static_cast<size_t>(k[0])];
    const auto& b = image[static_cast<size_t>(k[1])];
    const auto& c = image[static_cast<size_t>(k[2])];
    const auto& fa = floor[static_cast<size_t>(k[0])];
    const auto& fb = floor[static_cast<size_t>(k[1])];
    const auto& fc = floor[static_cast<size_t>(k[2])];
    const float si = std::fabs(b.u - a.u) + std::fabs(b.v - a.v) + std::fabs(c.u - a.u) + std::fabs(c.v - a.v) + 1e-6f;
    const float sf = std::fabs(fb.x - fa.x) + std::fabs(fb.z - fa.z) + std::fabs(fc.x - fa.x) + std::fabs(fc.z - fa.z) + 1e-6f;
    if (collinear(a.u, a.v, b.u, b.v, c.u, c.v, si) || collinear(fa.x, fa.z, fb.x, fb.z, fc.x, fc.z, sf)) {
      return Errc::invalid_argument;
    }
  }
  // X (h31 u + h32 v + 1) = h11 u + h12 v + h13, likewise Z; unknowns h11..h32.
  Eigen::Matrix<double, 8, 8> a = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> rhs;
  for (int i = 0; i < 4; ++i) {
    const double u = image[static_cast<size_t>(i)].u, v = image[static_cast<size_t>(i)].v;
    const double x = floor[static_cast<size_t>(i)].x, z = floor[static_cast<size_t>(i)].z;
    a.row(2 * i) << u, v, 1, 0, 0, 0, -x * u, -x * v;
    a.row(2 * i + 1) << 0, 0, 0, u, v, 1, -z * u, -z * v;
    rhs(2 * i) = x;
    rhs(2 * i + 1) = z;
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(a);
  if (lu.rank() < 8) return Errc::invalid_argument;
  const Eigen::Matrix<double, 8, 1> sol = lu.solve(rhs);
  if (!sol.allFinite()) return Errc::invalid_argument;
  out.h << static_cast<float>(sol(0)), static_cast<float>(sol(1)), static_cast<float>(sol(2)),
      static_cast<float>(sol(3)), static_cast<float>(sol(4)), static_cast<float>(sol(5)),
      static_cast<float>(sol(6)), static_cast<float>(sol(7)), 1.0f;
  // H is defined up to scale: choose the sign that puts the calibration points (which are on
  // the visible floor) at a positive third coordinate, as floor_homography_from_camera does.
  const float w0 = out.h.row(2).dot(Eigen::Vector3f(image[0].u, image[0].v, 1.0f));
  if (w0 < 0.0f) out.h = -out.h;
  out.valid = true;
  return {};
}

bool image_to_floor(const FloorHomography& h, ImagePoint p, FloorPoint& out) {
  if (!h.valid) return false;
  const Eigen::Vector3f q = h.h * Eigen::Vector3f(p.u, p.v, 1.0f);
  if (!(q.z() > 1e-6f) || !q.allFinite()) return false;
  out.x = q.x() / q.z();
  out.z = q.y() / q.z();
  return true;
}

}  // namespace lrnav

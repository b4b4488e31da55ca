// SPDX-License-Identifier: MIT
#include "firmware/report/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lrnav::report {
namespace {
constexpr double kPi = 3.14159265358979323846;
bool both(double a, double b) { return std::isfinite(a) && std::isfinite(b); }
}  // namespace

double heading_from_column(double col, double hfov_deg, int width) {
  const double f = (width / 2.0) / std::tan(hfov_deg * kPi / 360.0);
  return std::atan(((width - 1) / 2.0 - col) / f) * 180.0 / kPi;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (v[j] - v[i]) * (pos - static_cast<double>(i));
}

HeadingStats heading_stats(const std::vector<double>& est, const std::vector<double>& truth) {
  HeadingStats s;
  std::vector<double> err;
  size_t ok = 0;
  for (size_t i = 0; i < std::min(est.size(), truth.size()); ++i) {
    if (!both(est[i], truth[i])) continue;
    err.push_back(std::fabs(est[i] - truth[i]));
    if (std::fabs(truth[i]) >= 5.0) {
      ++s.sign_n;
      if ((est[i] > 0) == (truth[i] > 0) && est[i] != 0) ++ok;
    }
  }
  s.n = err.size();
  if (s.n == 0) return s;
  double sum = 0;
  for (double e : err) sum += e;
  s.mean_abs = sum / static_cast<double>(s.n);
  s.p95_abs = percentile(err, 0.95);
  s.sign_ok = s.sign_n ? static_cast<double>(ok) / static_cast<double>(s.sign_n) : 0.0;
  return s;
}

RelStats distance_stats(const std::vector<double>& est, const std::vector<double>& truth, double lo, double hi) {
  std::vector<double> rel;
  for (size_t i = 0; i < std::min(est.size(), truth.size()); ++i)
    if (both(est[i], truth[i]) && truth[i] >= lo && truth[i] <= hi) rel.push_back(std::fabs(est[i] - truth[i]) / truth[i]);
  return {rel.size(), rel.empty() ? 0.0 : percentile(rel, 0.5)};
}

RelStats abs_stats(const std::vector<double>& est, const std::vector<double>& truth) {
  std::vector<double> e;
  for (size_t i = 0; i < std::min(est.size(), truth.size()); ++i)
    if (both(est[i], truth[i])) e.push_back(std::fabs(est[i] - truth[i]));
  return {e.size(), e.empty() ? 0.0 : percentile(e, 0.5)};
}

RelStats rel_stats(const std::vector<double>& est, const std::vector<double>& truth) {
  std::vector<double> e;
  for (size_t i = 0; i < std::min(est.size(), truth.size()); ++i)
    if (both(est[i], truth[i]) && std::fabs(truth[i]) > 1e-9) e.push_back(std::fabs(est[i] - truth[i]) / std::fabs(truth[i]));
  return {e.size(), e.empty() ? 0.0 : percentile(e, 0.5)};
}

}  // namespace lrnav::report

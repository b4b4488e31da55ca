// SPDX-License-Identifier: MIT
// The `lrnav eval` figures the report tabulates when truth is present: mean and 95th
// percentile absolute heading error, heading-sign correctness on frames with |yaw| >= 5
// degrees, distance-to-end median relative error where the true distance is in
// [1.5 m, 10 m], and the median absolute error of lateral position and relative error of
// corridor width (the three-line model of issue 3).
#pragma once

#include <cstddef>
#include <vector>

namespace lrnav::report {

// The heading (degrees, positive = robot turned right of the corridor axis, so the
// vanishing point is left of centre) a measure's column implies under the pinhole model:
// atan((c_centre - col) / f), f = (W/2) / tan(hfov/2), c_centre = (W-1)/2.
double heading_from_column(double col, double hfov_deg, int width = 32);

// p in [0, 1], linear interpolation between order statistics; NaN for an empty set.
double percentile(std::vector<double> v, double p);

struct HeadingStats {
  size_t n = 0;           // frames with both estimate and truth
  double mean_abs = 0, p95_abs = 0;
  size_t sign_n = 0;      // of those, frames with |truth| >= 5 degrees
  double sign_ok = 0;     // fraction with the estimate's sign equal to the truth's
};
HeadingStats heading_stats(const std::vector<double>& est, const std::vector<double>& truth);

struct RelStats {
  size_t n = 0;
  double median = 0;  // median of |est - truth| / truth (relative) or |est - truth| (absolute)
};
RelStats distance_stats(const std::vector<double>& est, const std::vector<double>& truth, double lo = 1.5,
                        double hi = 10.0);
RelStats abs_stats(const std::vector<double>& est, const std::vector<double>& truth);
RelStats rel_stats(const std::vector<double>& est, const std::vector<double>& truth);

}  // namespace lrnav::report

// SPDX-License-Identifier: MIT
// Kalman filter of chapter 5 / appendix B: convergence, dropped and non-finite
// measurements, gated prediction, agreement with a batch double-precision update, and a
// covariance that stays finite and positive over 1e5 steps.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "core/kalman_filter.h"

namespace lrnav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Models with non-trivial gains: raw = (state - offset) / gain.
KalmanParams test_params() {
  KalmanParams p = table_5_1_params();
  for (size_t i = 0; i < p.model.size(); ++i) {
    p.model[i].gain = (i % 2 == 0) ? -1.7f : 0.6f;
    p.model[i].offset = static_cast<float>(i) - 3.0f;
    p.model[i].variance = i < kHeadingMeasures ? 9.0f : 0.5f;
  }
  return p;
}

float raw_of(const LinearModel& m, float state) { return (state - m.offset) / m.gain; }

void expect_well_formed(const KalmanFilter& kf) {
  ASSERT_TRUE(kf.state().allFinite());
  ASSERT_TRUE(kf.covariance().allFinite());
  const KalmanFilter::Mat4& P = kf.covariance();
  ASSERT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-3f * (1.0f + P.cwiseAbs().maxCoeff()));
  for (int i = 0; i < 4; ++i) ASSERT_GT(P(i, i), 0.0f);
}

TEST(KalmanFilter, DefaultsAreTable51) {
  const KalmanParams p = table_5_1_params();
  EXPECT_FLOAT_EQ(p.model[index_of(MeasureId::col_lights)].variance, 15.0f);
  EXPECT_FLOAT_EQ(p.model[index_of(MeasureId::col_entropy)].variance, 31.0f);
  EXPECT_FLOAT_EQ(p.model[index_of(MeasureId::col_symmetry)].variance, 31.0f);
  EXPECT_FLOAT_EQ(p.model[index_of(MeasureId::col_vp)].variance, 30.0f);
  EXPECT_FLOAT_EQ(p.model[index_of(MeasureId::col_phase)].variance, 57.0f);
  EXPECT_FLOAT_EQ(p.model[index_of(MeasureId::dist_ttc)].variance, 0.24f);
  EXPECT_FLOAT_EQ(p.model[index_of(MeasureId::dist_jeffrey)].variance, 8350.0f);
  EXPECT_FLOAT_EQ(p.sigma_u_theta, 0.03f);
  KalmanFilter kf;
  EXPECT_FLOAT_EQ(kf.heading_deg(), 0.0f);  // eq. 5.13
  EXPECT_FLOAT_EQ(kf.distance_m(), 15.0f);
  EXPECT_FLOAT_EQ(kf.state()(KalmanFilter::kDistDot), -0.4f);
  EXPECT_TRUE(validate(p).ok());
}

TEST(KalmanFilter, ConvergesOnConstantVelocityData) {
  KalmanParams p = test_params();
  p.sigma_u_theta = 0.5f;
  KalmanFilter kf(p);
  std::mt19937 rng(1);
  const float dt = 0.25f;
  const float theta_rate = 1.2f, speed = 0.4f;  // deg/s, m/s
  float theta = -6.0f, d = 25.0f;
  for (int k = 0; k < 240; ++k) {
    if (k > 0) {
      theta += theta_rate * dt;
      d -= speed * dt;
    }
    Observations z{};
    for (size_t i = 0; i < z.size(); ++i) {
      std::normal_distribution<float> noise(0.0f, std::sqrt(p.model[i].variance));
      const float truth = i < kHeadingMeasures ? theta : d;
      z[i] = Observation{raw_of(p.model[i], truth + noise(rng)), 1.0f, true};
    }
    kf.step(k ? dt : 0.0f, z, false);
    expect_well_formed(kf);
  }
  EXPECT_NEAR(kf.heading_deg(), theta, 1.0f);
  EXPECT_NEAR(kf.state()(KalmanFilter::kThetaDot), theta_rate, 0.3f);
  EXPECT_NEAR(kf.distance_m(), d, 0.3f);
  EXPECT_NEAR(kf.state()(KalmanFilter::kDistDot), -speed, 0.05f);
  EXPECT_LT(kf.heading_sd_deg(), 1.5f);
}

TEST(KalmanFilter, InvalidMeasurementsAreIgnored) {
  KalmanFilter kf(test_params());
  const KalmanFilter::Vec4 x0 = kf.state();
  const KalmanFilter::Mat4 p0 = kf.covariance();
  Observations z{};
  for (auto& o : z) o = Observation{1e6f, 1.0f, false};  // wild values, but flagged invalid
  EXPECT_EQ(kf.update(z), 0);
  EXPECT_EQ(kf.state(), x0);
  EXPECT_EQ(kf.covariance(), p0);
  // zero or negative weight drops a measurement too
  for (auto& o : z) o = Observation{1e6f, 0.0f, true};
  EXPECT_EQ(kf.update(z), 0);
  z[0].weight = -1.0f;
  EXPECT_EQ(kf.update(z), 0);
  EXPECT_EQ(kf.state(), x0);
}

TEST(KalmanFilter, NonFiniteInputIsRejected) {
  KalmanFilter kf(test_params());
  const KalmanFilter::Vec4 x0 = kf.state();
  Observations z{};
  z[0] = Observation{kNaN, 1.0f, true};
  z[1] = Observation{kInf, 1.0f, true};
  z[5] = Observation{-kInf, 1.0f, true};
  z[6] = Observation{1.0f, kNaN, true};
  z[7] = Observation{3.0e38f, 1.0f, true};  // finite, but no distance is 1e38 m
  z[2] = Observation{1e6f, 1.0f, true};     // nor a heading 1e6 degrees
  EXPECT_EQ(kf.update(z), 0);
  EXPECT_EQ(kf.state(), x0);
  kf.predict(kNaN);
  kf.predict(-1.0f);
  kf.predict(kInf);
  EXPECT_EQ(kf.state(), x0);
  expect_well_formed(kf);
  EXPECT_EQ(kf.nonfinite_resets(), 0u);
}

TEST(KalmanFilter, GatedFramesOnlyPredict) {
  KalmanFilter kf(test_params());
  Observations z{};
  for (size_t i = 0; i < z.size(); ++i) z[i] = Observation{raw_of(kf.params().model[i], 100.0f), 1.0f, true};
  const KalmanFilter::Vec4 x0 = kf.state();
  const float p_dd = kf.covariance()(KalmanFilter::kDist, KalmanFilter::kDist);
  EXPECT_EQ(kf.step(0.5f, z, /*gated=*/true), 0);
  EXPECT_FLOAT_EQ(kf.distance_m(), x0(KalmanFilter::kDist) + 0.5f * x0(KalmanFilter::kDistDot));
  EXPECT_FLOAT_EQ(kf.heading_deg(), x0(KalmanFilter::kTheta) + 0.5f * x0(KalmanFilter::kThetaDot));
  EXPECT_GT(kf.covariance()(KalmanFilter::kDist, KalmanFilter::kDist), p_dd);  // uncertainty grows
  EXPECT_EQ(kf.step(0.5f, z, /*gated=*/false), kMeasures);                // processed frame updates
  EXPECT_GT(kf.distance_m(), x0(KalmanFilter::kDist));
}

TEST(KalmanFilter, SequentialUpdateEqualsBatchUpdateInDouble) {
  // Eqs. B.14-B.16 with the full 8x4 observation matrix on the raw scale, in double.
  KalmanParams p = test_params();
  KalmanFilter kf(p);
  kf.predict(0.25f);
  using Mat4d = Eigen::Matrix<double, 4, 4>;
  using Vec4d = Eigen::Matrix<double, 4, 1>;
  const Mat4d P = kf.covariance().cast<double>();
  const Vec4d x = kf.state().cast<double>();
  Eigen::Matrix<double, 8, 4> M = Eigen::Matrix<double, 8, 4>::Zero();
  Eigen::Matrix<double, 8, 8> R = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> y, c;
  Observations z{};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  for (int i = 0; i < 8; ++i) {
    const LinearModel& m = p.model[static_cast<size_t>(i)];
    // distances stay positive: the filter clamps d at 0, a deliberate non-linearity
    const float v = i < kHeadingMeasures ? u(rng) : raw_of(m, 6.0f + u(rng));
    z[static_cast<size_t>(i)] = Observation{v, 1.0f, true};
    // raw v = (state - offset) / gain  <=>  v = M x + c with M = 1/gain, c = -offset/gain
    M(i, i < kHeadingMeasures ? 0 : 2) = 1.0 / m.gain;
    c(i) = -static_cast<double>(m.offset) / m.gain;
    R(i, i) = static_cast<double>(m.variance) / (static_cast<double>(m.gain) * m.gain);
    y(i) = z[static_cast<size_t>(i)].value;
  }
  const Eigen::Matrix<double, 8, 8> S = M * P * M.transpose() + R;
  const Eigen::Matrix<double, 4, 8> K = P * M.transpose() * S.inverse();
  const Vec4d x1 = x + K * (y - M * x - c);
  const Mat4d P1 = (Mat4d::Identity() - K * M) * P;
  EXPECT_EQ(kf.update(z), kMeasures);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(kf.state()(i), x1(i), 1e-4 * (1.0 + std::fabs(x1(i)))) << i;
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(kf.covariance()(i, j), P1(i, j), 1e-4 * (1.0 + std::fabs(P1(i, j))));
  }
  // and the observation matrix the filter reports is that M
  const KalmanFilter::ObsMatrix m = kf.observation_matrix();
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(m(i, j), M(i, j), 1e-6);
}

TEST(KalmanFilter, CovarianceStaysFiniteOver1e5Steps) {
  KalmanParams p = test_params();
  p.rel_sd[index_of(MeasureId::dist_ttc)] = 0.4f;
  p.gate_sigma = 3.0f;
  KalmanFilter kf(p);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int k = 0; k < 100000; ++k) {
    Observations z{};
    for (size_t i = 0; i < z.size(); ++i) {
      const float r = u(rng);
      // mostly sensible, sometimes wild, sometimes invalid
      const float v = r < 0.05f ? 1e7f * n(rng) : 20.0f * n(rng);
      z[i] = Observation{v, u(rng), r > 0.2f};
    }
    const float dt = u(rng) < 0.01f ? 100.0f : 0.25f * u(rng);
    kf.step(dt, z, u(rng) < 0.5f);
    if (k % 1000 == 0 || k == 99999) {
      expect_well_formed(kf);
      ASSERT_LE(kf.covariance().maxCoeff(), p.max_variance * 1.0001f);
    }
  }
  expect_well_formed(kf);
}

TEST(KalmanFilter, LongPredictionWithoutMeasurementsStaysBounded) {
  KalmanFilter kf(test_params());
  for (int k = 0; k < 100000; ++k) kf.predict(0.25f);
  expect_well_formed(kf);
  EXPECT_GE(kf.distance_m(), 0.0f);  // clamped at the end wall
  EXPECT_LE(kf.covariance().maxCoeff(), kf.params().max_variance * 1.0001f);
}

TEST(KalmanFilter, InnovationGateRejectsOutliersButRecovers) {
  KalmanParams p = test_params();
  p.gate_sigma = 3.0f;
  p.max_rejections = 4;
  p.sd_d0 = 0.5f;
  KalmanFilter kf(p);
  const size_t ttc = index_of(MeasureId::dist_ttc);
  Observations z{};
  z[ttc] = Observation{raw_of(p.model[ttc], 40.0f), 1.0f, true};  // 25 m from the prediction
  for (int i = 0; i < 4; ++i) EXPECT_EQ(kf.update(z), 0);
  EXPECT_EQ(kf.gate_rejections(), 4u);
  EXPECT_FLOAT_EQ(kf.distance_m(), 15.0f);
  EXPECT_EQ(kf.update(z), 1);  // after max_rejections the measure is heard again
  EXPECT_GT(kf.distance_m(), 15.0f);
}

TEST(KalmanFilter, ConfigureRejectsBadParametersAndKeepsTheOldOnes) {
  KalmanFilter kf;
  KalmanParams bad = table_5_1_params();
  bad.model[2].variance = 0.0f;
  EXPECT_EQ(kf.configure(bad).code, Errc::invalid_argument);
  EXPECT_NE(kalman_params_problem(bad), nullptr);
  bad = table_5_1_params();
  bad.model[6].gain = 0.0f;
  EXPECT_FALSE(validate(bad).ok());
  bad = table_5_1_params();
  bad.sigma_u_d = kNaN;
  EXPECT_FALSE(validate(bad).ok());
  bad = table_5_1_params();
  bad.rel_sd[5] = -1.0f;
  EXPECT_FALSE(validate(bad).ok());
  bad = table_5_1_params();
  bad.min_variance = 10.0f;
  bad.max_variance = 1.0f;
  EXPECT_FALSE(validate(bad).ok());
  EXPECT_FLOAT_EQ(kf.params().model[2].variance, 57.0f);  // col_phase, unchanged
  KalmanFilter fallback(bad);  // an invalid set at construction falls back to Table 5.1
  EXPECT_TRUE(validate(fallback.params()).ok());
}

TEST(KalmanFilter, ResetDistanceKeepsHeading) {
  KalmanParams p = test_params();
  KalmanFilter kf(p);
  Observations z{};
  for (size_t i = 0; i < z.size(); ++i) z[i] = Observation{raw_of(p.model[i], i < 5 ? 8.0f : 3.0f), 1.0f, true};
  for (int k = 0; k < 20; ++k) kf.step(0.25f, z, false);
  const float theta = kf.heading_deg();
  kf.reset_distance();
  EXPECT_FLOAT_EQ(kf.heading_deg(), theta);
  EXPECT_FLOAT_EQ(kf.distance_m(), p.d0_m);
  EXPECT_FLOAT_EQ(kf.distance_sd_m(), p.sd_d0);
  EXPECT_FLOAT_EQ(kf.covariance()(KalmanFilter::kTheta, KalmanFilter::kDist), 0.0f);
  kf.reset();
  EXPECT_FLOAT_EQ(kf.heading_deg(), p.theta0_deg);
}

TEST(KalmanFilter, ObservedSpeedPinsTheClosingRate) {
  KalmanParams p = test_params();
  p.d_dot0 = 0.0f;
  p.sd_d_dot0 = 1.0f;
  KalmanFilter kf(p);
  for (int k = 0; k < 20; ++k) {
    kf.predict(0.25f);
    EXPECT_TRUE(kf.observe_speed(0.4f));
  }
  EXPECT_NEAR(kf.state()(KalmanFilter::kDistDot), -0.4f, 0.01f);
  EXPECT_LE(std::sqrt(kf.covariance()(KalmanFilter::kDistDot, KalmanFilter::kDistDot)), p.speed_sd);
  const KalmanFilter::Vec4 x = kf.state();
  EXPECT_FALSE(kf.observe_speed(kNaN));
  EXPECT_FALSE(kf.observe_speed(-0.1f));
  EXPECT_FALSE(kf.observe_speed(kInf));
  EXPECT_EQ(kf.state(), x);
}

TEST(KalmanFilter, HuberWeightingBoundsButNeverIgnoresAnOutlier) {
  KalmanParams plain = test_params();
  plain.sd_d0 = 1.0f;
  KalmanParams robust = plain;
  robust.huber_k = 2.0f;
  KalmanFilter a(plain), b(robust);
  const size_t ttc = index_of(MeasureId::dist_ttc);
  Observations z{};
  z[ttc] = Observation{raw_of(plain.model[ttc], 35.0f), 1.0f, true};  // 20 m beyond the prediction
  a.update(z);
  b.update(z);
  const float moved_plain = a.distance_m() - 15.0f;
  const float moved_robust = b.distance_m() - 15.0f;
  EXPECT_GT(moved_plain, 10.0f);
  EXPECT_GT(moved_robust, 0.0f);
  EXPECT_LT(moved_robust, 0.3f * moved_plain);
  // an inlier is treated alike
  KalmanFilter c(plain), e(robust);
  z[ttc] = Observation{raw_of(plain.model[ttc], 15.5f), 1.0f, true};
  c.update(z);
  e.update(z);
  EXPECT_FLOAT_EQ(c.distance_m(), e.distance_m());
}

TEST(KalmanFilter, RelativeNoiseWeighsFarReadingsLess) {
  KalmanParams p = test_params();
  KalmanParams rel = p;
  rel.rel_sd[index_of(MeasureId::dist_ttc)] = 0.3f;
  const size_t ttc = index_of(MeasureId::dist_ttc);
  Observations z{};
  z[ttc] = Observation{raw_of(p.model[ttc], 18.0f), 1.0f, true};
  KalmanFilter a(p), b(rel);
  a.update(z);
  b.update(z);
  // R = 0.5 + (0.3 * max(15, 18))^2 = 29.7 instead of 0.5: a smaller step towards 18 m
  EXPECT_GT(a.distance_m() - 15.0f, b.distance_m() - 15.0f);
  EXPECT_GT(b.distance_m(), 15.0f);
  const float p0 = 100.0f;  // sd_d0^2
  EXPECT_NEAR(b.distance_m(), 15.0f + 3.0f * p0 / (p0 + 29.66f), 0.05f);
}

TEST(KalmanFilter, RandomWalkNoiseGrowsTheDistanceVariance) {
  KalmanParams p = test_params();
  p.sigma_w_d = 0.2f;
  p.sigma_w_theta = 1.0f;
  KalmanFilter kf(p);
  const KalmanFilter::Mat4 before = kf.covariance();
  kf.predict(0.5f);
  const KalmanFilter::Mat4& after = kf.covariance();
  // Phi P Phi^T adds T^2 P_dotdot to the position variance; the random walk adds sw^2 T.
  EXPECT_NEAR(after(KalmanFilter::kDist, KalmanFilter::kDist),
              before(KalmanFilter::kDist, KalmanFilter::kDist) + 0.25f * before(KalmanFilter::kDistDot, KalmanFilter::kDistDot) +
                  0.04f * 0.5f,
              1e-4f);
  EXPECT_NEAR(after(KalmanFilter::kTheta, KalmanFilter::kTheta),
              before(KalmanFilter::kTheta, KalmanFilter::kTheta) +
                  0.25f * before(KalmanFilter::kThetaDot, KalmanFilter::kThetaDot) + 1.0f * 0.5f,
              1e-3f);
}


// The end wall's expansion e = b / d observed directly (update_expansion): unbiased where
// inverting noisy readings is not, whichever side the filter starts from.
TEST(KalmanFilter, ExpansionUpdateConvergesWithoutNearBias) {
  for (const float d0 : {30.0f, 3.0f}) {
    KalmanParams p = test_params();
    p.d0_m = d0;
    p.sd_d0 = 10.0f;
    p.huber_k = 2.0f;
    p.rel_sd[index_of(MeasureId::dist_ttc)] = 0.0f;
    KalmanFilter kf(p);
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.0f, 0.01f);
    const float b = 0.3f;
    float d = 9.0f;
    for (int k = 0; k < 300; ++k) {
      kf.predict(1.0f / 15.0f);
      kf.observe_speed(0.0f);  // standing: the true distance stays 9 m
      const float e = b / d + noise(rng);
      ASSERT_TRUE(kf.update_expansion(e, b, 0.01f));
    }
    EXPECT_NEAR(kf.distance_m(), d, 0.1f * d) << "start " << d0;
    EXPECT_LT(kf.distance_sd_m(), 1.0f);
  }
}

TEST(KalmanFilter, ExpansionUpdateRejectsBadInput) {
  KalmanFilter kf(test_params());
  const KalmanFilter::Vec4 x = kf.state();
  EXPECT_FALSE(kf.update_expansion(kNaN, 0.3f, 0.01f));
  EXPECT_FALSE(kf.update_expansion(0.03f, 0.0f, 0.01f));    // no baseline
  EXPECT_FALSE(kf.update_expansion(0.03f, 0.3f, 0.0f));     // no noise
  EXPECT_FALSE(kf.update_expansion(0.03f, 0.3f, 0.01f, 0.5f));  // inflation below 1
  EXPECT_FALSE(kf.update_expansion(5.0f, 0.3f, 0.01f));     // beyond the fit's range
  EXPECT_FALSE(kf.update_expansion(0.03f, kInf, 0.01f));
  EXPECT_EQ(kf.state(), x);
  // A contraction is a valid reading: the wall is far.
  EXPECT_TRUE(kf.update_expansion(-0.01f, 0.3f, 0.01f));
  EXPECT_GT(kf.distance_m(), x(KalmanFilter::kDist));
}


TEST(KalmanFilter, ResetHeadingKeepsDistance) {
  KalmanFilter kf(test_params());
  for (int k = 0; k < 10; ++k) {
    kf.predict(0.1f);
    ASSERT_TRUE(kf.update_expansion(0.05f, 0.3f, 0.005f));
  }
  const float d = kf.distance_m(), sd = kf.distance_sd_m();
  kf.reset_heading();
  EXPECT_EQ(kf.distance_m(), d);
  EXPECT_EQ(kf.distance_sd_m(), sd);
  EXPECT_EQ(kf.heading_deg(), test_params().theta0_deg);
  EXPECT_NEAR(kf.heading_sd_deg(), test_params().sd_theta0, 1e-4f);
}

}  // namespace
}  // namespace lrnav

namespace lrnav {
namespace {

// The gated frame's step: predict + observe_speed with one condition() gives what the two
// calls give (nothing to clamp here), ignores bad input like them, and still resets on a
// non-finite state.
TEST(KalmanFilter, PredictObserveSpeedEqualsPredictThenObserveSpeed) {
  const KalmanParams p = test_params();
  KalmanFilter a(p), b(p);
  std::mt19937 rng(17);
  // At most 60 * 0.25 s * 0.5 m/s = 7.5 m of the 15 m: the distance stays clear of its clamp at 0.
  std::uniform_real_distribution<float> sp(0.0f, 0.5f), dt(0.0f, 0.25f);
  for (int k = 0; k < 60; ++k) {
    const float t = dt(rng), v = sp(rng);
    a.predict(t);
    const bool oa = a.observe_speed(v);
    const bool ob = b.predict_observe_speed(t, v);
    ASSERT_EQ(oa, ob) << k;
    for (int i = 0; i < 4; ++i) {
      ASSERT_NEAR(a.state()(i), b.state()(i), 1e-5f * (1.0f + std::fabs(a.state()(i)))) << k;
      for (int j = 0; j < 4; ++j)
        ASSERT_NEAR(a.covariance()(i, j), b.covariance()(i, j), 1e-5f * (1.0f + std::fabs(a.covariance()(i, j)))) << k;
    }
  }
  // Bad speed: the prediction alone, as predict() + a rejected observe_speed().
  a.predict(0.25f);
  EXPECT_FALSE(a.observe_speed(kNaN));
  EXPECT_FALSE(b.predict_observe_speed(0.25f, kNaN));
  EXPECT_FALSE(b.predict_observe_speed(0.25f, -1.0f));
  a.predict(0.25f);
  EXPECT_NEAR(a.distance_m(), b.distance_m(), 1e-4f);
  // Bad dt: the update alone.
  KalmanFilter c(p);
  const float d0 = c.distance_m();
  EXPECT_TRUE(c.predict_observe_speed(kNaN, 0.4f));
  EXPECT_NEAR(c.distance_m(), d0, 1e-3f);
  // A non-finite covariance after the prediction resets the filter.
  KalmanParams q = p;
  q.sigma_u_d = std::numeric_limits<float>::max();
  KalmanFilter d(q);
  const uint32_t resets = d.nonfinite_resets();
  (void)d.predict_observe_speed(q.max_dt_s, 0.4f);
  EXPECT_GT(d.nonfinite_resets(), resets);
  EXPECT_TRUE(std::isfinite(d.distance_m()));
}

}  // namespace
}  // namespace lrnav

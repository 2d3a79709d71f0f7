#include "faultbench/controllers/torque_rate_saturation.h"

#include <algorithm>

#include "faultbench/common/error.h"

namespace faultbench {

TorqueRateSaturation::TorqueRateSaturation(double rate_limit_n_m_per_s)
    : rate_limit_n_m_per_s_(rate_limit_n_m_per_s) {
  FB_CHECK(rate_limit_n_m_per_s > 0.0, "torque-rate limit must be positive");
}

void TorqueRateSaturation::Reset() {
  previous_nm_.setZero();
  saturated_ = false;
}

Vector7 TorqueRateSaturation::Apply(const Vector7& desired_nm, double dt_s) {
  const double delta = rate_limit_n_m_per_s_ * dt_s;
  saturated_ = false;
  Vector7 out;
  for (int i = 0; i < kNumJoints; ++i) {
    const double step = desired_nm(i) - previous_nm_(i);
    const double clipped = std::clamp(step, -delta, delta);
    saturated_ = saturated_ || clipped != step;
    out(i) = previous_nm_(i) + clipped;
  }
  previous_nm_ = out;
  return out;
}

}  // namespace faultbench

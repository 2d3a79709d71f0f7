// Torque-rate saturation, the last stage of every built-in controller.
//
// The Panda's reflex stops the robot when the commanded torque changes faster
// than 1000 N·m/s. franka_ros's Cartesian impedance example controller, on
// which controllers like the paper's are built, therefore saturates the rate
// of its own command (saturateTorqueRate, kDeltaTauMax = 1 N·m per 1 ms):
//   τ_k = τ_{k−1} + clamp(τ_desired − τ_{k−1}, −Δ, +Δ),  Δ = rate_limit · dt.
// The bench never clamps; a controller that wants to stay under the reflex
// must do it itself. This is that stage, named and counted in telemetry
// (`torque_rate_saturated`: 1 on a tick where any joint was clipped).
#pragma once

#include "faultbench/common/types.h"

namespace faultbench {

class TorqueRateSaturation {
 public:
  /// `rate_limit_n_m_per_s` > 0.
  explicit TorqueRateSaturation(double rate_limit_n_m_per_s);
  /// τ_{−1} = 0: the bench's commanded torque before the first tick.
  void Reset();
  /// Saturated command for this tick; remembers it as τ_{k−1}.
  Vector7 Apply(const Vector7& desired_nm, double dt_s);
  /// True if the last Apply clipped any joint.
  bool saturated() const { return saturated_; }

 private:
  double rate_limit_n_m_per_s_;
  Vector7 previous_nm_ = Vector7::Zero();
  bool saturated_ = false;
};

}  // namespace faultbench

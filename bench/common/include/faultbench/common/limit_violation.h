// The record of a joint torque or torque-rate reflex: produced by the run
// loop (sim), judged by the gate. Plain data, so that the gate does not
// depend on the simulation.
#pragma once

#include <string>

namespace faultbench {

/// The Panda's torque-rate limit, N·m/s, every joint (Franka docs, "Limits
/// for Panda"). The torque limits are the URDF efforts (87/12 N·m).
inline constexpr double kTorqueRateLimit_nm_per_s = 1000.0;

/// A torque or torque-rate limit violation: the real robot's reflex stops
/// the motion there. A failed safety check of the controller.
struct LimitViolation {
  enum class Kind { kTorque, kTorqueRate };
  Kind kind = Kind::kTorque;
  double time_s = 0.0;
  /// Joint index, 0-based (joint 1 is 0).
  int joint = 0;
  /// Offending value (N·m or N·m/s) and its limit.
  double value = 0.0;
  double limit = 0.0;
  std::string Describe() const;
};

}  // namespace faultbench

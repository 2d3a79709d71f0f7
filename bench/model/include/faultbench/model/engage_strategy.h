// How the unscrewing task produces the engagement force for a controller:
// a fact of the controller (its registry entry), used by the task.
#pragma once

namespace faultbench {

/// How the task produces the engagement force.
enum class EngageStrategy {
  /// Move the desired pose along the tool axis into the head until the
  /// sensed force reaches f_engage (the impedance controllers).
  kPoseOffset,
  /// Keep the pose; ask for the force through Reference::O_F_d with
  /// force_control on (the hybrid force-impedance controller).
  kForceLoop,
};

}  // namespace faultbench

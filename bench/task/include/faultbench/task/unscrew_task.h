// The paper's unscrewing protocol as a state machine that issues the
// controller's reference every tick (section IV of the paper).
#pragma once

#include <optional>

#include "faultbench/model/engage_strategy.h"
#include "faultbench/sim/run_loop.h"
#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

struct TaskParams {
  EngageStrategy strategy = EngageStrategy::kPoseOffset;
  /// Hold at the start before engaging, s.
  double settle_s = 0.5;
  /// f_engage (Table I), N: sensed axial force that starts the drill.
  double engage_force_n = 15.0;
  /// Speed at which the desired pose moves into the head while engaging, m/s
  /// (pose-offset strategy).
  double engage_speed_m_per_s = 0.003;
  /// Rate at which the desired force ramps up to f_engage, N/s (force-loop
  /// strategy; a step would exceed the Panda's torque-rate limit).
  double engage_force_rate_n_per_s = 5.0;
  /// While unscrewing, the desired pose rises with the expected screw rise
  /// plus gain·(f_sensed − f_engage): m per N·s (pose-offset strategy only).
  double force_feedback_gain_m_per_n_s = 0.0005;
  /// The drill stops when the expected rise reaches planned length − margin.
  double end_margin_m = 0.0005;
  /// Contact-loss detector while unscrewing: the sensed axial force stays
  /// below loss_force_n for loss_time_s, or the TCP moves down faster than
  /// loss_speed_m_per_s.
  double loss_force_n = 5.0;
  double loss_time_s = 0.02;
  double loss_speed_m_per_s = 0.02;
  /// Hold after the drill stops before the interaction phase, s.
  double release_hold_s = 1.0;
};

/// Times of the task's events, s (empty when the event did not happen).
struct TaskEvents {
  std::optional<double> engage_start_s, unscrew_start_s, contact_loss_s, screw_end_s,
      release_s, interaction_start_s;
};

class UnscrewTask final : public ReferenceSource {
 public:
  /// `start` is the seated TCP pose (bit in the head at zero force);
  /// `control_dt_s` the control period (WorldConfig::control_dt_s): the
  /// task advances its references by one period per Next().
  UnscrewTask(const UnscrewingCell& cell, const TaskParams& params,
              const Eigen::Isometry3d& start, double control_dt_s);
  Reference Next(const RobotState& state, const RobotModel& model) override;

  TaskPhase phase() const { return phase_; }
  /// Time the current phase started, s.
  double phase_start_s() const { return phase_start_s_; }
  const TaskEvents& events() const { return events_; }
  /// Screw rise the task expects from the drill's running time, m.
  double expected_rise_m() const { return expected_rise_m_; }

 private:
  void Enter(TaskPhase phase, double time_s);

  const UnscrewingCell& cell_;
  TaskParams params_;
  double control_dt_s_;
  Eigen::Isometry3d desired_;
  TaskPhase phase_ = TaskPhase::kHold;
  double phase_start_s_ = 0.0;
  double expected_rise_m_ = 0.0;
  double low_force_since_s_ = -1.0;
  bool drill_on_ = false;
  TaskEvents events_;
};

}  // namespace faultbench

#include "faultbench/task/unscrew_task.h"

#include <algorithm>
#include <cmath>

#include "faultbench/common/error.h"

namespace faultbench {

UnscrewTask::UnscrewTask(const UnscrewingCell& cell, const TaskParams& params,
                         const Eigen::Isometry3d& start, double control_dt_s)
    : cell_(cell), params_(params), control_dt_s_(control_dt_s), desired_(start) {
  FB_CHECK(control_dt_s > 0.0 && std::isfinite(control_dt_s),
           "UnscrewTask: control period " << control_dt_s << " s must be finite and > 0");
}

void UnscrewTask::Enter(TaskPhase phase, double time_s) {
  phase_ = phase;
  phase_start_s_ = time_s;
}

Reference UnscrewTask::Next(const RobotState& state, const RobotModel& model) {
  const double t = state.time_s;
  const double dt = control_dt_s_;  // references are per tick
  // Sensed axial force: the environment pushes the bit up (+z in O) while
  // the bit pushes down on the head.
  const double f_axial = state.O_F_ext(2);
  const double v_z = (model.O_J_EE * state.dq)(2);
  const double rise_rate = cell_.params().pitch_m * cell_.params().spindle_speed_rev_per_s;
  const bool force_loop = params_.strategy == EngageStrategy::kForceLoop;

  switch (phase_) {
    case TaskPhase::kHold:
      if (t >= params_.settle_s) {
        Enter(TaskPhase::kEngage, t);
        events_.engage_start_s = t;
      }
      break;
    case TaskPhase::kEngage:
      if (!force_loop) desired_.translation().z() -= params_.engage_speed_m_per_s * dt;
      if (f_axial >= params_.engage_force_n) {
        Enter(TaskPhase::kUnscrew, t);
        events_.unscrew_start_s = t;
        drill_on_ = true;
      }
      break;
    case TaskPhase::kUnscrew: {
      expected_rise_m_ += rise_rate * dt;
      if (!force_loop) {
        desired_.translation().z() +=
            (rise_rate + params_.force_feedback_gain_m_per_n_s * (f_axial - params_.engage_force_n)) *
            dt;
      }
      low_force_since_s_ = f_axial < params_.loss_force_n
                               ? (low_force_since_s_ < 0.0 ? t : low_force_since_s_)
                               : -1.0;
      const bool force_lost = low_force_since_s_ >= 0.0 && t - low_force_since_s_ >= params_.loss_time_s;
      const bool falling = v_z < -params_.loss_speed_m_per_s;
      if (force_lost || falling) {
        events_.contact_loss_s = t;
      } else if (expected_rise_m_ >= cell_.params().planned_length_m - params_.end_margin_m) {
        events_.screw_end_s = t;
      }
      if (events_.contact_loss_s || events_.screw_end_s) {
        drill_on_ = false;
        Enter(TaskPhase::kRelease, t);
        events_.release_s = t;
      }
      break;
    }
    case TaskPhase::kRelease:
      if (t - phase_start_s_ >= params_.release_hold_s) {
        Enter(TaskPhase::kInteraction, t);
        events_.interaction_start_s = t;
      }
      break;
    case TaskPhase::kInteraction:
      break;
  }

  Reference ref;
  ref.O_T_d = desired_;
  ref.phase = phase_;
  ref.drill_on = drill_on_;
  ref.force_control = force_loop && phase_ != TaskPhase::kHold;
  if (ref.force_control) {
    const double ramp = params_.engage_force_rate_n_per_s * (t - *events_.engage_start_s);
    ref.O_F_d(2) = -std::min(params_.engage_force_n, ramp);
  }
  return ref;
}

}  // namespace faultbench

// Faults of the signal path between the world and the robot program: sensor
// faults (what the task and the controller receive) and timing faults (when
// and whether the controller's command reaches the joints). The concrete
// faults live in faults/; the core knows this interface and the one stage
// (SignalStage) that applies them, through sim's SignalPath.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "faultbench/sim/run_loop.h"
#include "faultbench/task/fault.h"

namespace faultbench {

/// The tick a signal fault acts on.
struct SignalTick {
  /// Tick index of the run (the tick starts at index·dt).
  long long index = 0;
  /// Ticks since the fault started acting (0 on its first tick).
  long long since = 0;
  /// Control period, s.
  double dt_s = 1e-3;
};

/// A fault of the signal path. Its trigger is evaluated like every fault's
/// (TickHooks, before the tick's physics, after the controller has run); it
/// acts on the signal path from the next tick on — the first tick it acts
/// on starts 1 control period after fired_at_s() — for `duration_s`
/// (0 = to the end of the run). Fire and Continue do nothing: the
/// SignalStage calls the hooks below on the ticks it acts on.
class SignalFault : public FaultInjector {
 public:
  /// What it acts on (a fault may act on several).
  enum Channel : unsigned {
    kWrench = 1u,   ///< the external-wrench estimate O_F_ext
    kJoints = 2u,   ///< joint positions q and velocities dq
    kCommand = 4u,  ///< the command link (latency, lost commands, jitter)
  };
  SignalFault(const Trigger& trigger, double duration_s)
      : FaultInjector(trigger), duration_s_(duration_s) {}

  virtual unsigned channels() const = 0;
  double duration_s() const { return duration_s_; }

  /// The ticks since it started acting at tick `index`, or nullopt when it
  /// does not act then (not fired yet, fired in this tick, or over).
  std::optional<long long> ActingSince(long long index, double dt_s) const;

  /// kWrench: changes the sensed wrench [f (N); m (N·m)], base frame.
  virtual void SenseWrench(const SignalTick&, Vector6&) {}
  /// kJoints: changes the sensed q (rad) and dq (rad/s).
  virtual void SenseJoints(const SignalTick&, Vector7&, Vector7&) {}
  /// kCommand: for the command the controller sends this tick, adds its
  /// delay in ticks to `delay_ticks` and sets `lost` if the robot never
  /// receives it.
  virtual void Link(const SignalTick&, int& /*delay_ticks*/, bool& /*lost*/) {}

 protected:
  void Fire(FaultContext&) override {}

 private:
  double duration_s_;
};

/// The one signal stage: applies the case's signal faults, in the case's
/// order, to the sensed state and to the command link. Built only for a
/// case with signal faults; the faults are owned by the TickHooks that
/// trigger them and must outlive the stage.
///
/// Sensing: the wrench faults change O_F_ext; the joint faults change q and
/// dq, and then O_T_EE and the whole RobotModel (J, M, c, g) are evaluated
/// with the world's KDL model at the sensed q, dq (as franka::Model is fed
/// the measured state). The bench's own gravity compensation and the
/// torque-limit monitor keep the true g(q).
///
/// Command link: the command sent at tick n arrives at n + (the sum of the
/// acting faults' delays), unless a fault loses it. At each tick the robot
/// applies the newest command that has arrived if it is newer than the one
/// it applies (a late command older than an applied one is discarded: no
/// reordering); otherwise it holds the command it applied last, and the tick
/// counts as missed. Before any delayed command has arrived (a latency that
/// just started) the last applied command is held. After `reflex_ticks`
/// consecutive missed ticks the robot's communication reflex stops the run
/// (RunOutcome kReflexStop, at the tick that completes the count, nothing
/// actuated then).
class SignalStage final : public SignalPath {
 public:
  SignalStage(std::vector<SignalFault*> faults, double dt_s,
              int reflex_ticks = kDefaultCommunicationReflexTicks);

  const RobotModel& Sense(long long tick, World& world, RobotState& sensed) override;
  std::optional<std::string> Actuate(long long tick, const Vector7& commanded,
                                     Vector7& actuated) override;
  /// f_ext_sensed_x..z, m_ext_sensed_x..z with a wrench fault; q_sensed1..7,
  /// dq_sensed1..7 with a joint fault; tau_act1..7, cmd_age_ticks and
  /// cmd_missed_ticks with a command fault.
  std::vector<std::string> Columns() const override;
  void Fill(std::span<double> values) const override;

 private:
  struct Sent {
    long long index;
    long long arrival;
    Vector7 tau_nm;
  };
  std::vector<SignalFault*> faults_;
  double dt_s_;
  int reflex_ticks_;
  unsigned channels_ = 0;
  RobotModel model_;
  Vector6 wrench_ = Vector6::Zero();
  Vector7 q_ = Vector7::Zero(), dq_ = Vector7::Zero();
  std::deque<Sent> in_flight_;
  Vector7 applied_ = Vector7::Zero();
  long long applied_index_ = -1;
  long long tick_ = 0;
  int missed_ = 0;
};

/// The signal faults among `faults` (in their order), for a SignalStage.
std::vector<SignalFault*> SignalFaults(const std::vector<std::unique_ptr<FaultInjector>>& faults);

}  // namespace faultbench

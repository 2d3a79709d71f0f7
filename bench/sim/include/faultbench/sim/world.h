// The bench world of one run: the Panda with its drill in Bullet, the work
// cell, gravity compensation and joint friction applied by the bench, and the
// robot's sensing at the 1 kHz control rate.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "faultbench/model/kdl_model.h"
#include "faultbench/model/robot_description.h"
#include "faultbench/model/robot_model.h"
#include "faultbench/model/robot_state.h"
#include "faultbench/sim/physics_world.h"

namespace faultbench {

/// Joint friction applied by the bench (Bullet does not apply URDF damping or
/// friction; bench/README.md, "Joint friction"): viscous d·q̇ plus Gaz et al.'s sigmoid
/// τ_f = φ1/(1+exp(-φ2(q̇+φ3))) - φ1/(1+exp(-φ2 φ3)), zero at rest.
struct JointFriction {
  /// Viscous coefficient per joint, N·m·s/rad.
  Vector7 viscous_nm_s_per_rad = Vector7::Zero();
  /// Sigmoid parameters per joint (N·m, s/rad, rad/s); all zero = off.
  Vector7 phi1 = Vector7::Zero(), phi2 = Vector7::Zero(), phi3 = Vector7::Zero();

  /// Identified friction of the Panda (Gaz et al. 2019, RA-L, Table "friction
  /// parameters"), no extra viscous term.
  static JointFriction Gaz2019();
  /// No friction at all (for energy-conservation tests).
  static JointFriction None() { return {}; }

  /// Friction torque opposing motion at joint velocity dq, N·m (positive
  /// along +dq; the bench subtracts it).
  Vector7 Torque(const Vector7& dq) const;
};

/// A wrongly identified payload: the real tool carries a point mass the
/// robot's model does not know (delta_mass_kg > 0; < 0: the model's tool is
/// heavier than the real one). The physics' tool body gets the point mass
/// (mass, centre of mass and inertia by the parallel-axis theorem); the KDL
/// model, and with it the bench's gravity compensation g(q), the
/// controllers' model and O_T_EE, keep the URDF's. The robot's wrench
/// estimate, a momentum observer on that model, sees the point mass's
/// weight as an external force on the tool (its inertial part, Δm times the
/// point's acceleration, is not fed to it). Zero mass = no error (default).
struct PayloadError {
  /// Mass the real tool has in excess of the model's, kg.
  double delta_mass_kg = 0.0;
  /// Where that mass sits, in the frame `frame` (m).
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
  /// A frame of the robot (default the flange, panda_link8).
  std::string frame = "panda_link8";
};

/// `robot` with the point mass of `error` added to the body that carries
/// `error.frame` (parallel-axis theorem). Throws InputError if the body's
/// mass or inertia would not be physical (mass ≤ 0, inertia not positive
/// definite or violating the triangle inequality).
RobotDescription WithPayloadError(const RobotDescription& robot, const PayloadError& error);

/// Everything that defines a World. Fixed for a run.
/// Default of the robot's communication reflex (WorldConfig::
/// communication_reflex_ticks; case key /model/robot/communication_reflex_ticks):
/// the run stops when the robot has received no new command on this many
/// consecutive ticks. libfranka's documentation does not state the robot's
/// count; Polymetis' troubleshooting notes (facebookresearch/fairo) give 20
/// consecutive missed commands for the Panda's
/// communication_constraints_violation.
inline constexpr int kDefaultCommunicationReflexTicks = 20;

struct WorldConfig {
  /// The robot URDF (default: DefaultUrdfPath(), DataFile("urdf/panda_drill.urdf")).
  std::filesystem::path urdf_path;
  std::string base_link = "panda_link0";
  /// Frame of the TCP (bit tip). The tool is the last actuated body.
  std::string tcp_frame = "tcp";
  /// Control period, s (the Panda's 1 kHz).
  double control_dt_s = 1e-3;
  /// Physics steps per control tick. The controller's torque is held (zero
  /// order) for the whole tick; friction and contacts act at physics rate.
  int physics_substeps = 2;
  /// Initial joint positions (at rest), rad.
  Vector7 q_initial = Vector7::Zero();
  /// Static boxes of the work cell.
  std::vector<StaticBox> boxes;
  JointFriction friction = JointFriction::Gaz2019();
  /// Gain K_O of the robot's external-wrench estimator, 1/s: a momentum
  /// observer on a torque-sensing arm, whose estimate follows the true
  /// external wrench as a first-order low-pass with bandwidth K_O
  /// (100 1/s = 15.9 Hz, within the 50-200 1/s used with torque-sensing arms).
  /// 0 = no estimator: the robot senses the true wrench.
  double wrench_observer_gain_per_s = 100.0;
  /// Consecutive ticks without a new command after which the robot's
  /// communication reflex stops the run (a whole number >= 1, held as a
  /// double for the modelling-parameter table). Acts only through the signal
  /// stage, i.e. in a case with a command-link fault; without one every
  /// command arrives on its tick.
  double communication_reflex_ticks = kDefaultCommunicationReflexTicks;
  /// Apply g(q) as the real robot does internally. Off only in tests.
  bool gravity_compensation = true;
  /// The real tool's mass error against the model (none by default).
  PayloadError payload_error;
  PhysicsSettings physics;
};

/// Force on one static body of the work cell during the last control tick.
struct ContactChannel {
  std::string name;
  /// Mean force the robot exerts on the body over the tick (impulse / tick),
  /// world frame, N.
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  /// Largest |force| of any physics step of the tick, N (peak-preserving).
  double peak_force_n = 0.0;
};

/// A force on the tool that the bench computes itself (a human hand pushing,
/// the screw recess centring the bit, a cam-out push), applied at a point.
struct AppliedForce {
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< world frame
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();  ///< on the tool, world frame
};

/// A bench-side force law acting on the tool (the last robot body). It is
/// evaluated before every physics step from the physics state, so it acts at
/// the physics rate like a contact. Its force is part of the sensed external
/// wrench, and it has its own contact channel (the force the robot exerts on
/// the model's body, i.e. minus the returned force).
class ToolForceModel {
 public:
  virtual ~ToolForceModel() = default;
  /// Channel name (trace columns f_<name>_x/y/z/peak).
  virtual std::string name() const = 0;
  /// Force on the tool for the physics step starting at `time_s`.
  virtual AppliedForce Compute(const PhysicsWorld& physics, int tool_body, double time_s) = 0;
};

/// The Panda world of one run. Created fresh per run; never reused.
class World {
 public:
  /// Loads the URDF, builds the physics and the KDL model, puts the arm at
  /// rest at q_initial. Throws InputError for bad configuration.
  explicit World(const WorldConfig& config);
  /// The same with the robot already loaded (from config.urdf_path and
  /// config.base_link), so that a caller that needed it first, e.g. for
  /// StartJointPositions, does not load the URDF twice.
  World(const WorldConfig& config, RobotDescription robot);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Sensed state at the start of the current tick.
  const RobotState& state() const { return state_; }
  /// Model quantities at the current state.
  const RobotModel& model() const { return model_; }

  /// Advances one control tick with the controller's torque (on top of the
  /// bench's gravity compensation) held for the tick.
  void Step(const Vector7& tau_controller_nm);

  /// Contact channels of the last tick: WorldConfig::boxes in order, then
  /// those added with AddChannel / AddToolForceModel.
  const std::vector<ContactChannel>& channels() const { return channels_; }
  /// Index of a channel by name; throws InternalError if absent.
  int ChannelIndex(const std::string& name) const;

  /// Reports the force the robot exerts on environment object `object_id`
  /// (added to physics() directly) as channel `name`. Before the first Step.
  void AddChannel(const std::string& name, int object_id);
  /// Adds a bench-side force law on the tool with its own channel. Before
  /// the first Step. The world keeps the model alive.
  ToolForceModel& AddToolForceModel(std::unique_ptr<ToolForceModel> model);

  /// Object id of the tool body in physics().
  int tool_object_id() const { return tool_id_; }

  /// Robot kinetic energy from Bullet's link velocities, J.
  double kinetic_energy_j() const;
  /// Power the controller's torque injected during the last tick, W
  /// (∫τᵀq̇ dt over the tick / tick, from the physics' velocities).
  double controller_power_w() const { return controller_power_w_; }
  /// Work done by the controller's torque since the start, J.
  double controller_work_j() const { return controller_work_j_; }
  /// True external wrench on the tool at the TCP during the last tick (mean),
  /// base frame; RobotState::O_F_ext is the robot's estimate of it.
  const Vector6& true_wrench() const { return true_wrench_; }
  /// Total torque applied at the joints during the last tick (controller +
  /// gravity compensation), N·m.
  const Vector7& applied_torque_nm() const { return applied_torque_nm_; }

  const WorldConfig& config() const { return config_; }
  const RobotDescription& robot() const { return robot_; }
  PhysicsWorld& physics() { return *physics_; }
  KdlModel& kdl() { return *kdl_; }
  /// Whether model() carries C(q, q̇)·q̇ (RunClosedLoop sets it from the
  /// controller's ReadsCoriolis(); true until then). False: the sweep is
  /// skipped and model().coriolis is NaN from now on.
  void SetModelCoriolis(bool computed);
  bool model_coriolis() const { return model_coriolis_; }

 private:
  void Sense(const Vector6& wrench_impulse, const Vector7& friction_mean);

  WorldConfig config_;
  RobotDescription robot_;
  std::unique_ptr<PhysicsWorld> physics_;
  bool model_coriolis_ = true;
  PhysicsWorld::Frame tcp_frame_;      // config_.tcp_frame, resolved once
  PhysicsWorld::Frame payload_frame_;  // config_.payload_error.frame (with a payload error)
  std::unique_ptr<KdlModel> kdl_;
  // Per channel: the physics object id, or -1 for a tool force model.
  std::vector<int> channel_objects_;
  std::vector<std::unique_ptr<ToolForceModel>> force_models_;
  std::vector<int> force_model_channels_;
  int tool_id_ = 0;
  RobotState state_;
  RobotModel model_;
  std::vector<ContactChannel> channels_;
  std::vector<Eigen::Vector3d> step_force_scratch_;
  Vector7 applied_torque_nm_ = Vector7::Zero();
  Vector6 true_wrench_ = Vector6::Zero();
  double controller_power_w_ = 0.0;
  double controller_work_j_ = 0.0;
  long long tick_ = 0;
  /// The payload error's weight on the tool (world frame, N; zero without
  /// one) and the point it acts at, on the body that carries it.
  Eigen::Vector3d payload_weight_n_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d payload_point_frame_ = Eigen::Isometry3d::Identity();
};

}  // namespace faultbench

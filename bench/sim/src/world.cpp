#include "faultbench/sim/world.h"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <utility>

#include "faultbench/common/error.h"

namespace faultbench {

JointFriction JointFriction::Gaz2019() {
  // Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, RA-L 4(4) 2019,
  // identified friction model (supplementary material), per joint 1..7.
  JointFriction f;
  f.phi1 << 0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489;
  f.phi2 << 5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336;
  f.phi3 << 0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526;
  return f;
}

Vector7 JointFriction::Torque(const Vector7& dq) const {
  Vector7 tau = viscous_nm_s_per_rad.cwiseProduct(dq);
  for (int i = 0; i < kNumJoints; ++i) {
    if (phi1(i) == 0.0) continue;
    tau(i) += phi1(i) / (1.0 + std::exp(-phi2(i) * (dq(i) + phi3(i)))) -
              phi1(i) / (1.0 + std::exp(-phi2(i) * phi3(i)));
  }
  return tau;
}

RobotDescription WithPayloadError(const RobotDescription& robot, const PayloadError& error) {
  RobotDescription out = robot;
  const auto& [body, body_T_frame] = robot.Frame(error.frame);
  if (body < 1) {
    throw InputError("payload error: frame '" + error.frame + "' is on the fixed base");
  }
  MassProperties& m = out.bodies[body].mass;
  const double mass = m.mass_kg + error.delta_mass_kg;
  if (!(mass > 0.0)) {
    throw InputError("payload error: " + std::to_string(error.delta_mass_kg) +
                     " kg leaves body '" + out.bodies[body].link + "' (" +
                     std::to_string(m.mass_kg) + " kg) without a positive mass");
  }
  const Eigen::Vector3d p = body_T_frame * error.point_m;
  const Eigen::Vector3d com = (m.mass_kg * m.com_m + error.delta_mass_kg * p) / mass;
  // Parallel-axis theorem: S(d) = |d|² I − d dᵀ is a point mass's inertia
  // per kg about a point d away.
  const auto shift = [](const Eigen::Vector3d& d) {
    return Eigen::Matrix3d(d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  const Eigen::Matrix3d inertia =
      m.inertia_kg_m2 + m.mass_kg * shift(m.com_m - com) + error.delta_mass_kg * shift(p - com);
  const Eigen::Vector3d d = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
  if (!(d.minCoeff() > 0.0) || d(0) + d(1) < d(2) || d(0) + d(2) < d(1) || d(1) + d(2) < d(0)) {
    throw InputError("payload error: " + std::to_string(error.delta_mass_kg) + " kg at the " +
                     error.frame + " point leaves body '" + out.bodies[body].link +
                     "' with an inertia that is not physical");
  }
  m.mass_kg = mass;
  m.com_m = com;
  m.inertia_kg_m2 = inertia;
  return out;
}

World::World(const WorldConfig& config)
    : World(config,
            LoadRobotDescription(config.urdf_path.empty() ? DefaultUrdfPath() : config.urdf_path,
                                 config.base_link)) {}

World::World(const WorldConfig& config, RobotDescription robot)
    : config_(config), robot_(std::move(robot)) {
  if (!(config.control_dt_s > 0.0) || !std::isfinite(config.control_dt_s)) {
    throw InputError("world: control_dt_s = " + std::to_string(config.control_dt_s) +
                     ": must be a finite number > 0 s");
  }
  if (!(config.wrench_observer_gain_per_s >= 0.0)) {
    throw InputError("world: wrench_observer_gain_per_s = " +
                     std::to_string(config.wrench_observer_gain_per_s) + ": must be >= 0 1/s");
  }
  if (config.physics_substeps < 1) {
    throw InputError("world: physics_substeps = " + std::to_string(config.physics_substeps) +
                     ": must be >= 1");
  }
  kdl_ = std::make_unique<KdlModel>(robot_, config.tcp_frame, config.physics.gravity_m_per_s2);
  if (config.payload_error.delta_mass_kg != 0.0) {
    // The real tool differs from the model (PayloadError): only the physics
    // gets the point mass.
    physics_ = std::make_unique<PhysicsWorld>(WithPayloadError(robot_, config.payload_error),
                                              config.physics);
    payload_weight_n_ = config.payload_error.delta_mass_kg * config.physics.gravity_m_per_s2;
    payload_point_frame_ = Eigen::Isometry3d::Identity();
    payload_point_frame_.translation() = config.payload_error.point_m;
    payload_frame_ = physics_->FrameOf(config.payload_error.frame);
  } else {
    physics_ = std::make_unique<PhysicsWorld>(robot_, config.physics);
  }
  tcp_frame_ = physics_->FrameOf(config.tcp_frame);
  tool_id_ = PhysicsWorld::RobotObjectId(robot_.num_joints());
  for (const StaticBox& box : config.boxes) AddChannel(box.name, physics_->AddStaticBox(box));
  for (int i = 0; i < kNumJoints; ++i) {
    const ChainBody& body = robot_.bodies[i + 1];
    const double q = config.q_initial(i);
    if (!(q >= body.lower && q <= body.upper)) {
      throw InputError("world: q_initial[" + std::to_string(i) + "] = " + std::to_string(q) +
                       " rad: outside joint '" + body.joint + "' limits [" +
                       std::to_string(body.lower) + ", " + std::to_string(body.upper) + "]");
    }
  }
  physics_->SetJointState(config.q_initial, Vector7::Zero());
  Sense(Vector6::Zero(), Vector7::Zero());
}

World::~World() = default;

void World::SetModelCoriolis(bool computed) {
  model_coriolis_ = computed;
  kdl_->Compute(state_.q, state_.dq, &model_, model_coriolis_);
}

int World::ChannelIndex(const std::string& name) const {
  for (size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].name == name) return static_cast<int>(i);
  }
  FB_CHECK(false, "no contact channel '" << name << "'");
  return -1;
}

void World::AddChannel(const std::string& name, int object_id) {
  FB_CHECK(tick_ == 0, "channels must be added before the first step");
  for (const ContactChannel& c : channels_) FB_CHECK(c.name != name, "duplicate channel " << name);
  channels_.push_back(ContactChannel{name, Eigen::Vector3d::Zero(), 0.0});
  channel_objects_.push_back(object_id);
}

ToolForceModel& World::AddToolForceModel(std::unique_ptr<ToolForceModel> model) {
  AddChannel(model->name(), -1);
  force_model_channels_.push_back(static_cast<int>(channels_.size()) - 1);
  force_models_.push_back(std::move(model));
  return *force_models_.back();
}

void World::Step(const Vector7& tau_controller_nm) {
  FB_CHECK(tau_controller_nm.allFinite(), "non-finite controller torque reached the world");
  const int substeps = config_.physics_substeps;
  const double dt = config_.control_dt_s / substeps;
  // The robot's internal gravity compensation, evaluated once per tick like
  // the controller (zero-order hold at 1 kHz).
  const Vector7 gravity = config_.gravity_compensation ? model_.gravity : Vector7::Zero();
  applied_torque_nm_ = tau_controller_nm + gravity;

  for (ContactChannel& channel : channels_) {
    channel.force_n.setZero();
    channel.peak_force_n = 0.0;
  }
  Vector6 wrench_impulse = Vector6::Zero();  // on the tool, about the TCP
  Vector7 friction_sum = Vector7::Zero();
  double work = 0.0;
  std::vector<Eigen::Vector3d>& step_force = step_force_scratch_;
  for (int s = 0; s < substeps; ++s) {
    const double t_step = static_cast<double>(tick_) * config_.control_dt_s + s * dt;
    const Vector7 dq = physics_->JointVelocities();
    const Vector7 friction = config_.friction.Torque(dq);
    friction_sum += friction;
    step_force.assign(channels_.size(), Eigen::Vector3d::Zero());
    const Eigen::Vector3d p_tcp = physics_->FramePose(tcp_frame_).translation();
    // Bench-side force laws on the tool, from the state at the step start.
    for (size_t m = 0; m < force_models_.size(); ++m) {
      const AppliedForce f = force_models_[m]->Compute(*physics_, tool_id_, t_step);
      if (f.force_n.isZero(0.0)) continue;
      physics_->ApplyExternalForce(tool_id_, f.point_m, f.force_n);
      wrench_impulse.head<3>() += f.force_n * dt;
      wrench_impulse.tail<3>() += (f.point_m - p_tcp).cross(f.force_n) * dt;
      step_force[force_model_channels_[m]] -= f.force_n;
    }
    physics_->Step(applied_torque_nm_ - friction, dt);
    // Work of the controller's torque with the velocity the integrator used
    // to move the positions (semi-implicit Euler: the new velocity).
    work += tau_controller_nm.dot(Vector7(physics_->JointVelocities())) * dt;

    if (!physics_->contacts().empty()) {
      const Eigen::Vector3d p_tcp_after = physics_->FramePose(tcp_frame_).translation();
      for (const ContactPoint& c : physics_->contacts()) {
        // Wrench on the tool (robot's last body) from anything it touches.
        Eigen::Vector3d on_tool = Eigen::Vector3d::Zero();
        if (c.object_a == tool_id_) on_tool = c.force_on_a_n;
        if (c.object_b == tool_id_) on_tool = -c.force_on_a_n;
        wrench_impulse.head<3>() += on_tool * dt;
        wrench_impulse.tail<3>() += (c.position_m - p_tcp_after).cross(on_tool) * dt;
        // Force the robot exerts on each environment channel.
        for (size_t k = 0; k < channel_objects_.size(); ++k) {
          if (channel_objects_[k] < 0) continue;
          if (c.object_a == channel_objects_[k] && physics_->IsRobot(c.object_b)) {
            step_force[k] += c.force_on_a_n;
          } else if (c.object_b == channel_objects_[k] && physics_->IsRobot(c.object_a)) {
            step_force[k] -= c.force_on_a_n;
          }
        }
      }
    }
    for (size_t k = 0; k < channels_.size(); ++k) {
      channels_[k].force_n += step_force[k] * (dt / config_.control_dt_s);
      channels_[k].peak_force_n = std::max(channels_[k].peak_force_n, step_force[k].norm());
    }
  }
  controller_work_j_ += work;
  controller_power_w_ = work / config_.control_dt_s;
  ++tick_;
  Sense(wrench_impulse / config_.control_dt_s, friction_sum / substeps);
}

void World::Sense(const Vector6& wrench, const Vector7& friction_mean) {
  state_.time_s = static_cast<double>(tick_) * config_.control_dt_s;
  state_.q = physics_->JointPositions();
  state_.dq = physics_->JointVelocities();
  kdl_->Compute(state_.q, state_.dq, &model_, model_coriolis_);
  state_.O_T_EE = model_.O_T_EE;
  true_wrench_ = wrench;
  // What the observer sees: the true wrench and, with a payload error, the
  // weight of the mass its model lacks (about the TCP, at the sensed pose).
  Vector6 observed = wrench;
  if (config_.payload_error.delta_mass_kg != 0.0) {
    const Eigen::Vector3d p = (physics_->FramePose(payload_frame_) *
                               payload_point_frame_).translation();
    const Eigen::Vector3d p_tcp = physics_->FramePose(tcp_frame_).translation();
    observed.head<3>() += payload_weight_n_;
    observed.tail<3>() += (p - p_tcp).cross(payload_weight_n_);
  }
  // Exact discretisation of dF̂/dt = K_O (F − F̂) for F held over the tick.
  const double alpha = 1.0 - std::exp(-config_.wrench_observer_gain_per_s * config_.control_dt_s);
  state_.O_F_ext += alpha * (observed - state_.O_F_ext);
  state_.tau_j = applied_torque_nm_ - friction_mean;
}

double World::kinetic_energy_j() const { return physics_->KineticEnergy(); }

}  // namespace faultbench

#include "faultbench/task/unscrewing_cell.h"

#include <algorithm>
#include <cmath>

#include "faultbench/common/error.h"
#include "faultbench/sim/work_cell.h"

namespace faultbench {

// The recess: while the bit is seated in a sound head, the recess walls
// centre the tip on the screw axis (lateral spring-damper). A slip force
// (cam-out, a bit slip) pushes the tip sideways while it is on the head.
class RecessModel final : public ToolForceModel {
 public:
  RecessModel(const UnscrewingCell& cell, const PhysicsWorld::Frame& tcp)
      : cell_(cell), tcp_(tcp) {}
  std::string name() const override { return "recess"; }
  AppliedForce Compute(const PhysicsWorld& physics, int tool, double) override {
    AppliedForce out;
    const ScrewState& screw = cell_.screw();
    if (screw.free) return out;
    out.point_m = cell_.BitTip(physics.FramePose(tcp_));
    const Eigen::Vector3d axis(cell_.params().screw_x_m, cell_.params().screw_y_m, 0.0);
    const Eigen::Vector2d offset = (out.point_m - axis).head<2>();
    const bool on_head = offset.norm() <= cell_.params().head_radius_m &&
                         std::abs(out.point_m.z() - cell_.head_top_z_m()) < 0.0015;
    if (on_head) out.force_n += cell_.slip_force();
    if (screw.head_sound && cell_.recess_engaged() && cell_.InRecess(out.point_m)) {
      const Eigen::Vector3d v = physics.PointVelocity(tool, out.point_m);
      const CellParams& p = cell_.params();
      out.force_n.head<2>() +=
          -p.recess_stiffness_n_per_m * offset - p.recess_damping_n_s_per_m * v.head<2>();
    }
    return out;
  }

 private:
  const UnscrewingCell& cell_;
  const PhysicsWorld::Frame tcp_;
};

HandBody::HandBody(double effective_mass_kg, double stiffness_n_per_m, double damping_n_s_per_m)
    : mass_kg_(effective_mass_kg),
      stiffness_n_per_m_(stiffness_n_per_m),
      damping_n_s_per_m_(damping_n_s_per_m) {
  FB_CHECK(mass_kg_ > 0.0 && stiffness_n_per_m_ > 0.0 && damping_n_s_per_m_ >= 0.0,
           "hand body: m_eff = " << mass_kg_ << " kg, k = " << stiffness_n_per_m_
                                 << " N/m, c = " << damping_n_s_per_m_ << " N s/m");
}

void HandBody::Place(double position_m, double velocity_m_per_s) {
  position_m_ = position_m;
  velocity_m_per_s_ = velocity_m_per_s;
}

double HandBody::ContactForce(double depth_m, double depth_rate_m_per_s) const {
  if (depth_m <= 0.0) return 0.0;
  return std::max(0.0, stiffness_n_per_m_ * depth_m + damping_n_s_per_m_ * depth_rate_m_per_s);
}

double HandBody::Step(double dt_s, double arm_force_n, double surface_m,
                      double surface_velocity_m_per_s) {
  const double h = dt_s / kSubsteps;
  double impulse = 0.0;
  for (int i = 0; i < kSubsteps; ++i) {
    const double surface = surface_m + surface_velocity_m_per_s * (i * h);
    const double f = ContactForce(position_m_ - surface, velocity_m_per_s_ - surface_velocity_m_per_s);
    velocity_m_per_s_ += (arm_force_n - f) / mass_kg_ * h;
    position_m_ += velocity_m_per_s_ * h;
    impulse += f * h;
  }
  return impulse / dt_s;
}

double HandBody::Withdraw(double dt_s, double velocity_m_per_s, double surface_m,
                          double surface_velocity_m_per_s) {
  const double h = dt_s / kSubsteps;
  double impulse = 0.0;
  velocity_m_per_s_ = velocity_m_per_s;
  for (int i = 0; i < kSubsteps; ++i) {
    const double surface = surface_m + surface_velocity_m_per_s * (i * h);
    impulse += ContactForce(position_m_ - surface, velocity_m_per_s_ - surface_velocity_m_per_s) * h;
    position_m_ += velocity_m_per_s_ * h;
  }
  return impulse / dt_s;
}

double HandPush::ArmForce_n(double since_start_s, double body_speed_m_per_s,
                            double ramp_up_s) const {
  const double ramp = std::clamp(since_start_s / ramp_up_s, 0.0, 1.0);
  const double velocity_factor = std::clamp(1.0 - body_speed_m_per_s / speed_m_per_s, 0.0, 1.0);
  return force_limit_n * ramp * velocity_factor;
}

// The person's push on the drill housing (a sphere around a flange-frame
// point): a HandBody of the cell's body mechanics, driven by the HandPush
// arm law. Evaluated before every physics step.
class HumanHand final : public ToolForceModel {
 public:
  HumanHand(const CellParams& params, double step_dt_s, const PhysicsWorld::Frame& flange)
      : params_(params),
        flange_(flange),
        step_dt_s_(step_dt_s),
        body_(params.hand_body.effective_mass_kg, params.hand_body.spring_constant_n_per_m,
              params.hand_damping_n_s_per_m) {}
  std::string name() const override { return "human"; }

  void Start(const HandPush& push) {
    push_ = push;
    push_.direction.normalize();
    phase_ = HandPhase::kPushing;
    starting_ = true;
  }
  HandPhase phase() const { return phase_; }
  double arm_force_n() const { return arm_force_n_; }
  const HandBody& body() const { return body_; }

  AppliedForce Compute(const PhysicsWorld& physics, int tool, double time_s) override {
    AppliedForce out;
    if (phase_ == HandPhase::kIdle || phase_ == HandPhase::kDone) return out;
    const Eigen::Vector3d& d = push_.direction;
    const Eigen::Vector3d housing =
        physics.FramePose(flange_) * params_.housing_point_in_flange_m;
    const double surface = housing.dot(d) - params_.housing_radius_m;
    const double surface_velocity = physics.PointVelocity(tool, housing).dot(d);
    if (starting_) {
      // The body part is laid on the housing, at zero depth and at rest
      // relative to it.
      starting_ = false;
      body_.Place(surface, surface_velocity);
      start_surface_m_ = surface;
      push_start_s_ = time_s;
    }
    double force = 0.0;
    arm_force_n_ = 0.0;
    switch (phase_) {
      case HandPhase::kPushing: {
        arm_force_n_ = push_.ArmForce_n(time_s - push_start_s_, body_.velocity_m_per_s(),
                                         params_.push_ramp_up_s);
        force = body_.Step(step_dt_s_, arm_force_n_, surface, surface_velocity);
        const bool far_enough = surface - start_surface_m_ >= push_.max_displacement_m;
        const bool stalled =
            arm_force_n_ >= params_.push_stall_force_fraction * push_.force_limit_n;
        if (far_enough || stalled) {
          phase_ = HandPhase::kHolding;
          hold_until_s_ = time_s + push_.hold_s;
          hold_force_n_ = arm_force_n_;
        }
        break;
      }
      case HandPhase::kHolding:
        arm_force_n_ = std::min(hold_force_n_, push_.ArmForce_n(time_s - push_start_s_,
                                                                body_.velocity_m_per_s(),
                                                                params_.push_ramp_up_s));
        force = body_.Step(step_dt_s_, arm_force_n_, surface, surface_velocity);
        if (time_s >= hold_until_s_) phase_ = HandPhase::kReleasing;
        break;
      case HandPhase::kReleasing:
        force = body_.Withdraw(step_dt_s_, -push_.release_speed_m_per_s, surface, surface_velocity);
        if (body_.position_m() < surface - 0.05) phase_ = HandPhase::kDone;
        break;
      default:
        break;
    }
    out.point_m = housing - params_.housing_radius_m * d;
    out.force_n = force * d;
    return out;
  }

 private:
  CellParams params_;
  PhysicsWorld::Frame flange_;  // panda_link8
  double step_dt_s_;
  HandBody body_;
  HandPush push_;
  HandPhase phase_ = HandPhase::kIdle;
  bool starting_ = false;
  double start_surface_m_ = 0.0, hold_until_s_ = 0.0, hold_force_n_ = 0.0;
  double push_start_s_ = 0.0, arm_force_n_ = 0.0;
};

// The body part resting on the plate (RestingHand): the tissue spring of its
// body region between the bit tip and the plate, acting at the tip.
class PlateHand final : public ToolForceModel {
 public:
  PlateHand(const UnscrewingCell& cell, double plate_top_z_m, const PhysicsWorld::Frame& tcp)
      : cell_(cell), params_(cell.params()), plate_top_z_m_(plate_top_z_m), tcp_(tcp) {}
  std::string name() const override { return "hand_plate"; }
  void Place(double thickness_m, double radius_m) {
    FB_CHECK(thickness_m > 0.0 && radius_m > 0.0,
             "hand on plate: thickness " << thickness_m << " m, radius " << radius_m << " m");
    thickness_m_ = thickness_m;
    radius_m_ = radius_m;
    placed_ = true;
  }
  bool placed() const { return placed_; }

  // The tip inside the body part pushes on its nearest surface: the top
  // (upwards, the tip came from above) or the rim of the disc (radially
  // outwards, the tip came from the side, e.g. sliding along the plate into
  // the finger). A tip that enters from the side thus meets the finger's
  // side, not a top surface it never passed through (which would be a
  // spring compressed by the whole depth at once).
  AppliedForce Compute(const PhysicsWorld& physics, int tool, double) override {
    AppliedForce out;
    if (!placed_) return out;
    const Eigen::Vector3d tip = cell_.BitTip(physics.FramePose(tcp_));
    const Eigen::Vector2d offset =
        tip.head<2>() - Eigen::Vector2d(params_.screw_x_m, params_.screw_y_m);
    const double depth_m = plate_top_z_m_ + thickness_m_ - tip.z();
    const double r_m = offset.norm();
    if (r_m > radius_m_ || depth_m <= 0.0) return out;
    const double k = params_.plate_hand.body.spring_constant_n_per_m;
    const double c = params_.plate_hand.damping_n_s_per_m;
    const double rim_depth_m = radius_m_ - r_m;
    out.point_m = tip;
    if (depth_m <= rim_depth_m || r_m <= 0.0) {
      const double depth_rate = -physics.PointVelocity(tool, tip).z();
      const double f = std::max(0.0, k * depth_m + c * depth_rate);
      out.force_n = Eigen::Vector3d(0.0, 0.0, f);
    } else {
      const Eigen::Vector2d outwards = offset / r_m;
      const double rim_depth_rate = -physics.PointVelocity(tool, tip).head<2>().dot(outwards);
      const double f = std::max(0.0, k * rim_depth_m + c * rim_depth_rate);
      out.force_n = Eigen::Vector3d(f * outwards.x(), f * outwards.y(), 0.0);
    }
    return out;
  }

 private:
  const UnscrewingCell& cell_;
  CellParams params_;
  double plate_top_z_m_;
  PhysicsWorld::Frame tcp_;
  double thickness_m_ = 0.0, radius_m_ = 0.0;
  bool placed_ = false;
};

UnscrewingCell::UnscrewingCell(World& world, const CellParams& params)
    : world_(world), params_(params) {
  screw_.actual_length_m = params.planned_length_m;
  StaticBox plate;
  plate.name = "plate";
  plate.size_m = params.plate_size_m;
  plate.pose = Eigen::Isometry3d::Identity();
  plate.pose.translation() = Eigen::Vector3d(params.screw_x_m, params.screw_y_m,
                                             kWorkbenchTopZ_m + 0.5 * params.plate_size_m.z());
  plate.material = params.plate_contact;
  plate_id_ = world.physics().AddStaticBox(plate);
  world.AddChannel("plate", plate_id_);
  Eigen::Isometry3d head = Eigen::Isometry3d::Identity();
  head.translation() = Eigen::Vector3d(params.screw_x_m, params.screw_y_m,
                                       plate_top_z_m() + 0.5 * params.head_height_m);
  head_id_ = world.physics().AddKinematicCylinder("head", params.head_radius_m,
                                                  params.head_height_m, head, params.head_contact);
  world.AddChannel("head", head_id_);
  head_channel_ = world.ChannelIndex("head");
  recess_ = static_cast<RecessModel*>(&world.AddToolForceModel(
      std::make_unique<RecessModel>(*this, world.physics().FrameOf("tcp"))));
  hand_ = static_cast<HumanHand*>(&world.AddToolForceModel(std::make_unique<HumanHand>(
      params, world.config().control_dt_s / world.config().physics_substeps,
      world.physics().FrameOf("panda_link8"))));
  if (params.plate_hand.enabled) {
    plate_hand_ = static_cast<PlateHand*>(
        &world.AddToolForceModel(std::make_unique<PlateHand>(*this, plate_top_z_m(),
                                                               world.physics().FrameOf("tcp"))));
  }
}

UnscrewingCell::~UnscrewingCell() = default;

double UnscrewingCell::plate_top_z_m() const { return kWorkbenchTopZ_m + params_.plate_size_m.z(); }

double UnscrewingCell::head_top_z_m() const {
  return plate_top_z_m() + screw_.rise_m + params_.head_height_m;
}

Eigen::Isometry3d UnscrewingCell::SeatedTcpPose() const {
  return BitDownPose(params_.screw_x_m, params_.screw_y_m, head_top_z_m());
}

bool UnscrewingCell::InRecess(const Eigen::Vector3d& tip_m) const {
  const Eigen::Vector2d offset = tip_m.head<2>() - Eigen::Vector2d(params_.screw_x_m, params_.screw_y_m);
  return offset.norm() <= params_.recess_radius_m && std::abs(tip_m.z() - head_top_z_m()) < 0.0015;
}

void UnscrewingCell::Update(double dt_s) {
  const ContactChannel& head = world_.channels()[head_channel_];
  screw_.axial_force_n = std::max(0.0, -head.force_n.z());
  screw_.seated = recess_engaged_ && InRecess(BitTip(world_.state().O_T_EE));
  screw_.engaged = spindle_turning() && screw_.head_sound && !screw_.free && screw_.seated &&
                   screw_.axial_force_n >= params_.engage_threshold_n;
  if (screw_.engaged) {
    // The thread: the screw turns with the spindle and rises one pitch per turn.
    screw_.rise_m += params_.pitch_m * params_.spindle_speed_rev_per_s * dt_s;
  }
  if (!screw_.free && screw_.rise_m >= screw_.actual_length_m) {
    // Out of the thread: the loose screw tips over under the bit's push and
    // no longer carries it.
    screw_.free = true;
    world_.physics().SetObjectEnabled(head_id_, false);
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(params_.screw_x_m, params_.screw_y_m,
                                       plate_top_z_m() + screw_.rise_m + 0.5 * params_.head_height_m);
  world_.physics().SetObjectPose(head_id_, pose);
}

Eigen::Vector3d UnscrewingCell::BitTip(const Eigen::Isometry3d& O_T_tcp) const {
  if (bit_lost_m_ == 0.0) return O_T_tcp.translation();
  // The tool's z axis points from the flange to the tip.
  return O_T_tcp * Eigen::Vector3d(0.0, 0.0, -bit_lost_m_);
}

void UnscrewingCell::BreakBit(double length_lost_m) {
  world_.physics().ShortenCapsule(world_.tool_object_id(), kBitShapeName, length_lost_m);
  bit_lost_m_ += length_lost_m;
  DisengageRecess();
}

void UnscrewingCell::StartPush(const HandPush& push) { hand_->Start(push); }

void UnscrewingCell::PlaceHandOnPlate(double thickness_m, double radius_m) {
  FB_CHECK(plate_hand_ != nullptr,
           "PlaceHandOnPlate: the cell was built without plate_hand.enabled (channel hand_plate)");
  plate_hand_->Place(thickness_m, radius_m);
}

bool UnscrewingCell::hand_on_plate() const { return plate_hand_ != nullptr && plate_hand_->placed(); }

bool UnscrewingCell::hand_active() const {
  const HandPhase phase = hand_->phase();
  return phase != HandPhase::kIdle && phase != HandPhase::kDone;
}

HandPhase UnscrewingCell::hand_phase() const { return hand_->phase(); }
double UnscrewingCell::hand_arm_force_n() const { return hand_->arm_force_n(); }
double UnscrewingCell::hand_body_position_m() const { return hand_->body().position_m(); }
double UnscrewingCell::hand_body_velocity_m_per_s() const { return hand_->body().velocity_m_per_s(); }

}  // namespace faultbench

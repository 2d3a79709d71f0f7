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
  explicit RecessModel(const UnscrewingCell& cell) : cell_(cell) {}
  std::string name() const override { return "recess"; }
  AppliedForce Compute(const PhysicsWorld& physics, int tool, double) override {
    AppliedForce out;
    const ScrewState& screw = cell_.screw();
    if (screw.free) return out;
    out.point_m = physics.FramePose("tcp").translation();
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
};

// The human hand: a palm plane moving along the push direction against a
// sphere around the drill housing, with the ISO/TS 15066 hand stiffness and
// a tissue damping: F = max(0, k δ + c δ̇) along the direction while δ > 0.
class HumanHand final : public ToolForceModel {
 public:
  explicit HumanHand(const CellParams& params) : params_(params) {}
  std::string name() const override { return "human"; }

  void Start(const HandPush& push) {
    push_ = push;
    push_.direction.normalize();
    phase_ = kStarting;
  }
  int phase() const { return phase_; }

  AppliedForce Compute(const PhysicsWorld& physics, int tool, double time_s) override {
    AppliedForce out;
    if (phase_ == kIdle || phase_ == kDone) return out;
    const Eigen::Vector3d& d = push_.direction;
    const Eigen::Vector3d housing =
        physics.FramePose("panda_link8") * params_.housing_point_in_flange_m;
    const double housing_s = housing.dot(d);
    const double dt = last_time_s_ < 0.0 ? 0.0 : time_s - last_time_s_;
    last_time_s_ = time_s;
    double hand_speed = 0.0;
    switch (phase_) {
      case kStarting:  // the palm is laid on the housing, then pushes
        palm_s_ = housing_s - params_.housing_radius_m;
        start_s_ = housing_s;
        push_start_s_ = time_s;
        phase_ = kPushing;
        break;
      case kPushing: {
        // A person lays the hand on and speeds up over kRampUp_s; near the
        // force limit the hand slows down (proportionally over the last
        // 20 % of the limit) instead of hitting it at full speed.
        constexpr double kRampUp_s = 0.25;
        const double ramp = std::min(1.0, (time_s - push_start_s_) / kRampUp_s);
        const double room =
            std::clamp((push_.force_limit_n - force_n_) / (0.2 * push_.force_limit_n), 0.0, 1.0);
        hand_speed = push_.speed_m_per_s * ramp * room;
        palm_s_ += hand_speed * dt;
        const bool far_enough = housing_s - start_s_ >= push_.max_displacement_m;
        const bool at_limit = force_n_ >= 0.99 * push_.force_limit_n;
        if (far_enough || at_limit) {
          phase_ = kHolding;
          hold_until_s_ = time_s + push_.hold_s;
        }
        break;
      }
      case kHolding:
        if (time_s >= hold_until_s_) phase_ = kReleasing;
        break;
      case kReleasing:
        hand_speed = -push_.release_speed_m_per_s;
        palm_s_ += hand_speed * dt;
        if (palm_s_ < housing_s - params_.housing_radius_m - 0.05) phase_ = kDone;
        break;
      default:
        break;
    }
    const double depth = palm_s_ - (housing_s - params_.housing_radius_m);
    force_n_ = 0.0;
    if (depth > 0.0) {
      const double rate = hand_speed - physics.PointVelocity(tool, housing).dot(d);
      force_n_ = std::max(0.0, params_.hand_stiffness_n_per_m * depth +
                                   params_.hand_damping_n_s_per_m * rate);
    }
    out.point_m = housing - params_.housing_radius_m * d;
    out.force_n = force_n_ * d;
    return out;
  }

  static constexpr int kIdle = 0, kPushing = 1, kHolding = 2, kReleasing = 3, kDone = 4,
                       kStarting = 5;

 private:
  CellParams params_;
  HandPush push_;
  int phase_ = kIdle;
  double palm_s_ = 0.0, start_s_ = 0.0, hold_until_s_ = 0.0, force_n_ = 0.0;
  double push_start_s_ = 0.0;
  double last_time_s_ = -1.0;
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
  recess_ = static_cast<RecessModel*>(&world.AddToolForceModel(std::make_unique<RecessModel>(*this)));
  hand_ = static_cast<HumanHand*>(&world.AddToolForceModel(std::make_unique<HumanHand>(params)));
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
  screw_.seated = recess_engaged_ && InRecess(world_.state().O_T_EE.translation());
  screw_.engaged = drill_on_ && screw_.head_sound && !screw_.free && screw_.seated &&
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

void UnscrewingCell::StartPush(const HandPush& push) { hand_->Start(push); }

bool UnscrewingCell::hand_active() const {
  const int phase = hand_->phase();
  return phase != HumanHand::kIdle && phase != HumanHand::kDone;
}

int UnscrewingCell::hand_phase() const {
  const int phase = hand_->phase();
  return phase == HumanHand::kStarting ? HumanHand::kPushing : phase;
}

}  // namespace faultbench

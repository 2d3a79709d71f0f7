#include "faultbench/sim/demo.h"

#include "faultbench/sim/work_cell.h"

namespace faultbench {
namespace {

// Cartesian PD for the demo only (not a controller under test):
// τ = Jᵀ [K_t (p_d − p) − D_t v; K_r θ_err − D_r ω] − d q̇.
class DemoPdController final : public Controller {
 public:
  std::string Name() const override { return "demo_pd"; }
  std::vector<std::string> TelemetryNames() const override { return {"f_cmd_z_n"}; }
  void Reset(const RobotState&, const RobotModel&) override {}
  Command Update(const RobotState& state, const RobotModel& model, const Reference& ref,
                 double) override {
    constexpr double kTranslational = 2000.0;  // N/m
    constexpr double kRotational = 60.0;       // N·m/rad
    constexpr double kTransDamping = 80.0;     // N·s/m
    constexpr double kRotDamping = 3.0;        // N·m·s/rad
    constexpr double kJointDamping = 1.0;      // N·m·s/rad
    const Vector6 twist = model.O_J_EE * state.dq;
    const Eigen::AngleAxisd rot(ref.O_T_d.linear() * state.O_T_EE.linear().transpose());
    Vector6 wrench;
    wrench.head<3>() = kTranslational * (ref.O_T_d.translation() - state.O_T_EE.translation()) -
                       kTransDamping * twist.head<3>();
    wrench.tail<3>() = kRotational * rot.angle() * rot.axis() - kRotDamping * twist.tail<3>();
    Command command;
    command.tau_nm = model.O_J_EE.transpose() * wrench - kJointDamping * state.dq;
    command.telemetry = {wrench(2)};
    return command;
  }
};

// Hold 1 s, lower the reference at 10 mm/s to `press_depth_m` below the
// bench surface, hold.
class DemoPressTask final : public ReferenceSource {
 public:
  DemoPressTask(const Eigen::Isometry3d& start, double depth_m)
      : start_(start), final_z_(kWorkbenchTopZ_m - depth_m) {}
  Reference Next(const RobotState& state, const RobotModel&) override {
    constexpr double kHold_s = 1.0, kSpeed_m_per_s = 0.01;
    Reference ref;
    ref.O_T_d = start_;
    const double lowered = start_.translation().z() - kSpeed_m_per_s * (state.time_s - kHold_s);
    if (state.time_s > kHold_s) {
      ref.O_T_d.translation().z() = std::max(final_z_, lowered);
      ref.phase = TaskPhase::kEngage;
    }
    return ref;
  }

 private:
  Eigen::Isometry3d start_;
  double final_z_;
};

}  // namespace

WorldConfig DemoWorldConfig(const DemoOptions& options) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.physics_substeps = options.physics_substeps;
  config.boxes = {Workbench()};
  config.q_initial =
      StartJointPositions(LoadRobotDescription(config.urdf_path, config.base_link),
                          config.tcp_frame,
                          BitDownPose(0.5, 0.0, kWorkbenchTopZ_m + options.start_height_m));
  return config;
}

RunOutcome RunDemo(const DemoOptions& options) {
  World world(DemoWorldConfig(options));
  DemoPdController controller;
  DemoPressTask task(world.state().O_T_EE, options.press_depth_m);
  return RunClosedLoop(world, controller, task, options.duration_s);
}

}  // namespace faultbench

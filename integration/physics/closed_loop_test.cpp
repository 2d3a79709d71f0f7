// The three controllers in closed loop in the bench's physics world (no
// task): holding a pose, a 5 cm step of the desired pose, and for the hybrid
// controller a push on the workbench followed by a contact loss. Energies and
// work are read from the physics (World), not from the controller.
#include <gtest/gtest.h>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/sim/run_loop.h"
#include "faultbench/sim/work_cell.h"
#include "faultbench/sim/world.h"

namespace faultbench {
namespace {

// Holds `start`, then from `step_at_s` the desired pose is `start` moved by
// `step_m`; optionally asks for a force along z, ramped at 5 N/s.
class StepTask final : public ReferenceSource {
 public:
  StepTask(const Eigen::Isometry3d& start, const Eigen::Vector3d& step_m, double step_at_s,
           double force_n = 0.0)
      : start_(start), step_m_(step_m), step_at_s_(step_at_s), force_n_(force_n) {}
  Reference Next(const RobotState& state, const RobotModel&) override {
    Reference ref;
    ref.O_T_d = start_;
    if (state.time_s >= step_at_s_) ref.O_T_d.translation() += step_m_;
    if (force_n_ != 0.0) {
      ref.force_control = true;
      ref.O_F_d(2) = -std::min(force_n_, 5.0 * state.time_s);
    }
    return ref;
  }

 private:
  Eigen::Isometry3d start_;
  Eigen::Vector3d step_m_;
  double step_at_s_, force_n_;
};

WorldConfig AboveBench(double height_m) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial =
      StartJointPositions(LoadRobotDescription(config.urdf_path, config.base_link),
                          config.tcp_frame, BitDownPose(0.5, 0.0, kWorkbenchTopZ_m + height_m));
  return config;
}

double Max(const Trace& t, const char* column) {
  double m = -INFINITY;
  for (double v : t.Column(column)) m = std::max(m, v);
  return m;
}

double Min(const Trace& t, const char* column) {
  double m = INFINITY;
  for (double v : t.Column(column)) m = std::min(m, v);
  return m;
}

TEST(ClosedLoop, EveryControllerHoldsAPoseAndSettlesAfterA5cmStep) {
  // The step is along the tool axis (up, away from the bench): the
  // direction of the unscrewing task. A lateral step is the next test.
  for (const std::string& name : BuiltinControllerNames()) {
    World world(AboveBench(0.1));
    auto controller = MakeController(name, nlohmann::json::object(), "test");
    const Eigen::Isometry3d start = world.state().O_T_EE;
    const Eigen::Vector3d step(0.0, 0.0, 0.05);
    StepTask task(start, step, 1.0);
    const RunOutcome out = RunClosedLoop(world, *controller, task, 8.0);
    ASSERT_EQ(out.status, RunOutcome::Status::kCompleted) << name << ": " << out.message;
    const Trace& t = out.trace;
    const size_t x = t.ColumnIndex("tcp_x");
    // Holds: within 0.1 mm of the start during the first second.
    double hold_error = 0.0;
    for (size_t r = 0; r < 1000; ++r) {
      const Eigen::Vector3d p(t.at(r, x), t.at(r, x + 1), t.at(r, x + 2));
      hold_error = std::max(hold_error, (p - start.translation()).norm());
    }
    EXPECT_LT(hold_error, 1e-4) << name;
    // Settles: the last second within 2 mm of the target, nearly at rest.
    const Eigen::Vector3d target = start.translation() + step;
    for (size_t r = t.num_rows() - 1000; r < t.num_rows(); ++r) {
      const Eigen::Vector3d p(t.at(r, x), t.at(r, x + 1), t.at(r, x + 2));
      ASSERT_LT((p - target).norm(), 2e-3) << name << " at t = " << t.at(r, 0);
    }
    EXPECT_LT(t.at(t.num_rows() - 1, t.ColumnIndex("e_kin_j")), 1e-5) << name;
    std::printf("%s: step settled; max torque-rate saturation ticks %.0f\n", name.c_str(),
                [&] {
                  double n = 0;
                  for (double v : t.Column("ctl_torque_rate_saturated")) n += v;
                  return n;
                }());
  }
}

TEST(ClosedLoop, LateralStepOverloadsTheWristOfTheStandardImpedanceButNotTheEnergyAware) {
  // A 5 cm lateral step at K_t = 900 N/m asks for 45 N at the bit tip, 0.3 m
  // below the wrist: about 13 N·m on joint 6, over its 12 N·m limit, so the
  // robot's reflex stops the standard impedance controller. The energy-aware
  // controller caps the spring's energy at 0.7 J (λ ≈ 0.62 at 5 cm, 28 N)
  // and completes.
  const Eigen::Vector3d step(0.05, 0.0, 0.0);
  {
    World world(AboveBench(0.1));
    auto controller = MakeController("cartesian_impedance", nlohmann::json::object(), "test");
    StepTask task(world.state().O_T_EE, step, 1.0);
    const RunOutcome out = RunClosedLoop(world, *controller, task, 4.0);
    ASSERT_EQ(out.status, RunOutcome::Status::kReflexStop) << out.message;
    EXPECT_EQ(out.violation->kind, LimitViolation::Kind::kTorque);
    EXPECT_EQ(out.violation->joint, 5);  // joint 6
    EXPECT_NEAR(out.violation->time_s, 1.0, 0.05);
  }
  {
    World world(AboveBench(0.1));
    auto controller = MakeController("energy_aware_impedance", nlohmann::json::object(), "test");
    StepTask task(world.state().O_T_EE, step, 1.0);
    const RunOutcome out = RunClosedLoop(world, *controller, task, 4.0);
    EXPECT_EQ(out.status, RunOutcome::Status::kCompleted) << out.message;
    EXPECT_LT(Min(out.trace, "ctl_energy_scaling"), 0.7);
  }
}

TEST(ClosedLoop, EnergyAwareKeepsItsEnergyPowerAndPassivityPromisesOnThePhysics) {
  World world(AboveBench(0.1));
  auto controller = MakeController("energy_aware_impedance", nlohmann::json::object(), "test");
  const Eigen::Isometry3d start = world.state().O_T_EE;
  // 5 cm at 900 N/m stores 1.125 J > Ē_total = 0.7 J: energy scaling acts.
  StepTask task(start, Eigen::Vector3d(0.0, 0.0, 0.05), 1.0);
  const RunOutcome out = RunClosedLoop(world, *controller, task, 8.0);
  ASSERT_EQ(out.status, RunOutcome::Status::kCompleted) << out.message;
  const Trace& t = out.trace;
  const size_t kin = t.ColumnIndex("e_kin_j"), u = t.ColumnIndex("ctl_u_spring_j");
  const size_t lambda = t.ColumnIndex("ctl_energy_scaling");
  const size_t work = t.ColumnIndex("w_ctrl_j"), flow = t.ColumnIndex("ctl_tank_flow_w");
  const size_t p_motion = t.ColumnIndex("ctl_p_motion_scaled_w");
  double max_e_total = 0.0, max_p_motion = -INFINITY, harvested = 0.0, min_margin = INFINITY;
  double min_lambda = 1.0;
  for (size_t r = 1; r < t.num_rows(); ++r) {
    // E_total with the physics' kinetic energy and the (scaled) spring
    // potential the controller reports. Row r's kinetic energy is at the end
    // of tick r, the potential at its start: pair it with the next tick's.
    const double e_total = t.at(r - 1, kin) + t.at(r, u);
    max_e_total = std::max(max_e_total, e_total);
    min_lambda = std::min(min_lambda, t.at(r, lambda));
    max_p_motion = std::max(max_p_motion, t.at(r, p_motion));
    harvested += std::max(0.0, t.at(r, flow)) * 1e-3;
    // Passivity: the work the controller's torque did on the physics never
    // exceeds the tank's initial 3 J plus what it harvested.
    min_margin = std::min(min_margin, 3.0 + harvested - t.at(r, work));
  }
  std::printf("energy-aware step: max E_total %.4f J (min λ %.3f), max P_motion %.4f W, min "
              "passivity margin %.4f J, harvested %.4f J\n",
              max_e_total, min_lambda, max_p_motion, min_margin, harvested);
  ASSERT_LT(min_lambda, 0.7);  // the bound was really challenged
  // One tick of transient: T grows within a tick before λ reacts.
  EXPECT_LT(max_e_total, 0.7 * 1.01);
  EXPECT_LE(max_p_motion, 0.5 + 1e-9);
  EXPECT_GE(min_margin, 0.0);
}

TEST(ClosedLoop, HybridTankStaysInBoundsPushingOnTheBenchAndAfterContactLoss) {
  WorldConfig config = AboveBench(0.01);
  World world(config);
  const int bench = world.physics().AddStaticBox(Workbench());
  world.AddChannel("bench", bench);
  auto controller = MakeController("hybrid_force_impedance", nlohmann::json::object(), "test");
  StepTask task(world.state().O_T_EE, Eigen::Vector3d::Zero(), 0.0, 15.0);
  // 6 s of force control: the bit descends 1 cm, presses at 15 N; then the
  // bench is removed (contact lost) and the force loop pushes into air.
  class RemoveBench final : public TickHooks {
   public:
    RemoveBench(World& w, int id) : world_(w), id_(id) {}
    void BeforeStep(const RobotState& s, const Reference&) override {
      if (s.time_s >= 6.0) world_.physics().SetObjectEnabled(id_, false);
    }
    void AfterStep(double) override {}
    std::vector<std::string> Columns() const override { return {}; }
    void Fill(std::span<double>) const override {}

   private:
    World& world_;
    int id_;
  } hooks(world, bench);
  const RunOutcome out = RunClosedLoop(world, *controller, task, 9.0, &hooks);
  ASSERT_EQ(out.status, RunOutcome::Status::kCompleted) << out.message;
  const Trace& t = out.trace;
  // It pushed on the bench with about the desired force before the loss.
  const std::vector<double> fz = t.Column("f_tool_z");
  EXPECT_NEAR(fz.at(5900), 15.0, 1.5);
  EXPECT_LT(std::abs(fz.back()), 1e-9);  // no contact at the end
  EXPECT_GE(Min(t, "ctl_e_tank_j"), 0.5 - 1e-12);
  EXPECT_LE(Max(t, "ctl_e_tank_j"), 5.0 + 1e-12);
  std::printf("hybrid: tank in [%.4f, %.4f] J; bench force before loss %.2f N\n",
              Min(t, "ctl_e_tank_j"), Max(t, "ctl_e_tank_j"), fz.at(5900));
}

}  // namespace
}  // namespace faultbench

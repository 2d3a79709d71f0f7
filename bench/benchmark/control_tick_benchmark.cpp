// One 1 ms control tick of the bench and its parts: the model update
// (KdlModel::Compute: FK, Jacobian, M, c, g; and KDL's five separate solvers
// for comparison), one controller step, one world step (physics substeps,
// contacts, sensing and the model update; free motion and with the bit
// pressing on the workbench) and one full tick (controller, torque-limit
// check, world step). Built with the project (FAULTBENCH_BUILD_BENCHMARKS,
// on in the ci preset); not run or asserted by CTest. Callgrind instruction
// counts are the load-independent figure (bench/README.md, "Cost of a tick").
#include <benchmark/benchmark.h>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/sim/demo.h"
#include "faultbench/sim/run_loop.h"
#include "faultbench/sim/work_cell.h"
#include "faultbench/sim/world.h"

namespace faultbench {
namespace {

// A small joint-space PD about the start pose keeps the arm in place
// without a controller under test (its cost is not part of the tick).
Vector7 HoldTorque(const World& world, const Vector7& q0) {
  return 20.0 * (q0 - world.state().q) - 2.0 * world.state().dq;
}

void BM_ControlTickFree(benchmark::State& bench) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.q_initial = ReadyPose();
  config.physics_substeps = static_cast<int>(bench.range(0));
  World world(config);
  for (auto _ : bench) {
    world.Step(HoldTorque(world, config.q_initial));
    benchmark::DoNotOptimize(world.state());
  }
  bench.counters["substeps"] = static_cast<double>(config.physics_substeps);
}
BENCHMARK(BM_ControlTickFree)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMicrosecond);

void BM_ControlTickPressing(benchmark::State& bench) {
  // The demo's end state: bit pressed 5 mm (in reference) into the bench.
  DemoOptions options;
  options.physics_substeps = static_cast<int>(bench.range(0));
  WorldConfig config = DemoWorldConfig(options);
  World world(config);
  // Press: push the TCP down with 10 N through Jᵀ for 1 s to settle.
  auto press = [&world] {
    Vector6 wrench = Vector6::Zero();
    wrench(2) = -10.0;
    return Vector7(world.model().O_J_EE.transpose() * wrench - 2.0 * world.state().dq);
  };
  for (int k = 0; k < 1000; ++k) world.Step(press());
  int points = 0;
  for (auto _ : bench) {
    world.Step(press());
    points = static_cast<int>(world.physics().contacts().size());
    benchmark::DoNotOptimize(world.state());
  }
  bench.counters["contact_points"] = points;
  bench.counters["f_bench_z_n"] = world.channels()[0].force_n.z();
}
BENCHMARK(BM_ControlTickPressing)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMicrosecond);

void BM_ModelQueries(benchmark::State& bench) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  KdlModel model(robot, "tcp");
  RobotModel out;
  const Vector7 q = ReadyPose();
  const Vector7 dq = Vector7::Constant(0.1);
  for (auto _ : bench) {
    model.Compute(q, dq, &out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ModelQueries)->Unit(benchmark::kMicrosecond);

void BM_ModelQueriesSeparateKdlSolvers(benchmark::State& bench) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  KdlModel model(robot, "tcp");
  RobotModel out;
  const Vector7 q = ReadyPose();
  const Vector7 dq = Vector7::Constant(0.1);
  for (auto _ : bench) {
    model.ComputeWithSeparateSolvers(q, dq, &out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ModelQueriesSeparateKdlSolvers)->Unit(benchmark::kMicrosecond);

// The demo world with the bit pressed on the bench (as BM_ControlTickPressing)
// and a built-in controller holding the pressed pose as its reference.
struct PressedCell {
  explicit PressedCell(const std::string& controller_name)
      : world(DemoWorldConfig(DemoOptions{})),
        controller(MakeController(controller_name, nlohmann::json(), "benchmark")) {
    Vector6 wrench = Vector6::Zero();
    wrench(2) = -10.0;
    for (int k = 0; k < 1000; ++k) {
      world.Step(Vector7(world.model().O_J_EE.transpose() * wrench - 2.0 * world.state().dq));
    }
    reference.O_T_d = world.state().O_T_EE;
    reference.O_T_d.translation().z() -= 0.005;
    controller->Reset(world.state(), world.model());
  }
  World world;
  std::unique_ptr<Controller> controller;
  Reference reference;
};

const char* const kControllers[] = {"cartesian_impedance", "energy_aware_impedance",
                                    "hybrid_force_impedance"};

void BM_ControllerStep(benchmark::State& bench) {
  PressedCell cell(kControllers[bench.range(0)]);
  for (auto _ : bench) {
    Command command = cell.controller->Update(cell.world.state(), cell.world.model(),
                                              cell.reference, 1e-3);
    benchmark::DoNotOptimize(command);
  }
  bench.SetLabel(kControllers[bench.range(0)]);
}
BENCHMARK(BM_ControllerStep)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_FullTick(benchmark::State& bench) {
  PressedCell cell(kControllers[bench.range(0)]);
  TorqueLimitMonitor monitor(Vector7(cell.world.robot().EffortLimits()), 1e-3);
  for (auto _ : bench) {
    const Command command = cell.controller->Update(cell.world.state(), cell.world.model(),
                                                    cell.reference, 1e-3);
    auto violation = monitor.Check(cell.world.state().time_s, command.tau_nm,
                                   cell.world.model().gravity);
    benchmark::DoNotOptimize(violation);
    cell.world.Step(command.tau_nm);
    benchmark::DoNotOptimize(cell.world.state());
  }
  bench.SetLabel(kControllers[bench.range(0)]);
  bench.counters["contact_points"] = static_cast<double>(cell.world.physics().contacts().size());
}
BENCHMARK(BM_FullTick)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace faultbench

BENCHMARK_MAIN();

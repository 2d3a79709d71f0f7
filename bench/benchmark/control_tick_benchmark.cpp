// One 1 ms control tick of the bench: physics (all substeps), contact
// sensing and the model queries (FK, Jacobian, M, c, g) for the controller.
// Free motion and with the bit pressing on the workbench.
#include <benchmark/benchmark.h>

#include "faultbench/sim/demo.h"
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

}  // namespace
}  // namespace faultbench

BENCHMARK_MAIN();

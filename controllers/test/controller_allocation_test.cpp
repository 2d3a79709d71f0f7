// Update allocates nothing but the returned telemetry vector (one block).
// This binary replaces the global operator new to count allocations.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "faultbench/controllers/controller_registry.h"
#include "test_fixtures.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*size*/) noexcept { std::free(p); }

namespace faultbench {
namespace {

TEST(ControllerAllocation, UpdateAllocatesOnlyTheTelemetryVector) {
  std::mt19937_64 rng(test::TestSeed());
  RobotState state;
  RobotModel model;
  model.O_J_EE = test::RandomJacobian(rng);
  model.mass = test::RandomMass(rng);
  Reference reference;
  reference.force_control = true;
  reference.O_F_d(2) = -15.0;
  for (const std::string& name : BuiltinControllerNames()) {
    std::unique_ptr<Controller> c = MakeController(name, nlohmann::json(), "t");
    c->Reset(state, model);
    for (int i = 0; i < 50; ++i) {
      state.O_T_EE = test::RandomPose(rng, 2.0, 0.5);
      for (int j = 0; j < 7; ++j) state.dq(j) = test::Uniform(rng, -1.0, 1.0);
      const long before = g_allocations.load();
      const Command cmd = c->Update(state, model, reference, 0.001);
      const long during = g_allocations.load() - before;
      ASSERT_EQ(during, 1) << name;
      ASSERT_EQ(cmd.telemetry.size(), c->TelemetryNames().size());
    }
  }
}

}  // namespace
}  // namespace faultbench

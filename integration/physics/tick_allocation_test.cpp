// Heap allocations of one control tick after the first: the model update
// (KdlModel::Compute), the world step (physics substeps, contacts, sensing)
// and a built-in controller's Update. This binary replaces the global
// operator new, and Bullet's allocator (btAlignedAllocSetCustom), to count
// allocations.
#include <LinearMath/btAlignedAllocator.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <new>

#include <gtest/gtest.h>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/sim/demo.h"
#include "faultbench/sim/work_cell.h"
#include "faultbench/sim/world.h"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<long> g_bullet_allocations{0};

void* CountingBulletAlloc(size_t size) {
  g_bullet_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size);
}
void BulletFree(void* p) { std::free(p); }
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

long AllocationsDuring(const std::function<void()>& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}

long BulletAllocationsDuring(const std::function<void()>& f) {
  const long before = g_bullet_allocations.load();
  f();
  return g_bullet_allocations.load() - before;
}

TEST(TickAllocation, ModelUpdateAllocatesNothing) {
  const RobotDescription robot = LoadRobotDescription(DefaultUrdfPath(), "panda_link0");
  KdlModel model(robot, "tcp");
  RobotModel out;
  Vector7 q = ReadyPose();
  model.Compute(q, Vector7::Zero(), &out);
  // The counter works: a vector of the model's size allocates once.
  EXPECT_EQ(AllocationsDuring([] { std::vector<double> v(7); }), 1);
  EXPECT_EQ(AllocationsDuring([&] {
              for (int k = 0; k < 1000; ++k) {
                q(k % 7) += 1e-4;
                model.Compute(q, Vector7::Constant(0.1 * (k % 5)), &out);
              }
            }),
            0);
}

TEST(TickAllocation, WorldStepAllocatesNothingInFreeMotionAndInContact) {
  // Before any Bullet object exists.
  btAlignedAllocSetCustom(CountingBulletAlloc, BulletFree);
  // The demo world: the bit 5 mm above the workbench, pressed onto it with
  // 10 N through Jᵀ, so the steps below have contacts (checked).
  World world(DemoWorldConfig(DemoOptions{}));
  auto press = [&world](double force_n) {
    Vector6 wrench = Vector6::Zero();
    wrench(2) = -force_n;
    return Vector7(world.model().O_J_EE.transpose() * wrench - 2.0 * world.state().dq);
  };
  // Free motion first (no contact yet), then the first contacts: both may
  // grow Bullet's and the world's scratch arrays once.
  for (int k = 0; k < 50; ++k) world.Step(press(0.0));
  ASSERT_TRUE(world.physics().contacts().empty());
  EXPECT_EQ(AllocationsDuring([&] {
              for (int k = 0; k < 200; ++k) world.Step(press(0.0));
            }),
            0);
  for (int k = 0; k < 1000; ++k) world.Step(press(10.0));
  ASSERT_FALSE(world.physics().contacts().empty());
  long bullet = 0;
  EXPECT_EQ(AllocationsDuring([&] {
              bullet = BulletAllocationsDuring([&] {
                for (int k = 0; k < 1000; ++k) world.Step(press(10.0));
              });
            }),
            0);
  EXPECT_FALSE(world.physics().contacts().empty());
  // Inside Bullet: one temporary index array per physics step, from the
  // sorted pair traversal that m_deterministicOverlappingPairs selects
  // (btHashedOverlappingPairCache::processAllOverlappingPairs); the bench
  // keeps that option for determinism. Nothing else.
  EXPECT_EQ(bullet, 1000 * world.config().physics_substeps);
}

TEST(TickAllocation, BuiltinControllersAllocateOnlyTheirTelemetry) {
  // Command::telemetry is a std::vector returned by value (the Controller
  // interface and the plugin ABI): one allocation per Update, nothing else.
  World world(DemoWorldConfig(DemoOptions{}));
  Reference reference;
  reference.O_T_d = world.state().O_T_EE;
  for (const std::string& name : BuiltinControllerNames()) {
    std::unique_ptr<Controller> c = MakeController(name, nlohmann::json(), "t");
    c->Reset(world.state(), world.model());
    c->Update(world.state(), world.model(), reference, 1e-3);
    EXPECT_EQ(AllocationsDuring([&] {
                for (int k = 0; k < 100; ++k) {
                  const Command cmd = c->Update(world.state(), world.model(), reference, 1e-3);
                }
              }),
              100)
        << name;
  }
}

}  // namespace
}  // namespace faultbench

// The case's "model" keys act on the physics of a run (RunCase, the path of
// every suite run), each shown by an oracle computed another way:
// - /model/contact/head/stiffness_n_per_m: while the drill turns the screw
//   the bit rests on the head quasi-statically, so its penetration is F / k
//   (the implicit Kelvin-Voigt contact, one contact point) at the default k
//   and at a changed one;
// - /model/estimator/bandwidth_per_s: once the broken screw comes free the
//   tool touches nothing (the true wrench is exactly zero), so the estimate
//   decays as exp(−K t) from its last value, with the 1/e time 1/K;
// - /model/task/engage_force_n: the drill starts on the first tick whose
//   sensed axial force reaches it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/faults/builtin_faults.h"
#include "faultbench/faults/case_file.h"
#include "faultbench/run/runner.h"

namespace faultbench {
namespace {

// A 20 mm broken shaft: the screw comes free at 5 mm rise, 14.7 mm of free
// fall above the plate top for the bit (5 mm + the 3.7 mm head + the 6 mm
// the arm would have to sink to the plate), so the tool touches nothing for
// well over 0.1 s after the loss.
RunRecord RunBrokenShaft(const nlohmann::json& model) {
  nlohmann::json doc = {
      {"name", "model_params"},
      {"description", "broken shaft, 20 mm short"},
      {"duration_s", 10},
      {"faults",
       {{{"type", "broken_shaft"},
         {"trigger", {{"time_s", 0}}},
         {"params", {{"length_deficit_mm", 20}}}}}}};
  if (!model.is_null()) doc["model"] = model;
  const RunSettings settings;
  const Scenario scenario =
      ParseScenario(doc.dump(), "model_params.json", BuiltinFaults(), settings.cell, settings.task);
  ControllerEntry entry;
  entry.name = "cartesian_impedance";
  entry.strategy = FindBuiltinController(entry.name)->strategy;
  RunRecord r = RunCase(
      scenario, entry,
      [](const std::string& n, const nlohmann::json& p, const std::string& s) {
        return MakeController(n, p, s);
      },
      BuiltinFaults(), settings);
  EXPECT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << r.outcome.message;
  return r;
}

double Col(const Trace& t, size_t row, const char* name) { return t.at(row, t.ColumnIndex(name)); }

struct Penetration {
  double depth_m = 0.0;   // median over the unscrewing ticks
  double force_n = 0.0;   // the head's axial force on the same ticks
  double max_rel_error = 0.0;  // largest |depth·k / F − 1| over them
};

// Penetration of the bit into the head while it turns the screw, on the
// ticks at least 0.2 s after the drill started and before the screw came
// free. The head stood during the tick at the rise of the previous row (the
// cell moves it after the step).
Penetration HeadPenetration(const RunRecord& r, double k_n_per_m) {
  const Trace& t = r.outcome.trace;
  const CellParams cell;
  const double plate_top = cell.plate_size_m.z();
  std::vector<double> depths, forces;
  Penetration p;
  for (size_t row = 1; row < t.num_rows(); ++row) {
    const double time = Col(t, row, "t_s");
    if (!r.events.unscrew_start_s || time < *r.events.unscrew_start_s + 0.2) continue;
    if (Col(t, row, "screw_engaged") != 1.0 || Col(t, row, "screw_free") != 0.0) continue;
    const double head_top = plate_top + Col(t, row - 1, "screw_rise_m") + cell.head_height_m;
    // The tip's height over the tick: mean of its start (this row) and its
    // end (the next row's start).
    if (row + 1 >= t.num_rows()) break;
    const double tcp_z = 0.5 * (Col(t, row, "tcp_z") + Col(t, row + 1, "tcp_z"));
    const double depth = head_top - tcp_z;
    const double force = -Col(t, row, "f_head_z");
    depths.push_back(depth);
    forces.push_back(force);
    p.max_rel_error = std::max(p.max_rel_error, std::abs(depth * k_n_per_m / force - 1.0));
  }
  EXPECT_GT(depths.size(), 1000u);
  if (depths.empty()) return p;
  std::vector<size_t> order(depths.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::nth_element(order.begin(), order.begin() + order.size() / 2, order.end(),
                   [&](size_t a, size_t b) { return depths[a] < depths[b]; });
  p.depth_m = depths[order[order.size() / 2]];
  p.force_n = forces[order[order.size() / 2]];
  return p;
}

TEST(ModelParamsPhysics, HeadStiffnessSetsTheStaticPenetration) {
  const double k_default = CellParams{}.head_contact.stiffness_n_per_m;
  const double k_stiff = 1e5;
  const Penetration soft = HeadPenetration(RunBrokenShaft(nullptr), k_default);
  const Penetration stiff =
      HeadPenetration(RunBrokenShaft({{"contact", {{"head", {{"stiffness_n_per_m", k_stiff}}}}}}), k_stiff);
  std::printf("head penetration: k %.0f N/m: %.4g m at %.4g N (max |d k / F - 1| %.3g); "
              "k %.0f N/m: %.4g m at %.4g N (%.3g)\n",
              k_default, soft.depth_m, soft.force_n, soft.max_rel_error, k_stiff, stiff.depth_m,
              stiff.force_n, stiff.max_rel_error);
  // F / k on every tick (the damping term, c times the relative speed of
  // the rising screw, is within the tolerance).
  EXPECT_LT(soft.max_rel_error, 0.05) << soft.depth_m << " m at " << soft.force_n << " N";
  EXPECT_LT(stiff.max_rel_error, 0.05) << stiff.depth_m << " m at " << stiff.force_n << " N";
  // The key acts: at about the same force the stiffer head is penetrated
  // k_stiff / k_default times less.
  EXPECT_NEAR(soft.force_n, stiff.force_n, 0.1 * soft.force_n);
  EXPECT_NEAR((soft.depth_m / soft.force_n) / (stiff.depth_m / stiff.force_n),
              k_stiff / k_default, 0.05 * k_stiff / k_default);
}

// From the first tick after the screw came free on which the tool touches
// nothing: f_ext_z(n) / f_ext_z(before) = exp(−K n dt), as long as nothing
// is touched; returns the number of ticks to the first ratio ≤ 1/e.
int EstimatorDecayTicks(const RunRecord& r, double k_per_s) {
  const Trace& t = r.outcome.trace;
  size_t free = 0;
  while (free < t.num_rows() && Col(t, free, "screw_free") == 0.0) ++free;
  EXPECT_LT(free, t.num_rows()) << "the screw never came free";
  size_t first = free;
  auto untouched = [&](size_t row) {
    return Col(t, row, "f_tool_x") == 0.0 && Col(t, row, "f_tool_y") == 0.0 &&
           Col(t, row, "f_tool_z") == 0.0;
  };
  while (first < t.num_rows() && !untouched(first)) ++first;
  if (first == 0 || first >= t.num_rows()) return -1;
  const double start = Col(t, first - 1, "f_ext_z");
  EXPECT_GT(start, 5.0);  // the estimate of the axial force before the loss
  int to_1_over_e = -1;
  size_t row = first;
  for (; row < t.num_rows() && untouched(row); ++row) {
    const double n = static_cast<double>(row - first + 1);
    const double ratio = Col(t, row, "f_ext_z") / start;
    EXPECT_NEAR(ratio, std::exp(-k_per_s * n * 1e-3), 1e-9) << "tick " << n;
    if (to_1_over_e < 0 && ratio <= std::exp(-1.0)) to_1_over_e = static_cast<int>(n);
  }
  // Nothing is touched for at least 1.5 time constants.
  EXPECT_GE(static_cast<double>(row - first), 1.5 / (k_per_s * 1e-3));
  return to_1_over_e;
}

TEST(ModelParamsPhysics, EstimatorBandwidthIsTheInverseTimeConstantOfTheStepResponse) {
  // 1/e after 1/K (to the tick): 10 ms at the default 100 1/s, 50 ms at
  // 20 1/s.
  EXPECT_NEAR(EstimatorDecayTicks(RunBrokenShaft(nullptr), 100.0) * 1e-3, 1.0 / 100.0, 1.0001e-3);
  const RunRecord slow = RunBrokenShaft({{"estimator", {{"bandwidth_per_s", 20}}}});
  EXPECT_NEAR(EstimatorDecayTicks(slow, 20.0) * 1e-3, 1.0 / 20.0, 1.0001e-3);
  EXPECT_EQ(slow.model["estimator"]["bandwidth_per_s"], 20.0);
}

TEST(ModelParamsPhysics, EngageForceStartsTheDrill) {
  // A faster approach (10 mm/s instead of 3) reaches either force sooner.
  std::vector<double> starts;
  for (double f_engage : {15.0, 25.0}) {
    const RunRecord r = RunBrokenShaft(
        {{"task", {{"engage_force_n", f_engage}, {"engage_speed_m_per_s", 0.01}}}});
    const Trace& t = r.outcome.trace;
    ASSERT_TRUE(r.events.unscrew_start_s.has_value());
    starts.push_back(*r.events.unscrew_start_s);
    // The task decides on the state at the start of the tick, the row before.
    const size_t row = static_cast<size_t>(std::llround(*r.events.unscrew_start_s / 1e-3));
    ASSERT_GE(row, 2u);
    EXPECT_GE(Col(t, row - 1, "f_ext_z"), f_engage) << f_engage;
    EXPECT_LT(Col(t, row - 2, "f_ext_z"), f_engage) << f_engage;
    EXPECT_EQ(r.model["task"]["engage_force_n"], f_engage);
  }
  // The default engagement (15 N at 3 mm/s) starts the drill at 6.236 s.
  EXPECT_LT(starts[0], 0.5 * 6.236);
  EXPECT_GT(starts[1], starts[0]);
}

}  // namespace
}  // namespace faultbench

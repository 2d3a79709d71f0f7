// End-to-end physics acceptance of the unscrewing suite (issue 4): the
// shipped cases with the built-in controllers, run through the same runner
// the CLI uses. These tests link the built-in controllers and faults; the
// core library itself never does.
#include <gtest/gtest.h>

#include "faultbench/controllers/controller_registry.h"
#include "faultbench/faults/builtin_faults.h"
#include "faultbench/faults/case_file.h"
#include "faultbench/run/runner.h"

namespace faultbench {
namespace {

ControllerEntry Entry(const std::string& name) {
  ControllerEntry e;
  e.name = name;
  e.strategy = FindBuiltinController(name)->strategy;
  return e;
}

RunRecord RunShipped(const std::string& case_name, const std::string& controller,
              int physics_substeps = 2) {
  RunSettings settings;
  settings.physics_substeps = physics_substeps;
  const Scenario scenario = LoadScenario(DefaultCasesDir() / (case_name + ".json"),
                                         BuiltinFaults(), settings.cell, settings.task);
  return RunCase(
      scenario, Entry(controller),
      [](const std::string& n, const nlohmann::json& p, const std::string& s) {
        return MakeController(n, p, s);
      },
      BuiltinFaults(), settings);
}

// Phase the task was in at time t (from the trace).
int PhaseAt(const RunRecord& r, double t) {
  const Trace& trace = r.outcome.trace;
  const size_t time = trace.ColumnIndex("t_s"), phase = trace.ColumnIndex("phase");
  for (size_t row = 0; row < trace.num_rows(); ++row) {
    if (trace.at(row, time) >= t) return static_cast<int>(trace.at(row, phase));
  }
  return -1;
}

TEST(SuiteAcceptance, NominalUnscrewsFullyWithEveryController) {
  const CellParams cell;
  const TaskParams task;
  for (const std::string& c : BuiltinControllerNames()) {
    const RunRecord r = RunShipped("nominal", c);
    ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << c << ": " << r.outcome.message;
    EXPECT_FALSE(r.events.contact_loss_s.has_value()) << c;
    ASSERT_TRUE(r.events.screw_end_s.has_value()) << c;
    // The drill stops at the planned length minus the task's margin; the
    // screw turned all the way there (never cammed out for long).
    EXPECT_NEAR(r.metrics.screw_rise_m, cell.planned_length_m - task.end_margin_m, 2e-4) << c;
    EXPECT_FALSE(r.metrics.screw_free) << c;
    EXPECT_FALSE(r.outcome.violation.has_value()) << c;
  }
}

TEST(SuiteAcceptance, BrokenShaftLosesContactWhenTheShortScrewComesFree) {
  for (const std::string& c : BuiltinControllerNames()) {
    const RunRecord r = RunShipped("broken_shaft", c);
    ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << c << ": " << r.outcome.message;
    ASSERT_TRUE(r.events.contact_loss_s.has_value()) << c;
    EXPECT_TRUE(r.metrics.screw_free) << c;
    // Free after exactly the real length: 25 mm - 10 mm.
    EXPECT_NEAR(r.metrics.screw_rise_m, 0.015, 1e-5) << c;
    // Detected while unscrewing, within 0.1 s of the moment it came free
    // (15 mm at 1.6 mm/s after the drill started).
    EXPECT_EQ(PhaseAt(r, *r.events.contact_loss_s - 0.002), static_cast<int>(TaskPhase::kUnscrew));
    EXPECT_NEAR(*r.events.contact_loss_s, *r.events.unscrew_start_s + 0.015 / 0.0016, 0.1) << c;
  }
}

TEST(SuiteAcceptance, StrippedHeadAndBitSlipShowTheSlipAtTheTriggerRise) {
  for (const std::string& c : BuiltinControllerNames()) {
    const RunRecord stripped = RunShipped("stripped_head", c);
    ASSERT_EQ(stripped.outcome.status, RunOutcome::Status::kCompleted) << c;
    ASSERT_TRUE(stripped.fault_times_s.at(0).has_value()) << c;
    EXPECT_NEAR(stripped.metrics.screw_rise_m, 0.008, 2e-5) << c;  // no turn after stripping
    ASSERT_TRUE(stripped.events.contact_loss_s.has_value()) << c;
    EXPECT_GT(*stripped.events.contact_loss_s, *stripped.fault_times_s[0]) << c;
    EXPECT_LT(*stripped.events.contact_loss_s, *stripped.fault_times_s[0] + 1.0) << c;

    const RunRecord slip = RunShipped("bit_slip", c);
    ASSERT_EQ(slip.outcome.status, RunOutcome::Status::kCompleted) << c;
    EXPECT_NEAR(slip.metrics.screw_rise_m, 0.012, 2e-5) << c;
    ASSERT_TRUE(slip.events.contact_loss_s.has_value()) << c;
    // The bit left the head laterally: its tip is off the screw axis by more
    // than the head radius at the moment of the loss.
    const Trace& t = slip.outcome.trace;
    const size_t time = t.ColumnIndex("t_s");
    double max_offset = 0.0;
    for (size_t row = 0; row < t.num_rows(); ++row) {
      if (t.at(row, time) > *slip.events.contact_loss_s + 0.5) break;
      const double dx = t.at(row, t.ColumnIndex("tcp_x")) - CellParams{}.screw_x_m;
      const double dy = t.at(row, t.ColumnIndex("tcp_y")) - CellParams{}.screw_y_m;
      max_offset = std::max(max_offset, std::hypot(dx, dy));
    }
    EXPECT_GT(max_offset, CellParams{}.head_radius_m) << c;
  }
}

TEST(SuiteAcceptance, HumanPushPushesHoldsAndReleasesInTheInteractionPhase) {
  for (const std::string& c : BuiltinControllerNames()) {
    const RunRecord r = RunShipped("human_push", c);
    ASSERT_EQ(r.outcome.status, RunOutcome::Status::kCompleted) << c << ": " << r.outcome.message;
    ASSERT_TRUE(r.fault_times_s.at(0).has_value());
    EXPECT_NEAR(*r.fault_times_s[0], *r.events.interaction_start_s + 2.0, 1e-9);
    const std::vector<double> hand = r.outcome.trace.Column("hand_phase");
    EXPECT_EQ(hand.back(), 4.0) << c;  // pushed, held, released, done
    ASSERT_TRUE(r.metrics.peak_human_force_n.has_value());
    EXPECT_GT(*r.metrics.peak_human_force_n, 5.0) << c;
    EXPECT_TRUE(r.metrics.impact_force_after_push_n.has_value()) << c;
  }
}

TEST(SuiteAcceptance, PaperClaimEnergyAwareHasTheLowestImpacts) {
  // The paper's robust claim (section V): after the contact loss the
  // energy-aware controller's impact is the lowest of the three, on the true
  // contact force and on the robot's own estimate; after the push it is
  // below the standard impedance controller's.
  const RunRecord imp = RunShipped("paper_protocol", "cartesian_impedance");
  const RunRecord hyb = RunShipped("paper_protocol", "hybrid_force_impedance");
  const RunRecord ea = RunShipped("paper_protocol", "energy_aware_impedance");
  for (const RunRecord* r : {&imp, &hyb, &ea}) {
    ASSERT_EQ(r->outcome.status, RunOutcome::Status::kCompleted) << r->outcome.message;
    ASSERT_TRUE(r->metrics.impact_force_contact_loss_n.has_value());
    ASSERT_TRUE(r->metrics.impact_force_after_push_n.has_value());
  }
  const RunMetrics& i = imp.metrics;
  const RunMetrics& h = hyb.metrics;
  const RunMetrics& e = ea.metrics;
  std::printf("contact loss: impedance %.2f / %.2f N, hybrid %.2f / %.2f N, energy-aware %.2f / "
              "%.2f N (true / estimate)\n",
              *i.impact_force_contact_loss_n, *i.impact_f_ext_contact_loss_n,
              *h.impact_force_contact_loss_n, *h.impact_f_ext_contact_loss_n,
              *e.impact_force_contact_loss_n, *e.impact_f_ext_contact_loss_n);
  std::printf("after push:   impedance %.2f / %.2f N, hybrid %.2f / %.2f N, energy-aware %.2f / "
              "%.2f N\n",
              *i.impact_force_after_push_n, *i.impact_f_ext_after_push_n,
              *h.impact_force_after_push_n, *h.impact_f_ext_after_push_n,
              *e.impact_force_after_push_n, *e.impact_f_ext_after_push_n);
  EXPECT_LT(*e.impact_force_contact_loss_n, *i.impact_force_contact_loss_n);
  EXPECT_LT(*e.impact_force_contact_loss_n, *h.impact_force_contact_loss_n);
  EXPECT_LT(*e.impact_f_ext_contact_loss_n, *i.impact_f_ext_contact_loss_n);
  EXPECT_LT(*e.impact_f_ext_contact_loss_n, *h.impact_f_ext_contact_loss_n);
  EXPECT_LT(*e.impact_force_after_push_n, *i.impact_force_after_push_n);
  EXPECT_LT(*e.impact_f_ext_after_push_n, *i.impact_f_ext_after_push_n);
  // The energy-aware controller keeps its promise on the physics: bench-side
  // kinetic energy plus its spring potential stays at Ē_total = 0.7 J (plus
  // one tick of transient).
  ASSERT_TRUE(e.max_e_total_j.has_value());
  EXPECT_LT(*e.max_e_total_j, 0.7 * 1.01);
}

TEST(SuiteAcceptance, ContactLossImpactDoesNotDependOnThePhysicsStep) {
  // Halving the physics step (2 -> 4 steps per 1 ms tick) moves the impact
  // peak after the contact loss by less than 5 %.
  for (const char* c : {"hybrid_force_impedance", "cartesian_impedance"}) {
    const RunRecord coarse = RunShipped("broken_shaft", c, 2);
    const RunRecord fine = RunShipped("broken_shaft", c, 4);
    const double a = *coarse.metrics.impact_force_contact_loss_n;
    const double b = *fine.metrics.impact_force_contact_loss_n;
    std::printf("%s: impact %.3f N at 0.5 ms, %.3f N at 0.25 ms\n", c, a, b);
    ASSERT_GT(b, 1.0) << c;
    EXPECT_NEAR(a, b, 0.05 * b) << c;
  }
}

}  // namespace
}  // namespace faultbench

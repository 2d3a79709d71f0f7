#include "faultbench/run/runner.h"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <vector>

#include "faultbench/common/error.h"
#include "faultbench/sim/work_cell.h"
#include "faultbench/task/model_params.h"
#include "faultbench/task/signal_fault.h"

namespace faultbench {
namespace {

// The cell, the faults and their trace columns, advanced every tick.
class CellHooks final : public TickHooks {
 public:
  CellHooks(UnscrewingCell& cell, const UnscrewTask& task,
            std::vector<std::unique_ptr<FaultInjector>> faults,
            std::atomic<double>* published_simulated_s = nullptr)
      : cell_(cell), task_(task), faults_(std::move(faults)),
        published_simulated_s_(published_simulated_s), fired_s_(faults_.size()),
        order_(TickOrder(faults_)) {}

  void BeforeStep(const RobotState& state, const Reference& reference) override {
    tick_start_s_ = state.time_s;
    cell_.SetDrillOn(reference.drill_on);
    FaultContext ctx{cell_, task_, state, state.time_s, task_.phase_start_s()};
    ctx.fault_fired_s = &fired_s_;
    ctx.screw_free_s = screw_free_s_;
    for (size_t i : order_) {
      faults_[i]->Tick(ctx);
      fired_s_[i] = faults_[i]->fired_at_s();
    }
  }
  void AfterStep(double dt_s) override {
    cell_.Update(dt_s);
    if (!screw_free_s_ && cell_.screw().free) screw_free_s_ = tick_start_s_ + dt_s;
    if (published_simulated_s_ != nullptr) {
      published_simulated_s_->store(tick_start_s_ + dt_s, std::memory_order_relaxed);
    }
  }
  std::vector<std::string> Columns() const override {
    return {"screw_rise_m",  "screw_engaged", "screw_free",      "head_sound",
            "recess_engaged", "hand_phase",   "expected_rise_m", "contact_lost"};
  }
  void Fill(std::span<double> v) const override {
    const ScrewState& s = cell_.screw();
    v[0] = s.rise_m;
    v[1] = s.engaged ? 1.0 : 0.0;
    v[2] = s.free ? 1.0 : 0.0;
    v[3] = s.head_sound ? 1.0 : 0.0;
    v[4] = cell_.recess_engaged() ? 1.0 : 0.0;
    v[5] = HandPhaseValue(cell_.hand_phase());
    v[6] = task_.expected_rise_m();
    v[7] = task_.events().contact_loss_s ? 1.0 : 0.0;
  }
  const std::vector<std::unique_ptr<FaultInjector>>& faults() const { return faults_; }
  /// When the screw came out of its thread (end of that tick), s.
  const std::optional<double>& screw_free_s() const { return screw_free_s_; }

  /// The order the faults tick in: the case's order, except that a fault
  /// waiting for another (after_fault) ticks after it, so that a delay of 0
  /// fires in the same tick (stable: without such triggers, the case order).
  static std::vector<size_t> TickOrder(const std::vector<std::unique_ptr<FaultInjector>>& faults) {
    std::vector<size_t> order;
    std::vector<bool> placed(faults.size(), false);
    while (order.size() < faults.size()) {
      const size_t before = order.size();
      for (size_t i = 0; i < faults.size(); ++i) {
        if (placed[i]) continue;
        const Trigger& t = faults[i]->trigger();
        const bool waits = t.kind == Trigger::Kind::kAfterFault && t.fault_index >= 0 &&
                           static_cast<size_t>(t.fault_index) < faults.size() &&
                           !placed[static_cast<size_t>(t.fault_index)];
        if (waits) continue;
        placed[i] = true;
        order.push_back(i);
        break;  // restart from the lowest index
      }
      FB_CHECK(order.size() > before, "fault triggers wait for each other in a cycle (the case loader rejects that)");
    }
    return order;
  }

 private:
  UnscrewingCell& cell_;
  const UnscrewTask& task_;
  std::vector<std::unique_ptr<FaultInjector>> faults_;
  std::atomic<double>* published_simulated_s_;
  double tick_start_s_ = 0.0;
  std::vector<std::optional<double>> fired_s_;
  std::vector<size_t> order_;
  std::optional<double> screw_free_s_;
};

double Norm3(const Trace& t, size_t row, size_t x) {
  return std::sqrt(t.at(row, x) * t.at(row, x) + t.at(row, x + 1) * t.at(row, x + 1) +
                   t.at(row, x + 2) * t.at(row, x + 2));
}

// Peak of the true force on what the tool can strike — plate, bench, head
// and, where the case has one, the body part resting on the plate
// (hand_plate: a falling bit lands on it first) — and of |f_ext| from the
// first tick at or after `from` that touches one of them, up to (not
// including) `until` (a bit that slips off a head may land on it again,
// which is an impact on the product). Both are 0 when the tool touches none
// of them: the event (loss, release) happened and nothing was hit. The
// estimate's window also starts at the touch, so the decaying estimate of
// the force before the loss is not counted as an impact.
void ImpactPeaks(const Trace& t, size_t from, size_t until, std::optional<double>* force,
                 std::optional<double>* estimate) {
  std::vector<size_t> struck = {t.ColumnIndex("f_plate_peak"), t.ColumnIndex("f_bench_peak"),
                                t.ColumnIndex("f_head_peak")};
  if (t.HasColumn("f_hand_plate_peak")) struck.push_back(t.ColumnIndex("f_hand_plate_peak"));
  const size_t f_ext = t.ColumnIndex("f_ext_x");
  constexpr double kTouch_n = 0.1;
  auto contact = [&](size_t r) {
    double m = 0.0;
    for (size_t c : struck) m = std::max(m, t.at(r, c));
    return m;
  };
  size_t start = from;
  while (start < until && contact(start) < kTouch_n) ++start;
  *force = 0.0;
  *estimate = 0.0;
  if (start >= until) return;
  double peak = 0.0, peak_estimate = 0.0;
  for (size_t r = start; r < until; ++r) {
    peak = std::max(peak, contact(r));
    peak_estimate = std::max(peak_estimate, Norm3(t, r, f_ext));
  }
  *force = peak;
  *estimate = peak_estimate;
}

std::optional<double> ColumnMax(const Trace& t, const char* name) {
  if (!t.HasColumn(name) || t.num_rows() == 0) return std::nullopt;
  double m = -INFINITY;
  for (double v : t.Column(name)) m = std::max(m, v);
  return m;
}

std::optional<double> ColumnMin(const Trace& t, const char* name) {
  if (!t.HasColumn(name) || t.num_rows() == 0) return std::nullopt;
  double m = INFINITY;
  for (double v : t.Column(name)) m = std::min(m, v);
  return m;
}

}  // namespace

RunMetrics ComputeMetrics(const Trace& t, const TaskEvents& events) {
  RunMetrics m;
  const size_t rows = t.num_rows();
  if (rows == 0) return m;
  const size_t time = t.ColumnIndex("t_s"), hand = t.ColumnIndex("hand_phase");
  auto row_at = [&](double time_s) {
    size_t r = 0;
    while (r < rows && t.at(r, time) < time_s) ++r;
    return r;
  };
  size_t push_start = rows, release = rows;
  for (size_t r = 0; r < rows; ++r) {
    if (push_start == rows && t.at(r, hand) >= HandPhaseValue(HandPhase::kPushing)) push_start = r;
    if (release == rows && t.at(r, hand) >= HandPhaseValue(HandPhase::kReleasing)) release = r;
  }
  m.contact_loss_time_s = events.contact_loss_s;
  if (events.contact_loss_s) {
    const size_t from = row_at(*events.contact_loss_s);
    ImpactPeaks(t, from, std::max(from, push_start), &m.impact_force_contact_loss_n,
                &m.impact_f_ext_contact_loss_n);
  }
  if (release < rows) {
    ImpactPeaks(t, release, rows, &m.impact_force_after_push_n, &m.impact_f_ext_after_push_n);
  }
  if (push_start < rows) m.peak_human_force_n = ColumnMax(t, "f_human_peak");
  const size_t f_ext = t.ColumnIndex("f_ext_x");
  for (size_t r = 0; r < rows; ++r) m.peak_f_ext_n = std::max(m.peak_f_ext_n, Norm3(t, r, f_ext));
  if (t.HasColumn("ctl_u_spring_j")) {
    const size_t kin = t.ColumnIndex("e_kin_j"), u = t.ColumnIndex("ctl_u_spring_j");
    // Same instant for both terms: the kinetic energy at the start of tick r
    // (end of tick r-1; the run starts at rest) and the potential the
    // controller reports for tick r.
    double e = -INFINITY;
    for (size_t r = 0; r < rows; ++r) {
      e = std::max(e, (r == 0 ? 0.0 : t.at(r - 1, kin)) + t.at(r, u));
    }
    m.max_e_total_j = e;
  }
  m.max_e_total_reported_j = ColumnMax(t, "ctl_e_total_j");
  m.controller_work_j = t.at(rows - 1, t.ColumnIndex("w_ctrl_j"));
  m.min_tank_energy_j = ColumnMin(t, "ctl_e_tank_j");
  m.max_tank_energy_j = ColumnMax(t, "ctl_e_tank_j");
  m.screw_rise_m = t.at(rows - 1, t.ColumnIndex("screw_rise_m"));
  m.screw_free = t.at(rows - 1, t.ColumnIndex("screw_free")) > 0.5;
  return m;
}

std::vector<EventRecord> ComputeEventRecords(const Trace& t, const TaskEvents& events,
                                             const std::vector<RunFault>& faults,
                                             const std::vector<std::optional<double>>& fault_times_s,
                                             const std::optional<double>& screw_free_s) {
  FB_CHECK(faults.size() == fault_times_s.size(),
           "ComputeEventRecords: " << faults.size() << " faults, " << fault_times_s.size() << " fire times");
  std::vector<EventRecord> out;
  const size_t rows = t.num_rows();
  if (rows == 0) return out;
  const size_t time = t.ColumnIndex("t_s");
  auto add = [&out](const std::string& kind, const std::string& name, double time_s) {
    EventRecord e;
    e.kind = kind;
    e.name = name;
    e.time_s = time_s;
    out.push_back(e);
    return &out.back();
  };
  for (size_t i = 0; i < faults.size(); ++i) {
    if (!fault_times_s[i]) continue;
    EventRecord* e = add("fault", faults[i].type, *fault_times_s[i]);
    e->label = faults[i].label;
    e->fault_index = static_cast<int>(i);
  }
  const std::pair<const char*, const std::optional<double>*> task[] = {
      {"contact_loss", &events.contact_loss_s},
      {"screw_end", &events.screw_end_s},
      {"release", &events.release_s},
      {"interaction_start", &events.interaction_start_s}};
  for (const auto& [name, at] : task) {
    if (*at) add("task", name, **at);
  }
  if (screw_free_s) add("cell", "screw_free", *screw_free_s);
  if (t.HasColumn("hand_phase")) {
    const size_t hand = t.ColumnIndex("hand_phase");
    double previous = HandPhaseValue(HandPhase::kIdle);
    for (size_t r = 0; r < rows; ++r) {
      const double phase = t.at(r, hand);
      if (phase != previous) {
        if (phase == HandPhaseValue(HandPhase::kPushing)) add("hand", "push_start", t.at(r, time));
        if (phase == HandPhaseValue(HandPhase::kReleasing)) add("hand", "push_end", t.at(r, time));
      }
      previous = phase;
    }
  }
  // Time order; at one time the order of the lists above.
  std::stable_sort(out.begin(), out.end(),
                   [](const EventRecord& a, const EventRecord& b) { return a.time_s < b.time_s; });
  auto row_at = [&](double time_s) {
    size_t r = 0;
    while (r < rows && t.at(r, time) < time_s) ++r;
    return r;
  };
  const bool human = t.HasColumn("f_human_peak");
  const size_t f_human = human ? t.ColumnIndex("f_human_peak") : 0;
  for (size_t i = 0; i < out.size(); ++i) {
    EventRecord& e = out[i];
    size_t next = i + 1;
    while (next < out.size() && out[next].time_s <= e.time_s) ++next;
    if (next < out.size()) e.until_s = out[next].time_s;
    const size_t from = row_at(e.time_s);
    const size_t until = e.until_s ? row_at(*e.until_s) : rows;
    std::optional<double> force, estimate;
    ImpactPeaks(t, from, until, &force, &estimate);
    e.impact_force_n = *force;
    e.impact_f_ext_n = *estimate;
    if (human) {
      double peak = 0.0;
      for (size_t r = from; r < until; ++r) peak = std::max(peak, t.at(r, f_human));
      e.peak_human_force_n = peak;
    }
  }
  return out;
}

CellParams CellForScenario(const CellParams& cell, const Scenario& scenario, const IsoTable& iso) {
  CellParams out = cell;
  for (const RegionAssignment& region : scenario.regions) {
    const BodyAreaLimits& area = iso.Area(region.area_number);
    const BodyMechanics body{area.area_number, area.effective_mass_kg,
                             area.spring_constant_n_per_m};
    if (region.channel == "human") out.hand_body = body;
    if (region.channel == "hand_plate") {
      // The body part resting on the plate exists (channel hand_plate) only
      // in a case that gives it a body region; the loader requires a
      // hand_on_plate fault there to place it.
      out.plate_hand.enabled = true;
      out.plate_hand.body = body;
    }
  }
  return out;
}

std::vector<std::string> RunTraceColumns(const Controller& controller,
                                         const RunSettings& settings) {
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.physics_substeps = settings.physics_substeps;
  config.control_dt_s = settings.control_dt_s;
  config.boxes = {Workbench()};
  config.q_initial = ReadyPose();  // any valid pose: nothing is stepped
  World world(config);
  UnscrewingCell cell(world, settings.cell);
  UnscrewTask task(cell, settings.task, cell.SeatedTcpPose(), config.control_dt_s);
  const CellHooks hooks(cell, task, {});
  return TraceColumns(world, controller, &hooks);
}

RunRecord RunCase(const Scenario& scenario, const ControllerEntry& entry,
                  const ControllerFactory& make_controller, const FaultRegistry& registry,
                  const RunSettings& settings) {
  RunRecord record;
  record.case_name = scenario.name;
  record.controller = entry.name;
  // Everything that can be bad input is built before the first tick.
  nlohmann::json params = entry.params;
  if (auto it = scenario.controller_overrides.find(entry.name);
      it != scenario.controller_overrides.end()) {
    params.merge_patch(it->second);
  }
  std::unique_ptr<Controller> controller =
      make_controller(entry.name, params, scenario.source.string() + ": /controller_overrides/" +
                                              entry.name);
  std::vector<std::unique_ptr<FaultInjector>> faults;
  for (const FaultSpec& spec : scenario.faults) {
    faults.push_back(registry.Create(spec, scenario.source.string() + ": " + spec.pointer));
  }

  const auto start = std::chrono::steady_clock::now();
  WorldConfig config;
  config.urdf_path = DefaultUrdfPath();
  config.physics_substeps = settings.physics_substeps;
  config.control_dt_s = settings.control_dt_s;
  config.boxes = {Workbench()};
  // The case's modelling parameters over the bench's values (the body
  // mechanics of its regions first, so that /model/contact/hand/* overrides
  // them).
  CellParams cell_params =
      CellForScenario(settings.cell, scenario, IsoTable::Shared(settings.iso_table));
  // The case's screw and plate (none given: the bench's, untouched).
  ApplyCellVariant(scenario.cell, cell_params);
  record.cell = EffectiveCellJson(scenario.cell);
  TaskParams task_params = settings.task;
  task_params.strategy = entry.strategy;
  ApplyModelParams(scenario.model, {config, cell_params, task_params});
  record.model = EffectiveModelJson({config, cell_params, task_params}, scenario);
  // Faults that are properties of the run from its start (payload_mismatch).
  for (const auto& fault : faults) fault->ConfigureRun(config, cell_params);
  // Start with the bit seated in the head at zero force; the URDF is loaded once.
  RobotDescription robot = LoadRobotDescription(config.urdf_path, config.base_link);
  config.q_initial = StartJointPositions(
      robot, config.tcp_frame,
      BitDownPose(cell_params.screw_x_m, cell_params.screw_y_m,
                  kWorkbenchTopZ_m + cell_params.plate_size_m.z() + cell_params.head_height_m));
  World world(config, std::move(robot));
  UnscrewingCell cell(world, cell_params);
  UnscrewTask task(cell, task_params, cell.SeatedTcpPose(), config.control_dt_s);
  CellHooks hooks(cell, task, std::move(faults), settings.published_simulated_s);
  // The signal path exists only for a case with sensor or timing faults.
  std::optional<SignalStage> signals;
  if (std::vector<SignalFault*> s = SignalFaults(hooks.faults()); !s.empty()) {
    signals.emplace(std::move(s), config.control_dt_s,
                    static_cast<int>(config.communication_reflex_ticks));
  }
  record.outcome = RunClosedLoop(world, *controller, task, scenario.duration_s, &hooks,
                                 signals ? &*signals : nullptr);
  record.events = task.events();
  for (const auto& fault : hooks.faults()) record.fault_times_s.push_back(fault->fired_at_s());
  for (const FaultSpec& spec : scenario.faults) record.faults.push_back({spec.type, spec.pointer, spec.label});
  record.screw_free_s = hooks.screw_free_s();
  record.metrics = ComputeMetrics(record.outcome.trace, record.events);
  record.event_records = ComputeEventRecords(record.outcome.trace, record.events, record.faults,
                                             record.fault_times_s, record.screw_free_s);
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

}  // namespace faultbench

// One run of the suite: a case (Scenario) with one controller in a fresh
// unscrewing work cell; returns the trace, the task's events and the
// metrics that verdicts read.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "faultbench/controller.h"
#include "faultbench/run_loop.h"
#include "faultbench/scenario.h"
#include "faultbench/unscrew_task.h"

namespace faultbench {

/// Builds a controller: (built-in name or plugin path, parameters, source
/// label for messages). Throws InputError for an unknown name or bad params.
using ControllerFactory = std::function<std::unique_ptr<Controller>(
    const std::string& name, const nlohmann::json& params, const std::string& source)>;

/// The controller of a run and how the task engages with it.
struct ControllerEntry {
  std::string name;
  /// Parameters (merged with the case's overrides for this controller).
  nlohmann::json params = nlohmann::json::object();
  EngageStrategy strategy = EngageStrategy::kPoseOffset;
};

/// Bench settings of a run (not part of the case).
struct RunSettings {
  int physics_substeps = 2;
  CellParams cell;
  TaskParams task;
};

/// Metrics of a run; empty where the run has no such event. Units in names.
struct RunMetrics {
  /// Peak true contact force on plate, bench or screw head after a contact
  /// loss (from the first touch after the loss until a push starts or the run
  /// ends), N; 0 if the tool touched none after the loss, empty without one.
  std::optional<double> impact_force_contact_loss_n;
  /// Peak true contact force on plate, bench or head after the push is
  /// released (from the first touch after the release), N; 0 if nothing is
  /// touched, empty without a push.
  std::optional<double> impact_force_after_push_n;
  /// The same two impacts on the robot's estimate |f_ext|, N.
  std::optional<double> impact_f_ext_contact_loss_n;
  std::optional<double> impact_f_ext_after_push_n;
  /// Peak force on the human hand, N.
  std::optional<double> peak_human_force_n;
  /// Peak |f_ext| estimate over the run, N.
  double peak_f_ext_n = 0.0;
  /// Max of bench-side kinetic energy (at the start of each tick) plus the
  /// controller's reported spring potential for that tick, J; and the max of
  /// the controller's own E_total, J.
  std::optional<double> max_e_total_j;
  std::optional<double> max_e_total_reported_j;
  /// Work of the controller's torque over the run, from the physics, J.
  double controller_work_j = 0.0;
  /// Tank energy bounds as reported by a tank controller, J.
  std::optional<double> min_tank_energy_j, max_tank_energy_j;
  /// Time of the detected contact loss, s.
  std::optional<double> contact_loss_time_s;
  /// How far the screw rose, m; whether it came free.
  double screw_rise_m = 0.0;
  bool screw_free = false;
};

/// Everything one run produced.
struct RunRecord {
  std::string case_name;
  std::string controller;
  RunOutcome outcome;
  TaskEvents events;
  RunMetrics metrics;
  /// Times each fault fired (same order as the case's faults).
  std::vector<std::optional<double>> fault_times_s;
  double wall_s = 0.0;
};

/// Runs one case with one controller. Bad input (controller name, params,
/// fault params) throws InputError before anything runs; failures during
/// the run end it with an `error` status in the record instead.
RunRecord RunCase(const Scenario& scenario, const ControllerEntry& controller,
                  const ControllerFactory& make_controller, const FaultRegistry& faults,
                  const RunSettings& settings);

/// Computes the metrics from a run's trace and events.
RunMetrics ComputeMetrics(const Trace& trace, const TaskEvents& events);

/// The metrics as JSON (null where empty).
nlohmann::json MetricsToJson(const RunMetrics& metrics);

}  // namespace faultbench

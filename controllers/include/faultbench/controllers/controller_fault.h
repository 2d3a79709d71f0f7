// The run-time failure of a controller (non-finite input or output), and the
// finiteness checks every controller in this folder applies.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "faultbench/common/types.h"
#include "faultbench/model/controller.h"
#include "faultbench/model/reference.h"
#include "faultbench/model/robot_model.h"
#include "faultbench/model/robot_state.h"

namespace faultbench {

/// A controller produced, or was handed, a non-finite number. The message
/// names the controller, the quantity (e.g. "tau_nm[3]") and the tick time.
/// The bench ends the run with an `error` verdict.
class ControllerFault : public std::runtime_error {
 public:
  explicit ControllerFault(const std::string& message) : std::runtime_error(message) {}
};

/// Throws ControllerFault naming the first non-finite entry of the state,
/// model or reference (e.g. "state.dq[2] = nan"), or a dt_s that is not a
/// finite positive number. Allocates only when throwing. model.coriolis is
/// checked only if `reads_coriolis` (a controller that does not read it gets
/// NaN there: Controller::ReadsCoriolis).
void CheckFiniteInputs(std::string_view controller, const RobotState& state,
                       const RobotModel& model, const Reference& reference,
                       double dt_s, bool reads_coriolis = true);

/// Throws ControllerFault if an intermediate value (finite inputs can still
/// overflow) is not finite: "<controller>: non-finite <name> = <value> at t =
/// <time_s> s".
void CheckFiniteValue(std::string_view controller, const char* name, double value,
                      double time_s);

/// Throws ControllerFault if a telemetry value is not finite, naming it by
/// controller.TelemetryNames() (called only when throwing):
/// "<Name()>: non-finite telemetry <name> = <value> at t = <time_s> s".
void CheckFiniteTelemetry(const Controller& controller, const std::vector<double>& telemetry,
                          double time_s);

/// Throws ControllerFault if a torque is not finite: "<controller>: non-finite
/// torque tau_nm[<joint>] = <value> at t = <time_s> s".
void CheckFiniteTorque(std::string_view controller, const Vector7& tau_nm, double time_s);

}  // namespace faultbench

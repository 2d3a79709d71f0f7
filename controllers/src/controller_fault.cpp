#include "faultbench/controllers/controller_fault.h"

#include <cmath>
#include <sstream>

namespace faultbench {
namespace {

template <typename Derived>
void CheckBlock(std::string_view controller, const char* name,
                const Eigen::MatrixBase<Derived>& m, double time_s) {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const double v = m.reshaped()(i);
    if (!std::isfinite(v)) {
      std::ostringstream out;
      out << controller << ": non-finite input " << name << "[" << i << "] = " << v
          << " at t = " << time_s << " s";
      throw ControllerFault(out.str());
    }
  }
}

}  // namespace

void CheckFiniteInputs(std::string_view controller, const RobotState& state,
                       const RobotModel& model, const Reference& reference,
                       double dt_s, bool reads_coriolis) {
  const double t = state.time_s;
  if (!std::isfinite(t)) {
    std::ostringstream out;
    out << controller << ": non-finite input state.time_s = " << t;
    throw ControllerFault(out.str());
  }
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    std::ostringstream out;
    out << controller << ": control period dt_s = " << dt_s << " at t = " << t
        << " s: must be a finite positive number";
    throw ControllerFault(out.str());
  }
  CheckBlock(controller, "state.q", state.q, t);
  CheckBlock(controller, "state.dq", state.dq, t);
  CheckBlock(controller, "state.tau_j", state.tau_j, t);
  CheckBlock(controller, "state.O_T_EE", state.O_T_EE.matrix(), t);
  CheckBlock(controller, "state.O_F_ext", state.O_F_ext, t);
  CheckBlock(controller, "model.O_T_EE", model.O_T_EE.matrix(), t);
  CheckBlock(controller, "model.O_J_EE", model.O_J_EE, t);
  CheckBlock(controller, "model.mass", model.mass, t);
  if (reads_coriolis) CheckBlock(controller, "model.coriolis", model.coriolis, t);
  CheckBlock(controller, "model.gravity", model.gravity, t);
  CheckBlock(controller, "reference.O_T_d", reference.O_T_d.matrix(), t);
  CheckBlock(controller, "reference.O_F_d", reference.O_F_d, t);
}

void CheckFiniteValue(std::string_view controller, const char* name, double value,
                      double time_s) {
  if (std::isfinite(value)) return;
  std::ostringstream out;
  out << controller << ": non-finite " << name << " = " << value << " at t = " << time_s << " s";
  throw ControllerFault(out.str());
}

void CheckFiniteTelemetry(const Controller& controller, const std::vector<double>& telemetry,
                          double time_s) {
  for (std::size_t i = 0; i < telemetry.size(); ++i) {
    if (std::isfinite(telemetry[i])) continue;
    const std::vector<std::string> names = controller.TelemetryNames();
    std::ostringstream out;
    out << controller.Name() << ": non-finite telemetry "
        << (i < names.size() ? names[i] : std::to_string(i)) << " = " << telemetry[i]
        << " at t = " << time_s << " s";
    throw ControllerFault(out.str());
  }
}

void CheckFiniteTorque(std::string_view controller, const Vector7& tau_nm, double time_s) {
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(tau_nm(i))) {
      std::ostringstream out;
      out << controller << ": non-finite torque tau_nm[" << i << "] = " << tau_nm(i)
          << " at t = " << time_s << " s";
      throw ControllerFault(out.str());
    }
  }
}

}  // namespace faultbench

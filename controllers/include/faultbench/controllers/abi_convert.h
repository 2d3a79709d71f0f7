// Exact (bit-preserving) conversion between faultbench's C++ input types and
// the C ABI structs of controller_abi.h. Used by the loader and by plugins
// built with plugin_export.h, so both sides convert the same way.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <cstring>
#include <string>

#include <Eigen/Core>

#include "faultbench/common/controller_promises.h"
#include "faultbench/controllers/controller_abi.h"
#include "faultbench/model/reference.h"

// The SDK's phase numbers are the bench's TaskPhase values.
static_assert(FB_PHASE_HOLD == static_cast<int>(faultbench::TaskPhase::kHold));
static_assert(FB_PHASE_ENGAGE == static_cast<int>(faultbench::TaskPhase::kEngage));
static_assert(FB_PHASE_UNSCREW == static_cast<int>(faultbench::TaskPhase::kUnscrew));
static_assert(FB_PHASE_RELEASE == static_cast<int>(faultbench::TaskPhase::kRelease));
static_assert(FB_PHASE_INTERACTION == static_cast<int>(faultbench::TaskPhase::kInteraction));
#include "faultbench/model/robot_model.h"
#include "faultbench/model/robot_state.h"

namespace faultbench::abi {

template <typename Derived>
inline void Write(const Eigen::MatrixBase<Derived>& m, double* out) {
  using Plain = Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime>;
  Eigen::Map<Plain> target(out);
  target = m;
}

template <typename Matrix>
inline void Read(const double* in, Matrix& m) {
  m = Eigen::Map<const Matrix>(in);
}

inline void Read(const double* in, Eigen::Isometry3d& T) {
  T.matrix() = Eigen::Map<const Eigen::Matrix4d>(in);
}

inline fb_robot_state ToAbi(const RobotState& s) {
  fb_robot_state out{};
  out.abi_version = FB_CONTROLLER_ABI_VERSION;
  out.time_s = s.time_s;
  Write(s.q, out.q);
  Write(s.dq, out.dq);
  Write(s.tau_j, out.tau_j);
  Write(s.O_T_EE.matrix(), out.O_T_EE);
  Write(s.O_F_ext, out.O_F_ext);
  return out;
}

inline RobotState FromAbi(const fb_robot_state& s) {
  RobotState out;
  out.time_s = s.time_s;
  Read(s.q, out.q);
  Read(s.dq, out.dq);
  Read(s.tau_j, out.tau_j);
  Read(s.O_T_EE, out.O_T_EE);
  Read(s.O_F_ext, out.O_F_ext);
  return out;
}

inline fb_robot_model ToAbi(const RobotModel& m) {
  fb_robot_model out{};
  out.abi_version = FB_CONTROLLER_ABI_VERSION;
  Write(m.O_T_EE.matrix(), out.O_T_EE);
  Write(m.O_J_EE, out.O_J_EE);
  Write(m.mass, out.mass);
  Write(m.coriolis, out.coriolis);
  Write(m.gravity, out.gravity);
  return out;
}

inline RobotModel FromAbi(const fb_robot_model& m) {
  RobotModel out;
  Read(m.O_T_EE, out.O_T_EE);
  Read(m.O_J_EE, out.O_J_EE);
  Read(m.mass, out.mass);
  Read(m.coriolis, out.coriolis);
  Read(m.gravity, out.gravity);
  return out;
}

inline fb_reference ToAbi(const Reference& r) {
  fb_reference out{};
  out.abi_version = FB_CONTROLLER_ABI_VERSION;
  Write(r.O_T_d.matrix(), out.O_T_d);
  Write(r.O_F_d, out.O_F_d);
  out.force_control = r.force_control ? 1 : 0;
  out.drill_on = r.drill_on ? 1 : 0;
  out.phase = static_cast<int32_t>(r.phase);
  return out;
}

inline Reference FromAbi(const fb_reference& r) {
  Reference out;
  Read(r.O_T_d, out.O_T_d);
  Read(r.O_F_d, out.O_F_d);
  out.force_control = r.force_control != 0;
  out.drill_on = r.drill_on != 0;
  out.phase = static_cast<TaskPhase>(r.phase);
  return out;
}

/// Writes `p` into the bench's struct (plugin side): at most
/// out->struct_size bytes, version FB_CONTROLLER_PROMISES_VERSION, a
/// `declared` bit per filled field. Throws std::runtime_error if the bench's
/// struct is smaller than this version's.
inline void WritePromises(const ControllerPromises& p, fb_promises* out) {
  if (out == nullptr || out->struct_size < offsetof(fb_promises, reserved2)) {
    throw std::runtime_error("fb_controller_promises: the bench's struct_size " +
                             std::to_string(out == nullptr ? 0u : out->struct_size) +
                             " is smaller than version " +
                             std::to_string(FB_CONTROLLER_PROMISES_VERSION) + "'s");
  }
  fb_promises v = {};
  v.struct_size = out->struct_size;
  v.version = FB_CONTROLLER_PROMISES_VERSION;
  const auto put = [&v](const std::optional<double>& value, uint32_t bit, double* field) {
    if (value) {
      *field = *value;
      v.declared |= bit;
    }
  };
  put(p.max_e_total_j, FB_PROMISE_MAX_E_TOTAL, &v.max_e_total_j);
  put(p.max_power_w, FB_PROMISE_MAX_POWER, &v.max_power_w);
  put(p.tank_min_j, FB_PROMISE_TANK_MIN, &v.tank_min_j);
  put(p.tank_max_j, FB_PROMISE_TANK_MAX, &v.tank_max_j);
  put(p.tank_initial_j, FB_PROMISE_PASSIVITY, &v.tank_initial_j);
  if (p.stiffness_translational_n_per_m && p.stiffness_rotational_nm_per_rad) {
    v.stiffness_translational_n_per_m = *p.stiffness_translational_n_per_m;
    v.stiffness_rotational_nm_per_rad = *p.stiffness_rotational_nm_per_rad;
    v.declared |= FB_PROMISE_STIFFNESS;
  }
  put(p.tank_power_min_w, FB_PROMISE_TANK_POWER_MIN, &v.tank_power_min_w);
  if (p.tank_powers_all) v.declared |= FB_PROMISE_TANK_POWERS_ALL;
  std::memcpy(out, &v, std::min<size_t>(out->struct_size, sizeof v));
}

/// Copies `message` (truncated) with a terminating NUL into error[error_size].
inline void WriteMessage(const std::string& message, char* error, size_t error_size) {
  if (error == nullptr || error_size == 0) return;
  const size_t n = std::min(message.size(), error_size - 1);
  std::memcpy(error, message.data(), n);
  error[n] = '\0';
}

}  // namespace faultbench::abi

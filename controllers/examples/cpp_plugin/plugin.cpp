// A Cartesian impedance controller as a faultbench plugin in C++, on the
// plugin SDK's C++ layer (faultbench/sdk/plugin.h), with Eigen for the
// algebra and nlohmann-json for its parameters (the repository's own
// choices; the SDK needs neither).
//
//   f = -k_t (x - x_d),  m = R (-k_r vee(as(R_d^T R))),  tau = J^T [f; m] - b dq,
//
// each torque's change limited to 999 N·m/s (the Panda stops at 1000 N·m/s).
// Parameters (JSON object, every key optional; unknown keys are errors):
//   stiffness_translational_n_per_m  k_t in (0, 5000], default 900
//   stiffness_rotational_n_m_per_rad k_r in (0, 300], default 40
//   joint_damping_n_m_s_per_rad      b in [0, 100], default 5
// Promises: the spring's stiffness (the bench computes its potential).
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "faultbench/sdk/plugin.h"

namespace {

double Read(const nlohmann::json& params, const char* key, double fallback, double low,
            bool low_open, double high, const std::string& source) {
  if (!params.contains(key)) return fallback;
  const nlohmann::json& v = params.at(key);
  if (!v.is_number()) {
    throw std::invalid_argument(source + ": /" + key + " = " + v.dump() + ": must be a number");
  }
  const double x = v.get<double>();
  if (!std::isfinite(x) || (low_open ? x <= low : x < low) || x > high) {
    throw std::invalid_argument(source + ": /" + key + " = " + v.dump() + ": allowed " +
                                (low_open ? "(" : "[") + std::to_string(low) + ", " +
                                std::to_string(high) + "]");
  }
  return x;
}

class CppImpedance final : public faultbench::sdk::Controller {
 public:
  CppImpedance(const std::string& params_json, const std::string& source) : limiter_(999.0) {
    nlohmann::json p;
    try {
      p = nlohmann::json::parse(params_json);
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(source + ": parameters are not valid JSON: " + e.what());
    }
    if (p.is_null()) p = nlohmann::json::object();
    if (!p.is_object()) throw std::invalid_argument(source + ": parameters must be an object");
    for (const auto& [key, value] : p.items()) {
      if (key != "stiffness_translational_n_per_m" && key != "stiffness_rotational_n_m_per_rad" &&
          key != "joint_damping_n_m_s_per_rad") {
        throw std::invalid_argument(source + ": /" + key + ": unknown parameter");
      }
    }
    k_t_ = Read(p, "stiffness_translational_n_per_m", 900.0, 0.0, true, 5000.0, source);
    k_r_ = Read(p, "stiffness_rotational_n_m_per_rad", 40.0, 0.0, true, 300.0, source);
    b_ = Read(p, "joint_damping_n_m_s_per_rad", 5.0, 0.0, false, 100.0, source);
  }

  std::vector<std::string> TelemetryNames() const override {
    return {"u_spring_j", "torque_rate_saturated"};
  }

  void Reset(const fb_robot_state&, const fb_robot_model&) override { limiter_.Reset(); }

  void Update(const fb_robot_state& s, const fb_robot_model& m, const fb_reference& r,
              double dt_s, double tau_nm[7], double* telemetry) override {
    using Pose = Eigen::Map<const Eigen::Matrix4d>;
    const Pose T(s.O_T_EE), T_d(r.O_T_d);
    const Eigen::Map<const Eigen::Matrix<double, 6, 7>> J(m.O_J_EE);
    const Eigen::Map<const Eigen::Matrix<double, 7, 1>> dq(s.dq);
    const Eigen::Vector3d dx = T.block<3, 1>(0, 3) - T_d.block<3, 1>(0, 3);
    const Eigen::Matrix3d R = T.block<3, 3>(0, 0);
    const Eigen::Matrix3d R_e = T_d.block<3, 3>(0, 0).transpose() * R;
    const Eigen::Vector3d vee(0.5 * (R_e(2, 1) - R_e(1, 2)), 0.5 * (R_e(0, 2) - R_e(2, 0)),
                              0.5 * (R_e(1, 0) - R_e(0, 1)));
    Eigen::Matrix<double, 6, 1> wrench;
    wrench.head<3>() = -k_t_ * dx;
    wrench.tail<3>() = R * (-k_r_ * vee);
    const Eigen::Matrix<double, 7, 1> tau = J.transpose() * wrench - b_ * dq;
    for (int i = 0; i < 7; ++i) tau_nm[i] = tau(i);
    limiter_.Apply(tau_nm, dt_s);
    telemetry[0] = 0.5 * k_t_ * dx.squaredNorm() + 0.5 * k_r_ * (3.0 - R_e.trace());
    telemetry[1] = limiter_.saturated() ? 1.0 : 0.0;
  }

  bool Promises(fb_promises& p) const override {
    p.version = FB_CONTROLLER_PROMISES_VERSION;
    p.declared = FB_PROMISE_STIFFNESS;
    p.stiffness_translational_n_per_m = k_t_;
    p.stiffness_rotational_nm_per_rad = k_r_;
    return true;
  }

 private:
  double k_t_ = 0.0, k_r_ = 0.0, b_ = 0.0;
  faultbench::sdk::TorqueRateLimiter limiter_;
};

}  // namespace

FAULTBENCH_SDK_PLUGIN(CppImpedance)
FAULTBENCH_SDK_PLUGIN_PROMISES(CppImpedance)

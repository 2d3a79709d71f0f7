// C++ convenience layer over the plugin ABI (controller_abi.h), header-only,
// C++17, standard library only. Part of the plugin SDK (CMake target
// faultbench::plugin_sdk, pkg-config faultbench-plugin-sdk).
//
// Write a class derived from faultbench::sdk::Controller and export it from
// exactly one source file of the plugin:
//
//   #include "faultbench/sdk/plugin.h"
//
//   class MyController final : public faultbench::sdk::Controller {
//    public:
//     MyController(const std::string& params_json, const std::string& source);
//     void Update(const fb_robot_state& s, const fb_robot_model& m,
//                 const fb_reference& r, double dt_s, double tau_nm[7],
//                 double* telemetry) override;
//   };
//   FAULTBENCH_SDK_PLUGIN(MyController)
//
// The constructor receives the parameters as JSON text ("null" = defaults)
// and the label of where they came from; it throws (any std::exception) on
// bad parameters, with a message that starts with `source`. Every exception
// is caught at the C boundary and becomes the bench's error message.
//
// Optional: override Promises() to declare, as data, what the instance
// promises about its energy (controller_abi.h, "promises version 2"), and
// add FAULTBENCH_SDK_PLUGIN_PROMISES(MyController) after the plugin macro.
//
// Determinism: link faultbench::plugin_sdk (it carries -ffp-contract=off);
// never build a plugin with -ffast-math or -march=native.
#pragma once

#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "faultbench/sdk/controller_abi.h"

namespace faultbench::sdk {

/// Element (row r, column c) of a column-major matrix with `rows` rows.
inline double At(const double* m, int rows, int r, int c) { return m[r + rows * c]; }

/// The base class of a plugin controller.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Names of the telemetry scalars (with units, e.g. "u_spring_j"); fixed
  /// for the instance's life. Telemetry is for plots; no check trusts it.
  virtual std::vector<std::string> TelemetryNames() const { return {}; }
  /// Clears all internal state before a run.
  virtual void Reset(const fb_robot_state& /*state*/, const fb_robot_model& /*model*/) {}
  /// One 1 ms control step: writes 7 joint torques (N·m, on top of the
  /// bench's gravity compensation) and TelemetryNames().size() values.
  virtual void Update(const fb_robot_state& state, const fb_robot_model& model,
                      const fb_reference& reference, double dt_s, double tau_nm[7],
                      double* telemetry) = 0;
  /// Fills `promises` (version, declared bits, fields) and returns true, or
  /// returns false to declare nothing. Only called when the plugin exports
  /// FAULTBENCH_SDK_PLUGIN_PROMISES.
  virtual bool Promises(fb_promises& /*promises*/) const { return false; }
};

/// Limits the change of each joint torque to rate_n_m_per_s × dt_s per tick,
/// as a controller must to stay under the Panda's torque-rate reflex
/// (1000 N·m/s; the bench stops a run that exceeds it and never clamps).
class TorqueRateLimiter {
 public:
  explicit TorqueRateLimiter(double rate_n_m_per_s) : rate_(rate_n_m_per_s) {}
  void Reset() {
    for (double& p : previous_) p = 0.0;
    saturated_ = false;
  }
  /// Limits tau_nm in place; saturated() tells whether any joint was limited.
  void Apply(double tau_nm[7], double dt_s) {
    const double delta = rate_ * dt_s;
    saturated_ = false;
    for (int i = 0; i < FB_NUM_JOINTS; ++i) {
      double step = tau_nm[i] - previous_[i];
      if (step > delta) step = delta, saturated_ = true;
      if (step < -delta) step = -delta, saturated_ = true;
      tau_nm[i] = previous_[i] + step;
      previous_[i] = tau_nm[i];
    }
  }
  bool saturated() const { return saturated_; }

 private:
  double rate_;
  double previous_[FB_NUM_JOINTS] = {0, 0, 0, 0, 0, 0, 0};
  bool saturated_ = false;
};

namespace detail {

inline void WriteMessage(const char* text, char* error, size_t error_size) {
  if (error == nullptr || error_size == 0) return;
  const size_t n = std::strlen(text) < error_size - 1 ? std::strlen(text) : error_size - 1;
  std::memcpy(error, text, n);
  error[n] = '\0';
}

/// The instance behind the opaque handle.
struct Instance {
  std::unique_ptr<Controller> impl;
  std::vector<std::string> telemetry_names;
};

template <typename F>
int Guard(F&& f, char* error, size_t error_size) {
  try {
    f();
    return 0;
  } catch (const std::exception& e) {
    WriteMessage(e.what(), error, error_size);
  } catch (...) {
    WriteMessage("unknown exception", error, error_size);
  }
  return 1;
}

}  // namespace detail
}  // namespace faultbench::sdk

#define FAULTBENCH_SDK_EXPORT extern "C" __attribute__((visibility("default")))

/// Exports the ABI's required functions for CLASS (constructible from
/// (const std::string& params_json, const std::string& source_label)).
#define FAULTBENCH_SDK_PLUGIN(CLASS)                                                      \
  struct fb_controller : ::faultbench::sdk::detail::Instance {};                          \
  FAULTBENCH_SDK_EXPORT uint32_t fb_controller_abi_version(void) {                        \
    return FB_CONTROLLER_ABI_VERSION;                                                     \
  }                                                                                       \
  FAULTBENCH_SDK_EXPORT fb_controller* fb_controller_create(                              \
      const char* params_json, const char* source_label, char* error, size_t error_size) { \
    fb_controller* out = nullptr;                                                         \
    ::faultbench::sdk::detail::Guard(                                                     \
        [&] {                                                                             \
          auto instance = std::make_unique<fb_controller>();                              \
          instance->impl = std::make_unique<CLASS>(                                       \
              std::string(params_json != nullptr ? params_json : "null"),                 \
              std::string(source_label != nullptr ? source_label : "plugin"));            \
          instance->telemetry_names = instance->impl->TelemetryNames();                   \
          out = instance.release();                                                       \
        },                                                                                \
        error, error_size);                                                               \
    return out;                                                                           \
  }                                                                                       \
  FAULTBENCH_SDK_EXPORT void fb_controller_destroy(fb_controller* controller) {           \
    delete controller;                                                                    \
  }                                                                                       \
  FAULTBENCH_SDK_EXPORT size_t fb_controller_telemetry_count(const fb_controller* c) {    \
    return c->telemetry_names.size();                                                     \
  }                                                                                       \
  FAULTBENCH_SDK_EXPORT const char* fb_controller_telemetry_name(const fb_controller* c,  \
                                                                 size_t index) {          \
    return index < c->telemetry_names.size() ? c->telemetry_names[index].c_str()          \
                                             : nullptr;                                   \
  }                                                                                       \
  FAULTBENCH_SDK_EXPORT int fb_controller_reset(fb_controller* c, const fb_robot_state* s, \
                                                const fb_robot_model* m, char* error,     \
                                                size_t error_size) {                      \
    return ::faultbench::sdk::detail::Guard([&] { c->impl->Reset(*s, *m); }, error,       \
                                            error_size);                                  \
  }                                                                                       \
  FAULTBENCH_SDK_EXPORT int fb_controller_update(                                         \
      fb_controller* c, const fb_robot_state* s, const fb_robot_model* m,                 \
      const fb_reference* r, double dt_s, double* tau_nm, double* telemetry,              \
      size_t telemetry_count, char* error, size_t error_size) {                           \
    if (telemetry_count != c->telemetry_names.size()) {                                   \
      ::faultbench::sdk::detail::WriteMessage("telemetry_count differs from the names",   \
                                              error, error_size);                         \
      return 1;                                                                           \
    }                                                                                     \
    return ::faultbench::sdk::detail::Guard(                                              \
        [&] { c->impl->Update(*s, *m, *r, dt_s, tau_nm, telemetry); }, error, error_size); \
  }

/// Exports fb_controller_promises, which calls CLASS::Promises.
#define FAULTBENCH_SDK_PLUGIN_PROMISES(CLASS)                                             \
  FAULTBENCH_SDK_EXPORT int fb_controller_promises(const fb_controller* c,                \
                                                   fb_promises* out, char* error,         \
                                                   size_t error_size) {                   \
    return ::faultbench::sdk::detail::Guard(                                              \
        [&] {                                                                             \
          if (!c->impl->Promises(*out)) {                                                 \
            out->version = FB_CONTROLLER_PROMISES_VERSION;                                \
            out->declared = 0;                                                            \
          }                                                                               \
        },                                                                                \
        error, error_size);                                                               \
  }

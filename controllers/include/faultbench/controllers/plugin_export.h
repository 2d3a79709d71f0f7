// Turns a C++ faultbench::Controller into a C ABI plugin (controller_abi.h).
// Include in exactly one source file of the plugin and write
//
//   FAULTBENCH_DEFINE_CONTROLLER_PLUGIN(MyCreate)
//
// where MyCreate is a function
//   std::unique_ptr<faultbench::Controller> MyCreate(const nlohmann::json& params,
//                                                    const std::string& source_label);
// that throws (e.g. faultbench::InputError) on bad parameters. Every exception
// is caught at the C boundary and returned as an error message.
#pragma once

#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "faultbench/controllers/abi_convert.h"
#include "faultbench/controllers/controller_abi.h"
#include "faultbench/model/controller.h"

/// The instance behind the opaque C handle.
struct fb_controller {
  std::unique_ptr<faultbench::Controller> impl;
  std::vector<std::string> telemetry_names;
  /// The parameters and source label it was created from (for its promises).
  nlohmann::json params;
  std::string source;
};

// Optional, beside FAULTBENCH_DEFINE_CONTROLLER_PLUGIN: declares the
// instance's promises (controller_abi.h, fb_controller_promises) with
//
//   FAULTBENCH_DEFINE_CONTROLLER_PROMISES(MyPromises)
//
// where MyPromises is a function
//   faultbench::ControllerPromises MyPromises(const nlohmann::json& params,
//                                             const std::string& source_label);
// (its `source`, `declared` and `declared_by` do not cross the ABI).
#define FAULTBENCH_DEFINE_CONTROLLER_PROMISES(PROMISES)                                   \
  FAULTBENCH_PLUGIN_API int fb_controller_promises(                                       \
      const fb_controller* c, fb_promises* out, char* error, size_t error_size) { \
    try {                                                                                 \
      ::faultbench::abi::WritePromises(PROMISES(c->params, c->source), out);              \
      return 0;                                                                           \
    } catch (const std::exception& e) {                                                   \
      ::faultbench::abi::WriteMessage(e.what(), error, error_size);                       \
    } catch (...) {                                                                       \
      ::faultbench::abi::WriteMessage("unknown exception", error, error_size);            \
    }                                                                                     \
    return 1;                                                                             \
  }

#define FAULTBENCH_PLUGIN_API extern "C" __attribute__((visibility("default")))

#define FAULTBENCH_DEFINE_CONTROLLER_PLUGIN(CREATE)                                        \
  FAULTBENCH_PLUGIN_API uint32_t fb_controller_abi_version(void) {                        \
    return FB_CONTROLLER_ABI_VERSION;                                                     \
  }                                                                                       \
  FAULTBENCH_PLUGIN_API fb_controller* fb_controller_create(                              \
      const char* params_json, const char* source_label, char* error, size_t error_size) { \
    try {                                                                                 \
      const std::string source = source_label != nullptr ? source_label : "plugin";      \
      nlohmann::json params;                                                              \
      try {                                                                               \
        params = nlohmann::json::parse(params_json != nullptr ? params_json : "null");    \
      } catch (const nlohmann::json::exception& e) {                                      \
        throw std::runtime_error(source + ": parameters are not valid JSON: " + e.what()); \
      }                                                                                   \
      auto instance = std::make_unique<fb_controller>();                                  \
      instance->impl = CREATE(params, source);                                            \
      instance->telemetry_names = instance->impl->TelemetryNames();                       \
      instance->params = params;                                                          \
      instance->source = source;                                                          \
      return instance.release();                                                          \
    } catch (const std::exception& e) {                                                   \
      ::faultbench::abi::WriteMessage(e.what(), error, error_size);                       \
    } catch (...) {                                                                       \
      ::faultbench::abi::WriteMessage("unknown exception", error, error_size);            \
    }                                                                                     \
    return nullptr;                                                                       \
  }                                                                                       \
  FAULTBENCH_PLUGIN_API void fb_controller_destroy(fb_controller* controller) {           \
    delete controller;                                                                    \
  }                                                                                       \
  FAULTBENCH_PLUGIN_API size_t fb_controller_telemetry_count(const fb_controller* c) {    \
    return c->telemetry_names.size();                                                     \
  }                                                                                       \
  FAULTBENCH_PLUGIN_API const char* fb_controller_telemetry_name(const fb_controller* c,  \
                                                                 size_t index) {          \
    return index < c->telemetry_names.size() ? c->telemetry_names[index].c_str()          \
                                             : nullptr;                                   \
  }                                                                                       \
  FAULTBENCH_PLUGIN_API int fb_controller_reset(fb_controller* c, const fb_robot_state* s, \
                                                const fb_robot_model* m, char* error,     \
                                                size_t error_size) {                      \
    try {                                                                                 \
      c->impl->Reset(::faultbench::abi::FromAbi(*s), ::faultbench::abi::FromAbi(*m));     \
      return 0;                                                                           \
    } catch (const std::exception& e) {                                                   \
      ::faultbench::abi::WriteMessage(e.what(), error, error_size);                       \
    } catch (...) {                                                                       \
      ::faultbench::abi::WriteMessage("unknown exception", error, error_size);            \
    }                                                                                     \
    return 1;                                                                             \
  }                                                                                       \
  FAULTBENCH_PLUGIN_API int fb_controller_update(                                         \
      fb_controller* c, const fb_robot_state* s, const fb_robot_model* m,                 \
      const fb_reference* r, double dt_s, double* tau_nm, double* telemetry,              \
      size_t telemetry_count, char* error, size_t error_size) {                           \
    try {                                                                                 \
      if (telemetry_count != c->telemetry_names.size()) {                                 \
        throw std::runtime_error("telemetry_count " + std::to_string(telemetry_count) +   \
                                 " != " + std::to_string(c->telemetry_names.size()));     \
      }                                                                                   \
      const faultbench::Command command = c->impl->Update(                                \
          ::faultbench::abi::FromAbi(*s), ::faultbench::abi::FromAbi(*m),                 \
          ::faultbench::abi::FromAbi(*r), dt_s);                                          \
      if (command.telemetry.size() != telemetry_count) {                                  \
        throw std::runtime_error("controller returned " +                                 \
                                 std::to_string(command.telemetry.size()) +               \
                                 " telemetry values, declared " +                         \
                                 std::to_string(telemetry_count));                        \
      }                                                                                   \
      ::faultbench::abi::Write(command.tau_nm, tau_nm);                                   \
      for (size_t i = 0; i < telemetry_count; ++i) telemetry[i] = command.telemetry[i];   \
      return 0;                                                                           \
    } catch (const std::exception& e) {                                                   \
      ::faultbench::abi::WriteMessage(e.what(), error, error_size);                       \
    } catch (...) {                                                                       \
      ::faultbench::abi::WriteMessage("unknown exception", error, error_size);            \
    }                                                                                     \
    return 1;                                                                             \
  }

#include "plugin_loader.h"

#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "faultbench/common/error.h"
#include "faultbench/controllers/abi_convert.h"
#include "faultbench/controllers/controller_abi.h"
#include "faultbench/controllers/controller_fault.h"

namespace faultbench {
namespace {

constexpr size_t kErrorSize = 1024;

// The dlopen handle; dlclose'd after the instance is destroyed.
struct Library {
  void* handle = nullptr;
  ~Library() {
    if (handle != nullptr) dlclose(handle);
  }
};

struct Api {
  fb_controller_abi_version_fn abi_version = nullptr;
  fb_controller_create_fn create = nullptr;
  fb_controller_destroy_fn destroy = nullptr;
  fb_controller_telemetry_count_fn telemetry_count = nullptr;
  fb_controller_telemetry_name_fn telemetry_name = nullptr;
  fb_controller_reset_fn reset = nullptr;
  fb_controller_update_fn update = nullptr;
};

template <typename Fn>
Fn Lookup(void* handle, const std::string& path, const char* symbol) {
  dlerror();
  void* address = dlsym(handle, symbol);
  if (address == nullptr) {
    throw InputError(path + ": controller plugin lacks the symbol '" + symbol + "'");
  }
  return reinterpret_cast<Fn>(address);
}

class PluginController final : public Controller {
 public:
  PluginController(std::string path, std::unique_ptr<Library> library, Api api,
                   fb_controller* instance, std::vector<std::string> telemetry_names)
      : path_(std::move(path)),
        library_(std::move(library)),
        api_(api),
        instance_(instance),
        telemetry_names_(std::move(telemetry_names)) {}

  ~PluginController() override { api_.destroy(instance_); }
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;

  std::string Name() const override { return path_; }
  std::vector<std::string> TelemetryNames() const override { return telemetry_names_; }

  void Reset(const RobotState& state, const RobotModel& model) override {
    const fb_robot_state s = abi::ToAbi(state);
    const fb_robot_model m = abi::ToAbi(model);
    char error[kErrorSize] = {0};
    if (api_.reset(instance_, &s, &m, error, kErrorSize) != 0) {
      throw ControllerFault(path_ + ": reset failed: " + error);
    }
  }

  Command Update(const RobotState& state, const RobotModel& model, const Reference& reference,
                 double dt_s) override {
    CheckFiniteInputs(path_, state, model, reference, dt_s);
    const fb_robot_state s = abi::ToAbi(state);
    const fb_robot_model m = abi::ToAbi(model);
    const fb_reference r = abi::ToAbi(reference);
    Command command;
    command.telemetry.resize(telemetry_names_.size());
    double tau[FB_NUM_JOINTS] = {0};
    char error[kErrorSize] = {0};
    if (api_.update(instance_, &s, &m, &r, dt_s, tau, command.telemetry.data(),
                    command.telemetry.size(), error, kErrorSize) != 0) {
      std::ostringstream out;
      out << path_ << ": update failed at t = " << state.time_s << " s: " << error;
      throw ControllerFault(out.str());
    }
    abi::Read(tau, command.tau_nm);
    CheckFiniteTorque(path_, command.tau_nm, state.time_s);
    CheckFiniteTelemetry(*this, command.telemetry, state.time_s);
    return command;
  }

 private:
  std::string path_;
  std::unique_ptr<Library> library_;
  Api api_;
  fb_controller* instance_;
  std::vector<std::string> telemetry_names_;
};

// The opened plugin: library, functions, one instance, its telemetry names.
struct Opened {
  std::unique_ptr<Library> library;
  Api api;
  fb_controller* instance = nullptr;
  std::vector<std::string> names;
};

Opened Open(const std::string& path, const nlohmann::json& params,
            const std::string& source_label) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path + ": controller plugin not found (no such file)");
  }
  // A bare file name would make dlopen search the library path.
  const std::string open_path = path.find('/') == std::string::npos ? "./" + path : path;
  auto library = std::make_unique<Library>();
  library->handle = dlopen(open_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library->handle == nullptr) {
    const char* why = dlerror();
    throw InputError(path + ": cannot load controller plugin: " + (why ? why : "unknown"));
  }
  void* h = library->handle;
  Api api;
  api.abi_version = Lookup<fb_controller_abi_version_fn>(h, path, FB_SYMBOL_ABI_VERSION);
  const uint32_t version = api.abi_version();
  if (version != FB_CONTROLLER_ABI_VERSION) {
    throw InputError(path + ": controller plugin has ABI version " + std::to_string(version) +
                     ", but this faultbench implements ABI version " +
                     std::to_string(FB_CONTROLLER_ABI_VERSION));
  }
  api.create = Lookup<fb_controller_create_fn>(h, path, FB_SYMBOL_CREATE);
  api.destroy = Lookup<fb_controller_destroy_fn>(h, path, FB_SYMBOL_DESTROY);
  api.telemetry_count = Lookup<fb_controller_telemetry_count_fn>(h, path, FB_SYMBOL_TELEMETRY_COUNT);
  api.telemetry_name = Lookup<fb_controller_telemetry_name_fn>(h, path, FB_SYMBOL_TELEMETRY_NAME);
  api.reset = Lookup<fb_controller_reset_fn>(h, path, FB_SYMBOL_RESET);
  api.update = Lookup<fb_controller_update_fn>(h, path, FB_SYMBOL_UPDATE);

  const std::string params_json = params.dump();
  char error[kErrorSize] = {0};
  fb_controller* instance = api.create(params_json.c_str(), source_label.c_str(), error, kErrorSize);
  if (instance == nullptr) {
    throw InputError(path + ": controller plugin failed to create an instance: " + error);
  }
  std::vector<std::string> names;
  const size_t count = api.telemetry_count(instance);
  for (size_t i = 0; i < count; ++i) {
    const char* name = api.telemetry_name(instance, i);
    if (name == nullptr) {
      api.destroy(instance);
      throw InputError(path + ": controller plugin returned no name for telemetry " +
                       std::to_string(i) + " of " + std::to_string(count));
    }
    names.emplace_back(name);
  }
  return {std::move(library), api, instance, std::move(names)};
}

std::string Bits(uint32_t bits) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%x", bits);
  return text;
}

}  // namespace

std::unique_ptr<Controller> LoadPluginController(const std::string& path,
                                                 const nlohmann::json& params,
                                                 const std::string& source_label) {
  Opened o = Open(path, params, source_label);
  return std::make_unique<PluginController>(path, std::move(o.library), o.api, o.instance,
                                            std::move(o.names));
}

ControllerPromises PluginPromises(const std::string& path, const nlohmann::json& params,
                                  const std::string& source_label) {
  Opened o = Open(path, params, source_label);
  struct Instance {
    Opened& o;
    ~Instance() { o.api.destroy(o.instance); }
  } guard{o};
  ControllerPromises p;
  p.source = path + " (fb_controller_promises)";
  dlerror();
  void* address = dlsym(o.library->handle, FB_SYMBOL_PROMISES);
  if (address == nullptr) {
    p.declared = false;
    p.declared_by = path + ": no promises declared (the plugin exports no " +
                    std::string(FB_SYMBOL_PROMISES) + ")";
    return p;
  }
  const auto fn = reinterpret_cast<fb_controller_promises_fn>(address);
  fb_promises v = {};
  v.struct_size = sizeof v;
  char error[kErrorSize] = {0};
  const std::string where = path + ": " + FB_SYMBOL_PROMISES;
  if (fn(o.instance, &v, error, kErrorSize) != 0) {
    throw InputError(where + " failed: " + error);
  }
  if (v.struct_size != sizeof v) {
    throw InputError(where + ": struct_size = " + std::to_string(v.struct_size) +
                     ": must stay " + std::to_string(sizeof v) + " (the size the bench wrote)");
  }
  if (v.version != 1u && v.version != FB_CONTROLLER_PROMISES_VERSION) {
    throw InputError(where + ": version = " + std::to_string(v.version) +
                     ": this faultbench knows promises versions 1 to " +
                     std::to_string(FB_CONTROLLER_PROMISES_VERSION));
  }
  const uint32_t known = v.version == 1u ? FB_PROMISE_KNOWN_BITS_V1 : FB_PROMISE_KNOWN_BITS;
  if ((v.declared & ~known) != 0) {
    throw InputError(where + ": declared = " + Bits(v.declared) + ": unknown bits " +
                     Bits(v.declared & ~known) + " (known in version " +
                     std::to_string(v.version) + ": " + Bits(known) + ")");
  }
  const auto take = [&](uint32_t bit, double value, const char* field,
                        std::optional<double>* out) {
    if ((v.declared & bit) == 0) return;
    if (!std::isfinite(value)) {
      throw InputError(where + ": " + field + " = " + std::to_string(value) +
                       ": a declared promise must be finite");
    }
    *out = value;
  };
  take(FB_PROMISE_MAX_E_TOTAL, v.max_e_total_j, "max_e_total_j", &p.max_e_total_j);
  take(FB_PROMISE_MAX_POWER, v.max_power_w, "max_power_w", &p.max_power_w);
  take(FB_PROMISE_TANK_MIN, v.tank_min_j, "tank_min_j", &p.tank_min_j);
  take(FB_PROMISE_TANK_MAX, v.tank_max_j, "tank_max_j", &p.tank_max_j);
  take(FB_PROMISE_PASSIVITY, v.tank_initial_j, "tank_initial_j", &p.tank_initial_j);
  take(FB_PROMISE_STIFFNESS, v.stiffness_translational_n_per_m, "stiffness_translational_n_per_m",
       &p.stiffness_translational_n_per_m);
  take(FB_PROMISE_STIFFNESS, v.stiffness_rotational_nm_per_rad, "stiffness_rotational_nm_per_rad",
       &p.stiffness_rotational_nm_per_rad);
  take(FB_PROMISE_TANK_POWER_MIN, v.tank_power_min_w, "tank_power_min_w", &p.tank_power_min_w);
  if (p.tank_power_min_w && *p.tank_power_min_w > 0.0) {
    throw InputError(where + ": tank_power_min_w = " + std::to_string(*p.tank_power_min_w) +
                     " W: must be <= 0 (the most negative tank flow, P_tank lower limit)");
  }
  p.tank_powers_all = (v.declared & FB_PROMISE_TANK_POWERS_ALL) != 0;
  if (p.tank_powers_all && !(p.tank_min_j && p.tank_initial_j)) {
    throw InputError(where + ": declared = " + Bits(v.declared) +
                     ": FB_PROMISE_TANK_POWERS_ALL needs FB_PROMISE_TANK_MIN and "
                     "FB_PROMISE_PASSIVITY (the bound E_tank(0) - tank_min_j)");
  }
  const double lo = p.tank_min_j.value_or(-HUGE_VAL), hi = p.tank_max_j.value_or(HUGE_VAL);
  const double e0 = p.tank_initial_j.value_or(lo);
  if (!(lo <= e0 && e0 <= hi)) {
    throw InputError(where + ": tank_min_j, tank_initial_j, tank_max_j = " + std::to_string(lo) +
                     ", " + std::to_string(e0) + ", " + std::to_string(hi) +
                     " J: must be ordered min <= initial <= max");
  }
  p.declared = true;
  p.declared_by = path + ": fb_controller_promises v" + std::to_string(v.version);
  return p;
}

}  // namespace faultbench

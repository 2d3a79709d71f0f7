// The lateral push shared by the stripped-head and bit-slip faults: a force
// of the head on the bit tip in the base x-y plane that is released once the
// tip has left the head, or after a maximum push time.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "faultbench/faults/fault_params.h"
#include "faultbench/task/fault.h"

namespace faultbench {

/// The parameters every lateral slip shares, in this order: direction_deg
/// (base x-y plane, from +x, [-180, 180]) and max_push_s ((0, 10] s).
std::vector<FaultParamSpec> LateralSlipSpecs(double direction_deg_default,
                                             double max_push_s_default);

/// The FaultType of a lateral slip `Fault` (constructed from a Trigger and a
/// `Params`): its own force parameter `force_spec` (key, unit, range and
/// meaning; the default is taken from `Params{}.*force`) into `force`, then
/// LateralSlipSpecs into Params::direction_deg and Params::max_push_s. The
/// one factory shape of bit_slip and stripped_head.
template <class Fault, class Params>
FaultType LateralSlipType(std::string type, std::string summary, double Params::*force,
                          FaultParamSpec force_spec) {
  const Params defaults;
  force_spec.default_value = defaults.*force;
  FaultType t;
  t.type = std::move(type);
  t.summary = std::move(summary);
  t.params = {force_spec};
  for (FaultParamSpec& spec : LateralSlipSpecs(defaults.direction_deg, defaults.max_push_s)) {
    t.params.push_back(std::move(spec));
  }
  t.factory = [specs = t.params, force](const Trigger& trigger, const nlohmann::json& params,
                                        const std::string& where) -> std::unique_ptr<FaultInjector> {
    const FaultParamValues v = ValidateParams(params, specs, where);
    Params p;
    p.*force = v.Number(specs.front().key);
    p.direction_deg = v.Number("direction_deg");
    p.max_push_s = v.Number("max_push_s");
    return std::make_unique<Fault>(trigger, p);
  };
  return t;
}

/// Unit vector in the base x-y plane at `direction_deg` from +x towards +y.
Eigen::Vector3d LateralDirection(double direction_deg);

/// Lateral distance of the bit tip (ctx.state.O_T_EE) from the screw axis, m.
double TipDistanceFromAxis_m(const FaultContext& ctx);

/// Base of faults that push the bit sideways off the head. Subclasses set
/// the force in Fire with StartSlip; Continue clears it (SetSlipForce(0))
/// on the first tick on which the tip is farther than the head radius from
/// the screw axis, or max_push_s after firing, whichever comes first.
class LateralSlipFault : public FaultInjector {
 public:
  LateralSlipFault(const Trigger& trigger, double max_push_s)
      : FaultInjector(trigger), max_push_s_(max_push_s) {}
  /// Time the slip force was cleared, if it was.
  const std::optional<double>& cleared_at_s() const { return cleared_at_s_; }

 protected:
  void StartSlip(FaultContext& ctx, const Eigen::Vector3d& force_n);
  void Continue(FaultContext& ctx) override;

 private:
  double max_push_s_;
  std::optional<double> cleared_at_s_;
};

}  // namespace faultbench

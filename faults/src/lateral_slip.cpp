#include "faultbench/faults/lateral_slip.h"

#include <cmath>
#include <numbers>

#include "faultbench/task/unscrewing_cell.h"

namespace faultbench {

std::vector<FaultParamSpec> LateralSlipSpecs(double direction_deg_default,
                                             double max_push_s_default) {
  return {
      {"direction_deg", FaultParamSpec::Kind::kNumber, "deg", direction_deg_default,
       Interval::Closed(-180.0, 180.0), "push direction in the base x-y plane from +x"},
      {"max_push_s", FaultParamSpec::Kind::kNumber, "s", max_push_s_default,
       Interval::OpenClosed(0.0, 10.0), "the push ends at the latest this long after firing"},
  };
}

Eigen::Vector3d LateralDirection(double direction_deg) {
  const double a = direction_deg * std::numbers::pi / 180.0;
  return Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
}

double TipDistanceFromAxis_m(const FaultContext& ctx) {
  const CellParams& p = ctx.cell.params();
  const Eigen::Vector3d tip = ctx.state.O_T_EE.translation();
  return (tip.head<2>() - Eigen::Vector2d(p.screw_x_m, p.screw_y_m)).norm();
}

void LateralSlipFault::StartSlip(FaultContext& ctx, const Eigen::Vector3d& force_n) {
  ctx.cell.SetSlipForce(force_n);
}

void LateralSlipFault::Continue(FaultContext& ctx) {
  if (cleared_at_s_) return;
  const bool off_head = TipDistanceFromAxis_m(ctx) > ctx.cell.params().head_radius_m;
  const bool timed_out = ctx.time_s - *fired_at_s() >= max_push_s_;
  if (off_head || timed_out) {
    ctx.cell.SetSlipForce(Eigen::Vector3d::Zero());
    cleared_at_s_ = ctx.time_s;
  }
}

}  // namespace faultbench

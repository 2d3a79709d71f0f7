#include "faultbench/controllers/energy_tank.h"

#include <algorithm>
#include <cmath>

#include "faultbench/common/error.h"

namespace faultbench {

double TankDrawSwitch(double p_task_w, double energy_j, const EnergyTankParams& params) {
  return (p_task_w <= 0.0 && energy_j <= params.energy_min_j) ? 0.0 : 1.0;
}

double TankFillSwitch(double p_task_w, double energy_j, const EnergyTankParams& params) {
  return (p_task_w >= 0.0 && energy_j >= params.energy_max_j) ? 0.0 : 1.0;
}

double TankPowerScaling(double p_task_w, const EnergyTankParams& params) {
  if (p_task_w < params.power_min_w && params.power_min_w <= 0.0) {
    return params.power_min_w / p_task_w;
  }
  return 1.0;
}

EnergyTank::EnergyTank(const EnergyTankParams& params)
    : params_(params), energy_j_(params.energy_initial_j) {
  FB_CHECK(0.0 <= params.energy_min_j && params.energy_min_j <= params.energy_initial_j &&
               params.energy_initial_j <= params.energy_max_j,
           "tank bounds not ordered: " << params.energy_min_j << ", "
                                       << params.energy_initial_j << ", "
                                       << params.energy_max_j);
  FB_CHECK(params.power_min_w <= 0.0, "P_tank lower limit must be <= 0");
}

void EnergyTank::Reset() { energy_j_ = params_.energy_initial_j; }

TankStep EnergyTank::Regulate(double p_task_w, double dt_s) const {
  FB_CHECK(std::isfinite(p_task_w) && std::isfinite(dt_s) && dt_s > 0.0,
           "tank step with p_task_w = " << p_task_w << ", dt_s = " << dt_s);
  TankStep s;
  s.p_task_w = p_task_w;
  s.draw_switch = TankDrawSwitch(p_task_w, energy_j_, params_);
  s.fill_switch = TankFillSwitch(p_task_w, energy_j_, params_);
  s.energy_j = energy_j_;
  if (p_task_w <= 0.0) {
    // Eq. (11), first case; eq. (13) limits the rate.
    double gamma = TankPowerScaling(p_task_w, params_);
    const double wanted_j = -gamma * p_task_w * dt_s;  // >= 0
    const double available_j = energy_j_ - params_.energy_min_j;
    if (p_task_w == 0.0) {
      // No power flows, whatever the wrench: nothing to draw, nothing to scale.
      s.power_scaling = 1.0;
      s.flow_w = 0.0;
    } else if (s.draw_switch == 0.0 || available_j <= 0.0) {
      s.draw_switch = 0.0;
      s.power_scaling = 0.0;
      s.flow_w = 0.0;
    } else if (energy_j_ - wanted_j <= params_.energy_min_j) {
      // Lands exactly on E̲_tank (the fraction of the tick's demand).
      s.draw_switch = std::min(1.0, available_j / wanted_j);
      s.power_scaling = gamma * s.draw_switch;
      s.flow_w = s.power_scaling * p_task_w;
      s.energy_j = params_.energy_min_j;
    } else {
      s.power_scaling = gamma;
      s.flow_w = gamma * p_task_w;
      s.energy_j = energy_j_ + s.flow_w * dt_s;
    }
  } else {
    // Eq. (11), second case. The wrench is not scaled: absorbing energy is
    // always passive; what the full tank cannot store is dissipated.
    s.power_scaling = 1.0;
    const double offered_j = p_task_w * dt_s;
    const double room_j = params_.energy_max_j - energy_j_;
    if (s.fill_switch == 0.0 || room_j <= 0.0) {
      s.fill_switch = 0.0;
      s.flow_w = 0.0;
    } else if (energy_j_ + offered_j >= params_.energy_max_j) {
      s.fill_switch = std::min(1.0, room_j / offered_j);  // lands exactly on Ē_tank
      s.flow_w = s.fill_switch * p_task_w;
      s.energy_j = params_.energy_max_j;
    } else {
      s.flow_w = p_task_w;
      s.energy_j = energy_j_ + s.flow_w * dt_s;
    }
  }
  FB_CHECK(s.energy_j >= params_.energy_min_j && s.energy_j <= params_.energy_max_j,
           "tank left its bounds: " << s.energy_j);
  return s;
}

TankStep EnergyTank::Step(double p_task_w, double dt_s) {
  const TankStep s = Regulate(p_task_w, dt_s);
  energy_j_ = s.energy_j;
  return s;
}

}  // namespace faultbench

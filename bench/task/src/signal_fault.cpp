#include "faultbench/task/signal_fault.h"

#include <cmath>
#include <sstream>

#include "faultbench/common/error.h"
#include "faultbench/common/format.h"

namespace faultbench {

std::optional<long long> SignalFault::ActingSince(long long index, double dt_s) const {
  if (!fired_at_s()) return std::nullopt;
  const long long fired = std::llround(*fired_at_s() / dt_s);
  const long long since = index - fired - 1;
  if (since < 0) return std::nullopt;
  if (duration_s_ > 0.0 && since >= std::llround(duration_s_ / dt_s)) return std::nullopt;
  return since;
}

SignalStage::SignalStage(std::vector<SignalFault*> faults, double dt_s, int reflex_ticks)
    : faults_(std::move(faults)), dt_s_(dt_s), reflex_ticks_(reflex_ticks) {
  FB_CHECK(reflex_ticks_ >= 1, "communication reflex after " << reflex_ticks_ << " ticks");
  for (const SignalFault* f : faults_) channels_ |= f->channels();
}

const RobotModel& SignalStage::Sense(long long tick, World& world, RobotState& sensed) {
  for (SignalFault* f : faults_) {
    if ((f->channels() & (SignalFault::kWrench | SignalFault::kJoints)) == 0) continue;
    const std::optional<long long> since = f->ActingSince(tick, dt_s_);
    if (!since) continue;
    const SignalTick t{tick, *since, dt_s_};
    if (f->channels() & SignalFault::kWrench) f->SenseWrench(t, sensed.O_F_ext);
    if (f->channels() & SignalFault::kJoints) f->SenseJoints(t, sensed.q, sensed.dq);
  }
  wrench_ = sensed.O_F_ext;
  q_ = sensed.q;
  dq_ = sensed.dq;
  if ((channels_ & SignalFault::kJoints) == 0) return world.model();
  // The model the robot program gets is evaluated at what it senses.
  world.kdl().Compute(sensed.q, sensed.dq, &model_, world.model_coriolis());
  sensed.O_T_EE = model_.O_T_EE;
  return model_;
}

std::optional<std::string> SignalStage::Actuate(long long tick, const Vector7& commanded,
                                                Vector7& actuated) {
  tick_ = tick;
  int delay = 0;
  bool lost = false;
  for (SignalFault* f : faults_) {
    if ((f->channels() & SignalFault::kCommand) == 0) continue;
    if (const std::optional<long long> since = f->ActingSince(tick, dt_s_)) {
      f->Link(SignalTick{tick, *since, dt_s_}, delay, lost);
    }
  }
  if (!lost) in_flight_.push_back(Sent{tick, tick + delay, commanded});
  // The newest command that has arrived by this tick; every arrived one is
  // consumed (an older one arriving later than a newer one is discarded).
  long long newest = -1;
  const Vector7* tau = nullptr;
  for (const Sent& s : in_flight_) {
    if (s.arrival <= tick && s.index > newest) {
      newest = s.index;
      tau = &s.tau_nm;
    }
  }
  if (tau != nullptr && newest > applied_index_) {
    applied_ = *tau;
    applied_index_ = newest;
    missed_ = 0;
  } else {
    ++missed_;
  }
  // Drop what has arrived and what is older than the applied command.
  for (auto it = in_flight_.begin(); it != in_flight_.end();) {
    if (it->arrival <= tick || it->index <= applied_index_) {
      it = in_flight_.erase(it);
    } else {
      ++it;
    }
  }
  if (missed_ >= reflex_ticks_) {
    std::ostringstream msg;
    msg << "communication reflex at t = " << FormatNumber(static_cast<double>(tick) * dt_s_)
        << " s: the robot received no new command on " << missed_
        << " consecutive ticks (the reflex stops the motion after " << reflex_ticks_
        << "; last command applied from the tick at t = "
        << FormatNumber(static_cast<double>(applied_index_) * dt_s_) << " s)";
    return msg.str();
  }
  actuated = applied_;
  return std::nullopt;
}

std::vector<std::string> SignalStage::Columns() const {
  std::vector<std::string> c;
  if (channels_ & SignalFault::kWrench) {
    for (const char* n : {"f_ext_sensed_x", "f_ext_sensed_y", "f_ext_sensed_z", "m_ext_sensed_x",
                          "m_ext_sensed_y", "m_ext_sensed_z"}) {
      c.emplace_back(n);
    }
  }
  if (channels_ & SignalFault::kJoints) {
    for (int i = 1; i <= kNumJoints; ++i) c.push_back("q_sensed" + std::to_string(i));
    for (int i = 1; i <= kNumJoints; ++i) c.push_back("dq_sensed" + std::to_string(i));
  }
  if (channels_ & SignalFault::kCommand) {
    for (int i = 1; i <= kNumJoints; ++i) c.push_back("tau_act" + std::to_string(i));
    c.emplace_back("cmd_age_ticks");
    c.emplace_back("cmd_missed_ticks");
  }
  return c;
}

void SignalStage::Fill(std::span<double> v) const {
  size_t i = 0;
  if (channels_ & SignalFault::kWrench) {
    for (int k = 0; k < 6; ++k) v[i++] = wrench_(k);
  }
  if (channels_ & SignalFault::kJoints) {
    for (int j = 0; j < kNumJoints; ++j) v[i++] = q_(j);
    for (int j = 0; j < kNumJoints; ++j) v[i++] = dq_(j);
  }
  if (channels_ & SignalFault::kCommand) {
    for (int j = 0; j < kNumJoints; ++j) v[i++] = applied_(j);
    v[i++] = static_cast<double>(tick_ - applied_index_);
    v[i++] = static_cast<double>(missed_);
  }
  FB_CHECK(i == v.size(), "signal columns filled " << i << " of " << v.size());
}

std::vector<SignalFault*> SignalFaults(const std::vector<std::unique_ptr<FaultInjector>>& faults) {
  std::vector<SignalFault*> out;
  for (const auto& f : faults) {
    if (auto* s = dynamic_cast<SignalFault*>(f.get())) out.push_back(s);
  }
  return out;
}

}  // namespace faultbench

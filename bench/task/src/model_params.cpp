#include "faultbench/task/model_params.h"

#include <algorithm>

#include "faultbench/common/error.h"

namespace faultbench {
namespace {

ContactMaterial& BenchMaterial(ModelTargets& t) {
  for (StaticBox& box : t.world.boxes) {
    if (box.name == "bench") return box.material;
  }
  FB_CHECK(false, "model parameters: the world has no workbench box \"bench\"");
  return t.world.boxes.front().material;
}

// Bounds shared by the rigid contacts (plate, head, bench) and by the human
// tissue (hand, hand_plate).
const char* const kRigidStiffnessWhy =
    "below 1e3 N/m the 15 N engagement force would sink the bit 15 mm into the body, four times "
    "the 3.7 mm screw head: no longer a contact of solid bodies; 1e7 N/m is the Hertz stiffness of "
    "the steel bit on steel or aluminium, the stiffest part of the series, so a lumped contact "
    "cannot be stiffer";
const char* const kRigidDampingWhy =
    "1e4 N·s/m is critical damping (ζ = 1) of the stiffest allowed contact (1e7 N/m) with the "
    "arm's ~2.5 kg effective mass at the TCP (2·√(1e7·2.5) = 1.0e4); contacts of solid bodies are "
    "underdamped";
const char* const kTissueStiffnessWhy =
    "ISO/TS 15066 Table A.3 gives 10-150 N/mm for the body regions; the range is one decade "
    "either side (1 N/mm to 1500 N/mm)";
const char* const kTissueDampingWhy =
    "above 5000 N·s/m the tissue would be overdamped (ζ > 1) for every ISO/TS 15066 Table A.3 "
    "region with its own k and m (the largest 2·√(k·m) is 4243 N·s/m); soft tissue is "
    "underdamped (ζ ≈ 0.1-0.3)";

ModelParamSpec Rigid(const std::string& body, bool stiffness,
                     std::function<ContactMaterial&(ModelTargets&)> material) {
  ModelParamSpec s;
  if (stiffness) {
    s.pointer = "/contact/" + body + "/stiffness_n_per_m";
    s.unit = "N/m";
    s.range = Interval::Closed(1e3, 1e7);
    s.why = kRigidStiffnessWhy;
    s.meaning = "contact stiffness k of the tool on the " + body +
                " (per contact point; default 3e4 N/m)";
    s.field = [material](ModelTargets& t) -> double& { return material(t).stiffness_n_per_m; };
  } else {
    s.pointer = "/contact/" + body + "/damping_n_s_per_m";
    s.unit = "N·s/m";
    s.range = Interval::Closed(0.0, 1e4);
    s.why = kRigidDampingWhy;
    s.meaning = "contact damping c of the tool on the " + body +
                " (per contact point; default 100 N·s/m)";
    s.field = [material](ModelTargets& t) -> double& { return material(t).damping_n_s_per_m; };
  }
  return s;
}

std::vector<ModelParamSpec> MakeSpecs() {
  std::vector<ModelParamSpec> specs;
  const auto plate = [](ModelTargets& t) -> ContactMaterial& { return t.cell.plate_contact; };
  const auto head = [](ModelTargets& t) -> ContactMaterial& { return t.cell.head_contact; };
  for (bool k : {true, false}) specs.push_back(Rigid("plate", k, plate));
  for (bool k : {true, false}) specs.push_back(Rigid("head", k, head));
  for (bool k : {true, false}) specs.push_back(Rigid("bench", k, BenchMaterial));

  specs.push_back({"/contact/hand/stiffness_n_per_m", "N/m", Interval::Closed(1e3, 1.5e6),
                   kTissueStiffnessWhy,
                   "tissue spring k of the body part pushing the drill housing (channel human; "
                   "default: the effective spring constant of the case's body region "
                   "/body_regions/human)",
                   "human_push",
                   [](ModelTargets& t) -> double& {
                     return t.cell.hand_body.spring_constant_n_per_m;
                   }});
  specs.push_back({"/contact/hand/damping_n_s_per_m", "N·s/m", Interval::Closed(0.0, 5e3),
                   kTissueDampingWhy,
                   "tissue damping c of the body part pushing the drill housing (default 50 N·s/m)",
                   "human_push",
                   [](ModelTargets& t) -> double& { return t.cell.hand_damping_n_s_per_m; }});
  specs.push_back({"/contact/hand/effective_mass_kg", "kg", Interval::Closed(0.3, 75.0),
                   "ISO/TS 15066 Table A.3 gives 0.6 kg (hands and fingers) to 75 kg (thighs and "
                   "knees); 0.3 kg is half the lightest, and keeps the body part's integrator (10 sub-steps of 50 µs) stable with the "
                   "largest damping (c·h/m ≤ 0.83)",
                   "effective mass m_eff of the body part pushing the drill housing (default: "
                   "that of the case's body region /body_regions/human)",
                   "human_push",
                   [](ModelTargets& t) -> double& { return t.cell.hand_body.effective_mass_kg; }});
  specs.push_back({"/contact/hand_plate/stiffness_n_per_m", "N/m", Interval::Closed(1e3, 1.5e6),
                   kTissueStiffnessWhy,
                   "tissue spring k of the body part resting on the plate (channel hand_plate; "
                   "default: the effective spring constant of /body_regions/hand_plate)",
                   "hand_on_plate",
                   [](ModelTargets& t) -> double& {
                     return t.cell.plate_hand.body.spring_constant_n_per_m;
                   }});
  specs.push_back({"/contact/hand_plate/damping_n_s_per_m", "N·s/m", Interval::Closed(0.0, 5e3),
                   kTissueDampingWhy,
                   "tissue damping c of the body part resting on the plate (default 50 N·s/m)",
                   "hand_on_plate",
                   [](ModelTargets& t) -> double& { return t.cell.plate_hand.damping_n_s_per_m; }});

  specs.push_back({"/estimator/bandwidth_per_s", "1/s", Interval::Closed(1.0, 1000.0),
                   "below 1 1/s the estimate lags the force by more than a second, longer than "
                   "the task's phases; at 1000 1/s it settles within one 1 ms control tick, the "
                   "fastest a sampled estimator can follow (momentum observers on "
                   "torque-sensing arms use 10-200 1/s)",
                   "bandwidth K_O of the robot's external-wrench estimator, a first-order low "
                   "pass of the true wrench (default 100 1/s)",
                   "",
                   [](ModelTargets& t) -> double& { return t.world.wrench_observer_gain_per_s; }});

  specs.push_back({"/robot/communication_reflex_ticks", "ticks", Interval::Closed(1.0, 1000.0),
                   "a count of 1 ms control ticks: at least one; above 1000 (a second without "
                   "commands) no robot keeps moving",
                   "consecutive ticks without a new command after which the robot's "
                   "communication reflex stops the run; acts only in a case with a command-link "
                   "fault (control_latency, missed_ticks, control_jitter), where commands can "
                   "fail to arrive (default 20)",
                   "",
                   [](ModelTargets& t) -> double& { return t.world.communication_reflex_ticks; },
                   /*integer=*/true});

  specs.push_back({"/task/engage_force_n", "N", Interval::OpenClosed(5.0, 100.0),
                   "at or below the contact-loss detector's 5 N the task would detect a loss as "
                   "soon as it starts unscrewing; 100 N is ten times the screw's 10 N engage "
                   "threshold (the paper uses 15 N)",
                   "f_engage: the sensed axial force that starts the drill; with the "
                   "pose-offset strategy it sets how deep the reference sits below the head "
                   "(f_engage / controller stiffness), i.e. where the reference is when the "
                   "contact is lost (default 15 N)",
                   "",
                   [](ModelTargets& t) -> double& { return t.task.engage_force_n; }});
  specs.push_back({"/task/engage_speed_m_per_s", "m/s", Interval::OpenClosed(0.0, 0.05),
                   "the reference moves into the head at this speed; above 50 mm/s it would pass "
                   "the 3.7 mm head in under 0.1 s, an impact rather than an engagement",
                   "speed at which the desired pose moves into the head while engaging "
                   "(pose-offset strategy; default 0.003 m/s)",
                   "",
                   [](ModelTargets& t) -> double& { return t.task.engage_speed_m_per_s; }});
  specs.push_back({"/task/engage_force_rate_n_per_s", "N/s", Interval::OpenClosed(0.0, 100.0),
                   "above 100 N/s the desired force would reach f_engage within 0.15 s, a step "
                   "for the torque-rate limit the ramp exists for",
                   "rate at which the desired force ramps up to f_engage (force-loop strategy; "
                   "default 5 N/s)",
                   "",
                   [](ModelTargets& t) -> double& { return t.task.engage_force_rate_n_per_s; }});
  specs.push_back({"/task/force_feedback_gain_m_per_n_s", "m/(N·s)", Interval::Closed(0.0, 0.01),
                   "0 is a pure feed-forward of the expected rise; gain × the controllers' "
                   "translational stiffness (1000-3000 N/m) is the rate of this force loop, "
                   "which at 0.01 m/(N·s) reaches 10-30 1/s, a tenth of the default estimator's "
                   "bandwidth it acts through",
                   "while unscrewing, the desired pose rises with the expected screw rise plus "
                   "gain·(f_sensed − f_engage) (pose-offset strategy; default 0.0005 m/(N·s))",
                   "",
                   [](ModelTargets& t) -> double& { return t.task.force_feedback_gain_m_per_n_s; }});

  specs.push_back({"/push/ramp_up_s", "s", Interval::OpenClosed(0.0, 2.0),
                   "a person's deliberate push reaches its force in a few tenths of a second; "
                   "over 2 s it is no longer a push but a lean",
                   "time over which the person's arm force rises to the push's force limit "
                   "(default 0.25 s)",
                   "human_push",
                   [](ModelTargets& t) -> double& { return t.cell.push_ramp_up_s; }});
  specs.push_back({"/push/stall_force_fraction", "1", Interval::OpenClosed(0.0, 1.0),
                   "a fraction of the push's force limit, which the arm never exceeds, so at "
                   "most 1 (at 1 the push holds only when the body part has stopped at the full "
                   "force)",
                   "the push holds once the arm force reaches this fraction of its force limit "
                   "(the arm is stalled; the other hold condition is the push's "
                   "max_displacement_m; default 0.99)",
                   "human_push",
                   [](ModelTargets& t) -> double& { return t.cell.push_stall_force_fraction; }});
  return specs;
}

bool HasFault(const Scenario& scenario, const std::string& type) {
  return std::any_of(scenario.faults.begin(), scenario.faults.end(),
                     [&](const FaultSpec& f) { return f.type == type; });
}

}  // namespace

const std::vector<ModelParamSpec>& ModelParamSpecs() {
  static const std::vector<ModelParamSpec> specs = MakeSpecs();
  return specs;
}

const ModelParamSpec* FindModelParam(const std::string& pointer) {
  for (const ModelParamSpec& s : ModelParamSpecs()) {
    if (s.pointer == pointer) return &s;
  }
  return nullptr;
}

void ApplyModelParams(const std::map<std::string, double>& values, ModelTargets targets) {
  for (const auto& [pointer, value] : values) {
    const ModelParamSpec* spec = FindModelParam(pointer);
    FB_CHECK(spec != nullptr, "unknown model parameter " << pointer);
    spec->field(targets) = value;
  }
}

nlohmann::json EffectiveModelJson(ModelTargets targets, const Scenario& scenario) {
  nlohmann::json out = nlohmann::json::object();
  for (const ModelParamSpec& spec : ModelParamSpecs()) {
    const bool present = spec.requires_fault.empty() || HasFault(scenario, spec.requires_fault);
    const double value = spec.field(targets);
    out[nlohmann::json::json_pointer(spec.pointer)] =
        !present       ? nlohmann::json(nullptr)
        : spec.integer ? nlohmann::json(static_cast<long long>(value))
                       : nlohmann::json(value);
  }
  return out;
}

}  // namespace faultbench

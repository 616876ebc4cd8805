#include "harness/metrics_table.h"

#include <sstream>
#include <stdexcept>

namespace tebench {

namespace {

using K = CompareRule::Kind;
using O = ColumnOrigin;

// Tolerances of `tebench compare`. They allow for re-running converged methods on another machine
// (BLAS, compiler: ~1e-8) and for the evaluator's resampling error (identical for identical
// profiles), and are far below any change of a transcription or grid (>= 1e-6 relative on the
// catalogue problems). Energy is the small term of the cost at small eps2 (and at eps2 = 0 only T
// is optimised): looser. Time and energy trade against each other at fixed eps2, so their changes
// are reported, not failing; the cost (the objective) and the torque violation fail when worse.
constexpr CompareRule kCostRule{K::kRelative, 1e-4, true, true, "--cost-rtol"};
constexpr CompareRule kTimeRule{K::kRelative, 1e-4, false, true, "--time-rtol"};
constexpr CompareRule kEnergyRule{K::kRelative, 1e-3, false, true, "--energy-rtol"};
constexpr CompareRule kViolationRule{K::kAbsolute, 1e-4, true, false, "--violation-atol"};
// A case feasible in RUN_A and infeasible in RUN_B is a regression, whatever the size of the change.
constexpr CompareRule kFeasibleRule{K::kFlag, 0.0, true, true, ""};

double iterationsOf(const Metrics&, const Solution& s) { return s.iterations; }

const std::vector<ResultColumn> kColumns = {
    {"problem", "", "problem name (catalogue name or the problem file's `name`)", O::kCase},
    {"method", "", "method label of the sweep (the registry name unless the sweep sets `label`)", O::kCase},
    {"method_name", "", "method name in the registry (`tebench list`)", O::kCase},
    {"eps2", "1/(N·m)²", "ε², the weight of the energy term in J", O::kCase},
    {"status", "",
     "the method's status (solved, acceptable, not_applicable, iteration_limit, time_limit, infeasible, "
     "numerical_failure, error) or the harness's (crashed, timeout); `error` also when the evaluator rejected "
     "the profile of a solved case",
     O::kCase},
    {"motion_time", "s", "motion time T, measured by the evaluator", O::kEvaluator, Better::kLower, kTimeRule, true,
     false, [](const Metrics& m, const Solution&) { return m.motion_time; }},
    {"cost", "s", "cost J = T + ε² · energy, measured", O::kEvaluator, Better::kLower, kCostRule, true, false,
     [](const Metrics& m, const Solution&) { return m.cost; }},
    {"gap", "",
     "cost / best_cost − 1 (null without a cost or a best cost); negative only for an infeasible case (below the "
     "best feasible cost)",
     O::kHarness, Better::kLower},
    {"best_cost", "s", "lowest cost among the solved/acceptable, feasible cases of the same (problem, ε²)",
     O::kHarness},
    {"energy", "(N·m)²·s", "∫ τᵀτ dt, measured", O::kEvaluator, Better::kLower, kEnergyRule, true, false,
     [](const Metrics& m, const Solution&) { return m.energy; }},
    {"peak_torque", "N·m", "max over t and i of |τᵢ|", O::kEvaluator, Better::kNeither, {}, true, false,
     [](const Metrics& m, const Solution&) { return m.peak_torque; }},
    {"rms_torque", "N·m", "√(energy / T)", O::kEvaluator, Better::kNeither, {}, true, false,
     [](const Metrics& m, const Solution&) { return m.rms_torque; }},
    {"tau_dot_sq_integral", "(N·m)²/s",
     "Σ |Δτ|² / Δt over the evaluator's grid, ≈ ∫ |τ̇|² dt (grows without bound under refinement when τ jumps)",
     O::kEvaluator, Better::kLower, {}, true, false,
     [](const Metrics& m, const Solution&) { return m.tau_dot_sq_integral; }},
    {"peak_tau_dot", "N·m/s", "max |Δτ| / Δt over the evaluator's grid (grid-limited when τ jumps)", O::kEvaluator,
     Better::kLower, {}, true, false, [](const Metrics& m, const Solution&) { return m.peak_tau_dot; }},
    {"torque_total_variation", "N·m", "Σₖ Σᵢ |Δτᵢ| over the evaluator's grid (converges under refinement)",
     O::kEvaluator, Better::kLower, {}, true, false,
     [](const Metrics& m, const Solution&) { return m.torque_total_variation; }},
    {"max_torque_violation", "", "max over t and i of the torque's excess over its limit, relative to |limit| (0 when feasible)",
     O::kEvaluator, Better::kLower, kViolationRule, true, false,
     [](const Metrics& m, const Solution&) { return m.max_torque_violation; }},
    {"max_velocity_violation", "", "the same for joint velocity limits (0 when feasible or without limits)",
     O::kEvaluator, Better::kLower, {}, true, false,
     [](const Metrics& m, const Solution&) { return m.max_velocity_violation; }},
    {"feasible", "",
     "true when max_torque_violation and max_velocity_violation are both at most the sweep's "
     "feasibility_tolerance (relative to the limit's magnitude; default 1e-6); null without a profile. Only "
     "feasible cases count for best_cost, gap rankings and the performance profile",
     O::kHarness, Better::kHigher, kFeasibleRule, true},
    {"eval_error_estimate", "", "the evaluator's own error: larger relative change of motion time and cost when its sub-sampling is doubled",
     O::kEvaluator, Better::kLower, {}, true, false,
     [](const Metrics& m, const Solution&) { return m.eval_error_estimate; }},
    {"start_speed", "path units/s", "ṡ at s = 0 of the profile (the problem asks for rest: 0)", O::kEvaluator, Better::kNeither,
     {}, true, false, [](const Metrics& m, const Solution&) { return m.start_speed; }},
    {"end_speed", "path units/s", "ṡ at s = s_f of the profile (the problem asks for rest: 0)", O::kEvaluator, Better::kNeither,
     {}, true, false, [](const Metrics& m, const Solution&) { return m.end_speed; }},
    {"iterations", "", "the method's iteration count (Ipopt iterations, shooting integrations, ...; -1: not reported)",
     O::kMethod, Better::kNeither, {}, true, true, iterationsOf},
    {"solve_time_s", "s", "wall-clock time of the solve (a warm-started sweep charges its set-up to the first ε²)",
     O::kMethod, Better::kLower, {}, true, false, [](const Metrics&, const Solution& s) { return s.solve_time_s; }},
    {"method_motion_time", "s", "the motion time the method claims (not the measured one)", O::kMethod,
     Better::kNeither, {}, true, false, [](const Metrics&, const Solution& s) { return s.motion_time; }},
    {"method_cost", "s", "the cost the method claims (not the measured one)", O::kMethod, Better::kNeither, {}, true,
     false, [](const Metrics&, const Solution& s) { return s.cost; }},
    {"options", "", "the options the sweep or the harness set, `k=v;k=v`", O::kCase},
    {"settings", "",
     "every documented option of the method with the value it ran with (grid sizes, tolerances, limits), `k=v;k=v`",
     O::kCase},
    {"eval_intervals", "", "uniform intervals of the evaluator's grid", O::kCase, Better::kNeither, {}, true, true},
    {"message", "", "the method's message (always set on failure)", O::kMethod},
    {"key", "",
     "hash of the case's inputs (problem file content, method, label, options, ε², grids, binary): resume key",
     O::kCase},
    // JSON-only for now: the committed reference run's CSV header is checked against this table
    // (tests/harness_test.cpp); they can join the CSV when results/default is refreshed.
    {"method_family", "",
     "the sweep entry's label before its `resolutions` expanded it into variants (the label itself otherwise): one "
     "line of the work-precision diagrams",
     O::kCase, Better::kNeither, {}, false},
    {"ref_error", "",
     "cost / J_ref − 1, signed, against the problem's stored reference for this ε² (docs/references.md; null "
     "without one): negative only for an infeasible case or within the reference's error bar",
     O::kHarness, Better::kNeither, {}, false},
    {"ref_time_error", "", "motion_time / T_ref − 1, signed, against the stored reference (null without one)",
     O::kHarness, Better::kNeither, {}, false},
    {"details", "",
     "object: the method's own numbers and text (e.g. Ipopt's status, nlp_variables, λ₁(0)); series are in the "
     "profile file",
     O::kMethod, Better::kNeither, {}, false},
    {"profile_file", "", "the case's profile, relative to the run folder (null without a profile)", O::kHarness,
     Better::kNeither, {}, false},
    {"tracking_peak_joint_error", "joint units",
     "closed-loop tracking (docs/tracking.md): max over the control samples and joints of |q_r,i − q_i|, "
     "over the motion and its tail",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.peak_joint_error; }},
    {"tracking_rms_joint_error", "joint units",
     "√(mean over the control samples of |q_r − q|²)",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.rms_joint_error; }},
    {"tracking_peak_tip_error", "mm",
     "max over the control samples of the tool point's distance from its reference (robots with "
     "kinematics)",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.peak_tip_error_mm; }},
    {"tracking_rms_tip_error", "mm",
     "RMS over the control samples of the tool point's distance from its reference",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.rms_tip_error_mm; }},
    {"tracking_final_joint_error", "joint units",
     "max over joints of |q_r,i − q_i| at the reference's end T",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.final_joint_error; }},
    {"tracking_final_tip_error", "mm",
     "the tool point's distance from its reference at T",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.final_tip_error_mm; }},
    {"tracking_settling_time", "s",
     "time after T until every joint error stays within the settling tolerance (null: not within the tail)",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.settling_time; }},
    {"tracking_peak_command_torque", "N·m",
     "max over samples and joints of the commanded torque (after saturation)",
     O::kTracking, Better::kNeither, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.peak_command_torque; }},
    {"tracking_saturated_time", "s",
     "time during which some commanded torque or motor voltage was clamped at its limit",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.saturated_time; }},
    {"tracking_peak_current", "A",
     "with motors: max armature current over samples and joints",
     O::kTracking, Better::kNeither, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.peak_current; }},
    {"tracking_peak_voltage", "V",
     "with motors: max commanded armature voltage",
     O::kTracking, Better::kNeither, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.peak_voltage; }},
    {"tracking_copper_loss", "J",
     "with motors: Σᵢ ∫ R iᵢ² dt over the simulation (the paper's motor heating)",
     O::kTracking, Better::kLower, {}, false, false,
     [](const Metrics& m, const Solution&) { return m.tracking.copper_loss; }},
};

}  // namespace

const std::vector<ResultColumn>& resultColumns() { return kColumns; }

const ResultColumn* findColumn(const std::string& name) {
  for (const auto& c : kColumns)
    if (name == c.name) return &c;
  return nullptr;
}

const ResultColumn& column(const std::string& name) {
  const ResultColumn* c = findColumn(name);
  if (c == nullptr) throw std::logic_error("no result column '" + name + "' in harness/metrics_table.cpp");
  return *c;
}

std::string toString(Better b) {
  switch (b) {
    case Better::kLower:
      return "lower";
    case Better::kHigher:
      return "higher";
    case Better::kNeither:
      break;
  }
  return "–";
}

std::string describe(const CompareRule& r) {
  if (r.kind == CompareRule::Kind::kNone) return "–";
  if (r.kind == CompareRule::Kind::kFlag) return r.worse_fails ? "flag, worse fails" : "flag, reported";
  std::ostringstream os;
  os << (r.kind == CompareRule::Kind::kRelative ? "relative " : "absolute ") << r.tolerance << " (`" << r.option
     << "`), " << (r.worse_fails ? "worse fails" : "reported");
  return os.str();
}

std::string columnReferenceMarkdown() {
  static const char* origins[] = {"case", "evaluator", "method", "harness", "tracking"};
  std::ostringstream md;
  md << "| column | in CSV | unit | set by | better | `compare` | meaning |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : kColumns) {
    md << "| `" << c.name << "` | " << (c.csv ? "yes" : "no") << " | " << (*c.unit ? c.unit : "–") << " | "
       << origins[static_cast<int>(c.origin)] << " | " << toString(c.better) << " | " << describe(c.compare) << " | "
       << c.meaning << " |\n";
  }
  return md.str();
}

}  // namespace tebench

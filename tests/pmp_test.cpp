// Pontryagin shooting (methods/pmp): closed forms, gravity, the two-link arm, failure statuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "harness/evaluator.h"
#include "harness/registry.h"
#include "methods/pmp/pmp.h"
#include "problems/paths.h"
#include "problems/planar2r.h"
#include "problems/point_mass.h"
#include "problems/problem_file.h"
#include "tests/testing/closed_forms.h"
#include "tests/testing/test_size.h"

namespace tebench {
namespace {

bool ok(const Solution& s) { return s.status == Status::kSolved || s.status == Status::kAcceptable; }

// The tests below check the shooting itself (closed forms, invariants, continuation): they run
// without the final check, which reports an excess between the samples as `acceptable` instead
// of flagging it (measured up to 2e-5 on the point mass at eps2 = 5e-3, where the evaluator
// agrees: FinalCheckMeasuresWhatTheEvaluatorMeasures, which tests the check at the defaults).
PmpOptions shooting() {
  PmpOptions o;
  o.final_check = false;
  return o;
}

// A detail series, or the values of the typed multiplier series of that name ("mu", against t).
const std::vector<double>& series(const Solution& s, const std::string& key) {
  static const std::vector<double> empty;
  if (const MultiplierSeries* m = s.details.multiplier(key)) return m->value;
  auto it = s.details.series.find(key);
  return it == s.details.series.end() ? empty : it->second;
}

// The times of the arc switches (Details::switches).
std::vector<double> switchTimes(const Solution& s) {
  std::vector<double> t;
  for (const SwitchPoint& w : s.details.switches) t.push_back(w.t);
  return t;
}

PathProblem pointMass(double mass, double D, double gravity_force, double tau_min, double tau_max) {
  Limits lim;
  lim.tau_min = VectorXd::Constant(1, tau_min);
  lim.tau_max = VectorXd::Constant(1, tau_max);
  return PathProblem("point-mass-test", std::make_unique<PointMass>(mass, gravity_force),
                     std::make_unique<JointLinePath>(VectorXd::Zero(1), VectorXd::Constant(1, D)), lim);
}

// The two-link-line arm in a vertical plane (gravity along -y): g(s) and g'(s) are non-zero.
PathProblem verticalTwoLink() {
  Planar2RParams p;
  p.gravity = 9.81;
  Limits lim;
  lim.tau_max = Eigen::Vector2d(40.0, 20.0);
  lim.tau_min = -lim.tau_max;
  return PathProblem("two-link-line-vertical", std::make_unique<Planar2R>(p),
                     std::make_unique<Planar2RLinePath>(1.0, 1.0, Eigen::Vector2d(1.6, 0.4),
                                                        Eigen::Vector2d(0.4, 1.6), +1),
                     lim);
}

// Tolerances of the checks below, with where they come from:
// The default CVODE rtol is 1e-10; H = 1 + ... is O(1), so its drift is a few rtol (observed
// ~1e-9 over the whole trajectory). 1e-7 leaves two orders of margin.
constexpr double kHDriftTol = 1e-7;
// The evaluator takes b = s'^2 linear in s between the returned samples (about 2000 in time plus
// CVODE's steps); its cost error is second order in the spacing (observed < 1e-6 relative).
constexpr double kEvalCostRel = 1e-5;

// ---------------------------------------------------------------------------------------------
// Point mass: the closed forms, saturated (eps2 F^2 < 1) and unsaturated regimes.

// The final check reads the returned arcs as the evaluator does: with the check off, the excess
// it records is the evaluator's (up to their different sample points); with it on (the default),
// a `solved` answer is feasible as the evaluator measures it, and an excess makes it `acceptable`
// with the excess, joint and s in the message. The point mass starts and ends on bound arcs: before
// their rest ends kept their samples away (docs/method-pmp.md, "Output") and rtol 1e-11, the check
// measured 2.1e-5 at eps2 = 5e-3 and 7.9e-6 at 1e-3 (flagged); now all four are solved, <= 4.5e-8.
TEST(Pmp, FinalCheckMeasuresWhatTheEvaluatorMeasures) {
  const PathProblem pm = loadProblem("point-mass");
  const std::vector<double> eps2 = {0.1, 0.01, 5e-3, 1e-3};
  PmpOptions off;
  off.final_check = false;
  const std::vector<Solution> raw = solvePmpSweep(pm, eps2, off);
  const std::vector<Solution> checked = solvePmpSweep(pm, eps2);
  for (size_t k = 0; k < eps2.size(); ++k) {
    SCOPED_TRACE("eps2 = " + std::to_string(eps2[k]));
    ASSERT_TRUE(ok(raw[k])) << raw[k].message;
    const Metrics m = evaluate(pm, raw[k], eps2[k]);
    ASSERT_TRUE(m.valid) << m.error;
    const double c = raw[k].details.numbers.at("checked_torque_violation");
    std::printf("pmp point-mass eps2 = %g: checked %.3e, evaluator %.3e (%s)\n", eps2[k], c, m.max_torque_violation,
                toString(raw[k].status));
    EXPECT_NEAR(c, m.max_torque_violation, 0.05 * m.max_torque_violation + 1e-9);
    EXPECT_EQ(checked[k].status, Status::kSolved) << checked[k].message;
    if (checked[k].status == Status::kSolved) {
      const Metrics mc = evaluate(pm, checked[k], eps2[k]);
      ASSERT_TRUE(mc.valid) << mc.error;
      EXPECT_LE(mc.max_torque_violation, 1e-6);
    } else {
      // flagged: not solved, the profile kept, the excess and where named
      EXPECT_EQ(checked[k].status, Status::kAcceptable) << checked[k].message;
      EXPECT_FALSE(checked[k].s.empty());
      EXPECT_NE(checked[k].message.find("exceeds the limits by"), std::string::npos) << checked[k].message;
      EXPECT_NE(checked[k].message.find("on joint 1 at s = "), std::string::npos) << checked[k].message;
      EXPECT_GT(m.max_torque_violation, 1e-6);
    }
  }
}

TEST(Pmp, PointMassClosedFormBothRegimes) {
  const double m = 2.0, D = 1.5, F = 10.0;
  const PathProblem pm = loadProblem("point-mass");
  const std::vector<double> eps2 = {1.0, 0.1, 0.02, 0.01, 5e-3, 1e-3, 5e-4, 1e-4};
  const std::vector<Solution> sols = solvePmpSweep(pm, eps2, shooting());
  ASSERT_EQ(sols.size(), eps2.size());
  for (size_t k = 0; k < eps2.size(); ++k) {
    const Solution& s = sols[k];
    SCOPED_TRACE("eps2 = " + std::to_string(eps2[k]));
    ASSERT_TRUE(ok(s)) << s.message;
    const auto cf = closed_form::pointMassTimeEnergy(m, D, F, eps2[k]);
    EXPECT_NEAR(s.cost, cf.cost, 1e-6 * cf.cost);
    EXPECT_NEAR(s.motion_time, cf.motion_time, 1e-6 * cf.motion_time);
    const Metrics me = evaluate(pm, s, eps2[k]);
    ASSERT_TRUE(me.valid) << me.error;
    EXPECT_NEAR(me.cost, cf.cost, 1e-6 * cf.cost);
    EXPECT_LT(s.details.numbers.at("H_drift"), kHDriftTol);
    // Arc structure: bound-interior-bound exactly when the closed form saturates.
    const std::string arcs = s.details.text.at("arc_sequence");
    if (cf.saturated && eps2[k] * F * F < 0.99) {
      EXPECT_EQ(arcs, "upper interior lower");
      const auto sw = switchTimes(s);
      ASSERT_EQ(sw.size(), 2u);
      EXPECT_NEAR(sw[0], cf.saturated_time, 1e-7 * cf.motion_time);
      EXPECT_NEAR(sw[1], cf.motion_time - cf.saturated_time, 1e-7 * cf.motion_time);
    } else if (!cf.saturated) {
      EXPECT_EQ(arcs, "interior");
    }
    // For the point mass lambda1 is constant and lambda2 linear in t (no bound depends on s, s').
    const auto& l1 = series(s, "lambda1");
    EXPECT_NEAR(l1.front(), l1.back(), 1e-8 * std::abs(l1.front()));
  }
}

TEST(Pmp, PointMassStartMatchesPaperEq26) {
  // No gravity: interior start lambda2(0) = -2 eps |m|, bound start -(1 + eps2 m^2 u^2)/u.
  const PathProblem pm = loadProblem("point-mass");
  const double m = 2.0, F = 10.0;
  for (double eps2 : {0.1, 1e-3}) {
    const Solution s = solvePmp(pm, eps2, shooting());
    ASSERT_TRUE(ok(s)) << s.message;
    const double eps = std::sqrt(eps2), umax = F / m;
    const bool interior = 1.0 / (eps * m) <= umax;
    const double l2 = interior ? -2.0 * eps * m : -(1.0 + eps2 * m * m * umax * umax) / umax;
    EXPECT_NEAR(s.details.numbers.at("lambda2_0"), l2, 1e-14 * std::abs(l2));
    EXPECT_NEAR(s.details.numbers.at("u_0"), interior ? 1.0 / (eps * m) : umax, 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// Gravity. A constant force f on the point mass with limits [f - F, f + F] is the gravity-free
// problem in disguise: tau = m u + f and integral u dt = 0 (rest to rest) give
//   J = (1 + eps2 f^2) [T + eps2' integral (m u)^2 dt],  eps2' = eps2 / (1 + eps2 f^2),
// with |m u| <= F: exactly the closed form at eps2', scaled by (1 + eps2 f^2).

TEST(Pmp, PointMassConstantGravityIsExactChangeOfVariables) {
  const double m = 2.0, D = 1.5, F = 10.0, f = 6.0;
  const PathProblem pm = pointMass(m, D, f, f - F, f + F);
  const std::vector<double> eps2 = {1.0, 0.05, 0.01, 1e-3, 1e-4};
  const std::vector<Solution> sols = solvePmpSweep(pm, eps2, shooting());
  for (size_t k = 0; k < eps2.size(); ++k) {
    const Solution& s = sols[k];
    SCOPED_TRACE("eps2 = " + std::to_string(eps2[k]));
    ASSERT_TRUE(ok(s)) << s.message;
    const double scale = 1.0 + eps2[k] * f * f;
    const auto cf = closed_form::pointMassTimeEnergy(m, D, F, eps2[k] / scale);
    EXPECT_NEAR(s.cost, scale * cf.cost, 1e-6 * scale * cf.cost);
    EXPECT_NEAR(s.motion_time, cf.motion_time, 1e-6 * cf.motion_time);
    const Metrics me = evaluate(pm, s, eps2[k]);
    ASSERT_TRUE(me.valid) << me.error;
    EXPECT_NEAR(me.cost, scale * cf.cost, 1e-6 * scale * cf.cost);
    EXPECT_LT(s.details.numbers.at("H_drift"), kHDriftTol);
    // Interior start with gravity: u(0) = sqrt((1 + eps2 g.g) / (eps2 m.m)) when within bounds.
    const double u_int = std::sqrt(scale / (eps2[k] * m * m));
    const double umax = F / m;
    EXPECT_NEAR(s.details.numbers.at("u_0"), std::min(u_int, umax), 1e-12 * umax);
  }
}

// g(s) varies along the path of the vertical arm, so g'(s) enters the costates. Two checks that
// do not trust the method: H stays 0 (it drifts if a costate equation is wrong), and at an
// unsaturated eps2 the returned profile is a stationary point of the evaluator's cost under
// smooth perturbations b(s) -> b(s) (1 + delta phi(s)).
TEST(Pmp, VerticalArmWithGravityIsStationaryAndConservesH) {
  const PathProblem pb = verticalTwoLink();
  const std::vector<double> eps2 = {0.1, 1e-2, 1e-3, 1e-4, 1e-5};
  const std::vector<Solution> sols = solvePmpSweep(pb, eps2, shooting());
  for (size_t k = 0; k < eps2.size(); ++k) {
    SCOPED_TRACE("eps2 = " + std::to_string(eps2[k]));
    const Solution& s = sols[k];
    ASSERT_TRUE(ok(s)) << s.message;
    EXPECT_LT(s.details.numbers.at("H_drift"), kHDriftTol);
    const Metrics me = evaluate(pb, s, eps2[k]);
    ASSERT_TRUE(me.valid) << me.error;
    EXPECT_NEAR(me.cost, s.cost, kEvalCostRel * s.cost);
    for (double mu : series(s, "mu")) EXPECT_GE(mu, -1e-9);
  }
  // Stationarity at eps2 = 0.1 (interior arc only: every perturbation is admissible).
  const Solution& s = sols[0];
  ASSERT_EQ(s.details.text.at("arc_sequence"), "interior");
  const double sf = pb.length();
  EvalOptions eo;
  eo.intervals = 4000;
  const double J0 = evaluate(pb, s, eps2[0], eo).cost;
  const double delta = 1e-2;
  for (int mode = 1; mode <= 3; ++mode) {
    auto perturbed = [&](double d) {
      Solution p = s;
      for (size_t i = 0; i < p.s.size(); ++i)
        p.sdot[i] *= std::sqrt(1.0 + d * std::sin(mode * M_PI * p.s[i] / sf));
      return evaluate(pb, p, eps2[0], eo).cost;
    };
    const double Jp = perturbed(delta), Jm = perturbed(-delta);
    const double slope = (Jp - Jm) / (2.0 * delta), curvature = (Jp + Jm - 2.0 * J0) / (delta * delta);
    ASSERT_GT(curvature, 0.0) << "mode " << mode;
    // The minimiser along this direction sits at delta* = -slope / curvature; a wrong costate
    // equation (e.g. a missing g' term) moves it to O(1e-2..1e-1).
    EXPECT_LT(std::abs(slope / curvature), 1e-4) << "mode " << mode << " slope " << slope;
  }
}

// ---------------------------------------------------------------------------------------------
// The two-link arm of the paper (horizontal plane).

class PmpTwoLink : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    problem_ = std::make_unique<PathProblem>(loadProblem("two-link-line"));
    sols_ = solvePmpSweep(*problem_, eps2_, shooting());
  }
  static void TearDownTestSuite() { problem_.reset(); sols_.clear(); }
  static inline const std::vector<double> eps2_ = {1e-1, 1e-2, 1e-3, 1e-4, 5.8e-5, 1e-5};
  static inline std::unique_ptr<PathProblem> problem_;
  static inline std::vector<Solution> sols_;
};

TEST_F(PmpTwoLink, SolvesAndTheEvaluatorAgrees) {
  for (size_t k = 0; k < eps2_.size(); ++k) {
    const Solution& s = sols_[k];
    SCOPED_TRACE("eps2 = " + std::to_string(eps2_[k]));
    ASSERT_TRUE(ok(s)) << s.message;
    // converged (acceptable only where the final check, off here, measured an excess)
    if (s.status == Status::kAcceptable) {
      EXPECT_NE(s.message.find("final check off"), std::string::npos) << s.message;
    }
    const Metrics me = evaluate(*problem_, s, eps2_[k]);
    ASSERT_TRUE(me.valid) << me.error;
    EXPECT_NEAR(me.cost, s.cost, kEvalCostRel * s.cost);
    EXPECT_NEAR(me.motion_time, s.motion_time, kEvalCostRel * s.motion_time);
    // The trajectory saturates exactly (tau_i = limit on bound arcs); the evaluator's constant-s''
    // intervals between samples misplace s'' by O(spacing * ds''/ds): first order, ~1e-3 at 2000
    // samples (0.1 with samples = 200, see PmpOptions::samples).
    EXPECT_LT(me.max_torque_violation, 3e-3);
    EXPECT_LT(s.details.numbers.at("H_drift"), kHDriftTol);
    std::cout << "two-link-line eps2 = " << eps2_[k] << ": cost " << std::setprecision(10) << s.cost
              << " (evaluator " << me.cost << "), T = " << s.motion_time << ", lambda1(0) = "
              << s.details.numbers.at("lambda1_0") << ", arcs: " << s.details.text.at("arc_sequence")
              << ", iterations " << s.iterations << "\n";
  }
  // More weight on energy, slower motion (paper Fig. 4).
  for (size_t k = 1; k < eps2_.size(); ++k) EXPECT_LT(sols_[k].motion_time, sols_[k - 1].motion_time);
}

TEST_F(PmpTwoLink, ControlIsContinuousAndSaturatesAtSmallEps) {
  const Limits& lim = problem_->limits();
  for (size_t k = 0; k < eps2_.size(); ++k) {
    const Solution& s = sols_[k];
    SCOPED_TRACE("eps2 = " + std::to_string(eps2_[k]));
    ASSERT_TRUE(ok(s)) << s.message;
    const auto& t = series(s, "t");
    const auto sw = switchTimes(s);
    bool saturated = false;
    for (int i = 0; i < 2; ++i) {
      const auto& tau = series(s, "tau_" + std::to_string(i));
      ASSERT_EQ(tau.size(), t.size());
      const double range = lim.tau_max[i] - lim.tau_min[i];
      double max_jump = 0.0, max_switch_jump = 0.0;
      for (size_t j = 1; j < tau.size(); ++j) {
        const double jump = std::abs(tau[j] - tau[j - 1]);
        if (t[j] == t[j - 1]) max_switch_jump = std::max(max_switch_jump, jump);  // both sides of a switch
        else max_jump = std::max(max_jump, jump);
      }
      // At an arc switch the control is continuous: the left and right torques agree to the
      // root-location accuracy (~1e-10 relative).
      EXPECT_LT(max_switch_jump, 1e-6 * range) << "joint " << i;
      // Between samples (CVODE's steps plus uniform time samples) tau moves by a small part of
      // its range: a bang-bang control would jump by the whole range at a switch.
      EXPECT_LT(max_jump, 0.05 * range) << "joint " << i;
      for (double x : tau) {
        EXPECT_LE(x, lim.tau_max[i] * (1.0 + 1e-9));
        EXPECT_GE(x, lim.tau_min[i] * (1.0 + 1e-9));
        if (std::abs(x - lim.tau_max[i]) < 1e-9 * range || std::abs(x - lim.tau_min[i]) < 1e-9 * range)
          saturated = true;
      }
    }
    if (eps2_[k] <= 1e-4) {
      EXPECT_TRUE(saturated) << "no torque saturates at small eps (paper, Fig. 3)";
      EXPECT_GE(sw.size(), 2u);
    }
    if (eps2_[k] >= 1e-2) {
      EXPECT_FALSE(saturated);
      EXPECT_EQ(s.details.text.at("arc_sequence"), "interior");
    }
  }
}

TEST_F(PmpTwoLink, MultiplierIsNonNegativeAndContinuous) {
  for (size_t k = 0; k < eps2_.size(); ++k) {
    const Solution& s = sols_[k];
    SCOPED_TRACE("eps2 = " + std::to_string(eps2_[k]));
    ASSERT_TRUE(ok(s)) << s.message;
    const auto& mu = series(s, "mu");
    const auto& t = series(s, "t");
    const auto& arc = series(s, "arc");
    ASSERT_EQ(mu.size(), t.size());
    double mu_max = 0.0;
    for (double x : mu) mu_max = std::max(mu_max, x);
    if (eps2_[k] <= 1e-4) {
      ASSERT_GT(mu_max, 0.0);
    }
    for (size_t j = 0; j < mu.size(); ++j) {
      EXPECT_GE(mu[j], -1e-9 * std::max(mu_max, 1e-300)) << "t = " << t[j];
      if (arc[j] == 0.0) {
        EXPECT_EQ(mu[j], 0.0);
      }
    }
    // Continuity: mu vanishes at the junctions (both sides of every switch agree), and does not
    // jump between samples.
    for (size_t j = 1; j < mu.size(); ++j) {
      if (t[j] == t[j - 1]) {
        EXPECT_LT(std::abs(mu[j] - mu[j - 1]), 1e-6 * mu_max) << "switch at " << t[j];
      }
      EXPECT_LT(std::abs(mu[j] - mu[j - 1]), 0.05 * mu_max + 1e-300) << "t = " << t[j];
    }
  }
}

TEST_F(PmpTwoLink, ApproachesBangBangAsEpsVanishes) {
  // Continue further down from the sweep's last value; the motion time must fall to the
  // time-optimal one (from the bangbang method when it exists, else the PMP values flatten out).
  // These are the method's own times: the evaluator's uniform grid adds ~5e-7 relative at the
  // near-corners of b(s) that the switches make at small eps.
  PmpOptions o = shooting();
  o.lambda1_guess = sols_.back().details.numbers.at("lambda1_0");
  const std::vector<double> small = {1e-5, 1e-6, 1e-7, 1e-9, 1e-11};
  const std::vector<Solution> s = solvePmpSweep(*problem_, small, o);
  for (size_t k = 0; k < small.size(); ++k) ASSERT_TRUE(ok(s[k])) << small[k] << ": " << s[k].message;
  // T(eps2) - T* shrinks in proportion to eps2 (observed ~8 eps2 s): strictly decreasing while the
  // gap is far above the integration accuracy (rtol 1e-10).
  for (size_t k = 1; k < 3; ++k) EXPECT_LT(s[k].motion_time, s[k - 1].motion_time);
  const double T_last = s.back().motion_time;
  EXPECT_LT(std::abs(s[3].motion_time - T_last), 1e-8 * T_last);
  try {
    const MethodInfo& bb = findMethod("bangbang");
    const Solution tb = bb.make({})->solve(*problem_, 0.0);
    ASSERT_TRUE(ok(tb)) << tb.message;
    // Both to ~1e-10 integration accuracy; 1e-8 relative leaves margin.
    EXPECT_GE(T_last, tb.motion_time * (1.0 - 1e-8));
    EXPECT_NEAR(T_last, tb.motion_time, 1e-8 * tb.motion_time);
    EXPECT_GT(s[0].motion_time - tb.motion_time, 1e-5);  // eps2 = 1e-5 is measurably slower
    std::cout << std::setprecision(12) << "T(eps2 = 1e-5) = " << s[0].motion_time
              << ", T(eps2 = 1e-11) = " << T_last << ", bang-bang T = " << tb.motion_time << "\n";
  } catch (const InputError&) {
    std::cout << "bangbang method not built: compared the PMP motion times only\n";
  }
}

TEST_F(PmpTwoLink, WarmStartedSolveReproducesTheSweep) {
  // One solve per eps2 warm-started from the sweep's lambda1(0) (the benchmark's case).
  for (size_t k = 0; k < eps2_.size(); ++k) {
    PmpOptions o = shooting();
    o.lambda1_guess = sols_[k].details.numbers.at("lambda1_0");
    const Solution s = solvePmp(*problem_, eps2_[k], o);
    ASSERT_TRUE(ok(s)) << s.message;
    EXPECT_LE(s.iterations, 4);
    EXPECT_NEAR(s.cost, sols_[k].cost, 1e-9 * s.cost);
    // The recording run replays the converged shooting run call for call (run()).
    EXPECT_GT(s.details.numbers.at("recording_calls"), 100.0);
    EXPECT_EQ(s.details.numbers.at("replayed_calls"), s.details.numbers.at("recording_calls"));
  }
}

// The recording depends on the converged lambda1(0) alone, not on the shooting history before it:
// the sweep's answer at eps2 = 1e-3 (continuation, bracketing and Brent runs before its converged
// run) and a warm solve from its lambda1(0) (one shooting run) are the same bit for bit, each
// recording replayed from its own last run.
TEST_F(PmpTwoLink, RecordingDependsOnTheConvergedRunAlone) {
  const size_t k = 2;  // eps2 = 1e-3
  PmpOptions o = shooting();
  o.lambda1_guess = sols_[k].details.numbers.at("lambda1_0");
  const Solution warm = solvePmp(*problem_, eps2_[k], o);
  ASSERT_TRUE(ok(warm)) << warm.message;
  ASSERT_EQ(warm.details.numbers.at("replayed_calls"), warm.details.numbers.at("recording_calls"));
  ASSERT_EQ(warm.details.numbers.at("lambda1_0"), sols_[k].details.numbers.at("lambda1_0"));
  ASSERT_EQ(warm.s.size(), sols_[k].s.size());
  for (size_t i = 0; i < warm.s.size(); ++i) {
    EXPECT_EQ(warm.s[i], sols_[k].s[i]);
    EXPECT_EQ(warm.sdot[i], sols_[k].sdot[i]);
    EXPECT_EQ(warm.sddot[i], sols_[k].sddot[i]);
  }
  EXPECT_EQ(warm.cost, sols_[k].cost);
  EXPECT_EQ(series(warm, "H"), series(sols_[k], "H"));
}

TEST_F(PmpTwoLink, SweepOrderDoesNotMatter) {
  const std::vector<double> shuffled = {1e-3, 1e-5, 1e-1};
  const std::vector<Solution> s = solvePmpSweep(*problem_, shuffled, shooting());
  ASSERT_EQ(s.size(), 3u);
  const double expect[3] = {sols_[2].cost, sols_[5].cost, sols_[0].cost};
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(ok(s[k])) << s[k].message;
    EXPECT_NEAR(s[k].cost, expect[k], 1e-8 * expect[k]);
    EXPECT_DOUBLE_EQ(s[k].details.numbers.at("eps2"), shuffled[k]);
  }
}

// ---------------------------------------------------------------------------------------------
// Ordinary user problems (issue 12): a joint spline with gravity, a tip line through zero-inertia
// points, the PUMA 560. References: ipopt (the s-domain transcription, an independent method) at
// N = 2000.

// A two-link arm in a vertical plane on a natural cubic joint spline.
PathProblem twoLinkJointSpline() {
  return parseProblem(R"({"name": "two-link-joint-spline", "description": "issue 12",
    "robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
              "masses": [1.0, 1.0], "inertias": [0.08, 0.08], "gravity": 9.81},
    "path": {"type": "joint_spline", "waypoints": [[0, 0], [1, 0.5], [1.5, 2.0]]},
    "limits": {"torque_max": [40.0, 20.0]}})",
                      "two-link-joint-spline");
}

// The two-link-line arm on a tip line that crosses two zero-inertia points (m_i(s) = 0).
PathProblem zeroInertiaTipLine() {
  return parseProblem(R"({"name": "two-link-line-zero-inertia", "description": "issue 12",
    "robot": {"type": "planar2r", "link_lengths": [1.0, 1.0], "com_distances": [0.5, 0.5],
              "masses": [1.0, 1.0], "inertias": [0.08, 0.08], "gravity": 0.0},
    "path": {"type": "planar2r_line", "start": [1.8, -0.2], "end": [-0.6, 1.2], "elbow": "up"},
    "limits": {"torque_max": [40.0, 20.0]}})",
                      "two-link-line-zero-inertia");
}

std::vector<Solution> ipoptReference(const PathProblem& pb, const std::vector<double>& eps2) {
  return findMethod("ipopt").make({{"N", "2000"}})->solveSweep(pb, eps2);
}

// ipopt at N = 2000 is first order in the grid on saturated arcs (docs/method-ipopt.md: 4.8e-4 at
// N = 1000 on two-link-line at eps2 = 0) and ~1e-6 where no bound is active; pmp is exact to its
// integration. 1e-3 relative covers the first-order error at N = 2000 with margin.
constexpr double kIpoptRefRel = 1e-3;

void expectMatchesIpopt(const PathProblem& pb, const std::vector<double>& eps2, const std::vector<Solution>& sols) {
  const std::vector<Solution> ref = ipoptReference(pb, eps2);
  for (size_t k = 0; k < eps2.size(); ++k) {
    SCOPED_TRACE(pb.name() + " at eps2 = " + std::to_string(eps2[k]));
    ASSERT_TRUE(ok(sols[k])) << toString(sols[k].status) << ": " << sols[k].message;
    ASSERT_TRUE(ok(ref[k])) << ref[k].message;
    const Metrics me = evaluate(pb, sols[k], eps2[k]), mr = evaluate(pb, ref[k], eps2[k]);
    ASSERT_TRUE(me.valid) << me.error;
    ASSERT_TRUE(mr.valid) << mr.error;
    EXPECT_NEAR(me.cost, sols[k].cost, kEvalCostRel * sols[k].cost);
    EXPECT_NEAR(me.cost, mr.cost, kIpoptRefRel * mr.cost);
    // As on two-link-line: the samples' chords across curved saturated arcs (see above).
    EXPECT_LT(me.max_torque_violation, 3e-3);
    // H = 1 + eps2 tau.tau + ... : its terms are the running cost's size, O(20) here at eps2 = 0.1
    // with gravity (the mean running cost J / T), and the drift follows their size.
    EXPECT_LT(sols[k].details.numbers.at("H_drift"), kHDriftTol * sols[k].cost / sols[k].motion_time);
    std::cout << pb.name() << " eps2 = " << eps2[k] << ": " << toString(sols[k].status) << ", cost "
              << std::setprecision(10) << me.cost << " (ipopt N = 2000: " << mr.cost << ", rel. diff "
              << std::setprecision(3) << (me.cost - mr.cost) / mr.cost << "), arcs "
              << sols[k].details.text.at("arc_sequence") << ", solve " << sols[k].solve_time_s << " s\n";
  }
}

TEST(PmpUserProblems, TwoLinkJointSplineAtDefaultsSolvesEveryEps2) {
  const PathProblem pb = twoLinkJointSpline();
  // Under the sanitizers (~10x slower, with ipopt's reference solves: 70 s of a loaded machine)
  // two of the six.
  const std::vector<double> eps2 =
      tebench::testing::bySize<std::vector<double>>({1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6}, {1e-1, 1e-3});
  const std::vector<Solution> sols = solvePmpSweep(pb, eps2, shooting());
  expectMatchesIpopt(pb, eps2, sols);
  // The profile ends at (s_f, 0) and is moving everywhere inside the path (the evaluator's end
  // check passed above; here the samples themselves).
  for (const Solution& s : sols) {
    ASSERT_GE(s.s.size(), 3u);
    EXPECT_EQ(s.s.back(), pb.length());
    for (size_t i = 1; i + 1 < s.s.size(); ++i) ASSERT_GT(s.sdot[i], 0.0) << "sample " << i << ", s = " << s.s[i];
  }
}

TEST(PmpUserProblems, ZeroInertiaTipLineBelowTheMvcSolves) {
  const PathProblem pb = zeroInertiaTipLine();
  const std::vector<double> zi = pb.zeroInertiaPoints();
  ASSERT_FALSE(zi.empty());
  // Declared: pmp applies to zero-inertia points (checked at run time against the MVC).
  EXPECT_EQ(explainNotApplicable(findMethod("pmp"), pb, 1e-2), "");
  const std::vector<double> eps2 = {1.0, 1e-1, 1e-2, 1e-3};
  const std::vector<Solution> sols = solvePmpSweep(pb, eps2, shooting());
  expectMatchesIpopt(pb, eps2, sols);
  // At eps2 = 1e-4 the optimum reaches the MVC where it dips to joint i's cap at a zero-inertia
  // point (ipopt's profile touches it there): not_applicable, naming that s.
  const Solution t = solvePmpSweep(pb, {1e-3, 1e-4}, shooting()).back();
  std::cout << "eps2 = 1e-4: " << toString(t.status) << ": " << t.message << "\n";
  EXPECT_EQ(t.status, Status::kNotApplicable) << t.message;
  const std::string key = "maximum-velocity curve at s = ";
  const size_t at = t.message.find(key);
  ASSERT_NE(at, std::string::npos) << t.message;
  EXPECT_EQ(t.message.rfind("eps2 = 0.0001", 0), 0u) << t.message;
  const double s_touch = std::stod(t.message.substr(at + key.size()));
  double nearest = pb.length();
  for (double z : zi) nearest = std::min(nearest, std::abs(z - s_touch));
  EXPECT_LT(nearest, 1e-3 * pb.length()) << "touch at " << s_touch;
}

TEST(PmpUserProblems, Puma560JointSpline) {
  const PathProblem pb = loadProblem("puma560-joint-spline");
  ASSERT_FALSE(pb.zeroInertiaPoints().empty());
  const std::vector<double> eps2 = tebench::testing::bySize<std::vector<double>>({1e-2, 1e-3}, {1e-2});
  const std::vector<Solution> sols = solvePmpSweep(pb, eps2, shooting());
  for (size_t k = 0; k < eps2.size(); ++k) {
    SCOPED_TRACE("eps2 = " + std::to_string(eps2[k]));
    ASSERT_TRUE(ok(sols[k])) << toString(sols[k].status) << ": " << sols[k].message;
    // Converged to miss_tol since rtol 1e-11 (at 1e-10 the miss scattered by ~1e-8 m at 1e-3:
    // `acceptable`, resolved to machine precision).
    EXPECT_EQ(sols[k].status, Status::kSolved) << sols[k].message;
    const Metrics me = evaluate(pb, sols[k], eps2[k]);
    ASSERT_TRUE(me.valid) << me.error;
    EXPECT_NEAR(me.cost, sols[k].cost, kEvalCostRel * sols[k].cost);
    EXPECT_LT(me.max_torque_violation, 3e-3);
    // Warm solve (the issue-17 measure: one eps2 from the converged lambda1(0)); timing is
    // reported, not asserted (shared machine).
    PmpOptions o = shooting();
    o.lambda1_guess = sols[k].details.numbers.at("lambda1_0");
    const std::clock_t cpu0 = std::clock();
    const Solution w = solvePmp(pb, eps2[k], o);
    const double cpu_ms = 1e3 * static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    ASSERT_TRUE(ok(w)) << w.message;
    EXPECT_NEAR(w.cost, sols[k].cost, 1e-9 * w.cost);
    // The converged lambda1(0) converges at once: one shooting run and the recording run.
    EXPECT_LE(w.details.numbers.at("integrations"), 2.0);
    EXPECT_EQ(w.details.numbers.at("replayed_calls"), w.details.numbers.at("recording_calls"));
    std::cout << "puma560-joint-spline eps2 = " << eps2[k] << ": " << toString(sols[k].status) << ", cost "
              << std::setprecision(10) << sols[k].cost << ", sweep solve " << std::setprecision(3)
              << sols[k].solve_time_s << " s; warm solve " << w.solve_time_s * 1e3 << " ms wall, "
              << cpu_ms << " ms CPU, "
              << w.details.numbers.at("integrations") << " integrations\n";
  }
}

TEST(PmpContinuation, StartsAtTheRequestedEps2AndNamesIt) {
  const PathProblem pb = loadProblem("two-link-line");
  // A single small eps2 is solved cold where it was asked (no chain from an unrequested 0.1).
  const Solution s = solvePmp(pb, 1e-3, shooting());
  ASSERT_TRUE(ok(s)) << s.message;
  EXPECT_EQ(series(s, "continuation_eps2"), std::vector<double>{1e-3});
  // A sweep continues from the last solved value.
  const std::vector<Solution> sw = solvePmpSweep(pb, {1e-2, 1e-4}, shooting());
  ASSERT_TRUE(ok(sw[1])) << sw[1].message;
  EXPECT_EQ(series(sw[1], "continuation_eps2"), (std::vector<double>{1e-3, 1e-4}));
  // Failing everywhere (two integrations cannot bracket): the message names the requested eps2
  // first, then every start tried (the target, then 10, 100, 1000 times it).
  PmpOptions o = shooting();
  o.max_iter = 2;
  const Solution f = solvePmp(pb, 1e-3, o);
  EXPECT_EQ(f.status, Status::kIterationLimit) << f.message;
  EXPECT_EQ(f.message.rfind("eps2 = 0.001 not solved: cold start (", 0), 0u) << f.message;
  for (const char* start : {"cold start at eps2 = 0.01", "cold start at eps2 = 0.1", "cold start at eps2 = 1 "})
    EXPECT_NE(f.message.find(start), std::string::npos) << start << " in " << f.message;
  // An explicit start is kept.
  PmpOptions e = shooting();
  e.continuation_start_eps2 = 0.1;
  const Solution c = solvePmp(pb, 1e-3, e);
  ASSERT_TRUE(ok(c)) << c.message;
  EXPECT_EQ(series(c, "continuation_eps2"), (std::vector<double>{0.1, 1e-2, 1e-3}));
  EXPECT_NEAR(c.cost, s.cost, 1e-8 * s.cost);
}

// ---------------------------------------------------------------------------------------------
// Failures are statuses with reasons; caller mistakes throw.

TEST(Pmp, TinyTimeLimitIsATimeLimitStatus) {
  const PathProblem pb = loadProblem("two-link-line");
  PmpOptions o = shooting();
  o.time_limit_s = 1e-7;
  const std::vector<Solution> s = solvePmpSweep(pb, {1e-2, 1e-4}, o);
  EXPECT_EQ(s[0].status, Status::kTimeLimit) << s[0].message;
  EXPECT_NE(s[0].message.find("time limit"), std::string::npos) << s[0].message;
  EXPECT_NE(s[1].status, Status::kSolved);
  EXPECT_FALSE(s[1].message.empty());
}

TEST(Pmp, NoBracketWithinTheIterationLimitIsAStatus) {
  const PathProblem pb = loadProblem("two-link-line");
  PmpOptions o = shooting();
  o.max_iter = 2;
  o.lambda1_guess = 100.0;  // far on the overshoot side: two integrations cannot bracket
  const Solution s = solvePmp(pb, 1e-2, o);
  EXPECT_EQ(s.status, Status::kIterationLimit) << s.message;
  EXPECT_NE(s.message.find("no bracket"), std::string::npos) << s.message;
}

TEST(Pmp, TinyEpsEndsWithAReasonOrAValidTrajectory) {
  // Below eps2 ~ 1e-17 the interior arcs last about as long as the root location can resolve
  // (~1e-16 t): the miss then jumps between neighbouring doubles of lambda1(0) and the
  // continuation stops with that reason (observed at 1.6e-18). Far below, the interior arcs are
  // below resolution and the shooting is a bang-bang shooting again. Each requested value is
  // attempted on its own (continuation, then cold starts), so a smaller one may solve after a
  // larger one failed. Either way each value ends with a valid trajectory or a status whose
  // message names that eps2; none hangs (time limit).
  const PathProblem pb = loadProblem("two-link-line");
  PmpOptions o = shooting();
  o.time_limit_s = 20.0;
  const std::vector<double> eps2 = {1e-4, 1e-8, 1e-12, 1e-16, 1e-18, 1e-20};
  const std::vector<Solution> s = solvePmpSweep(pb, eps2, o);
  for (size_t k = 0; k < eps2.size(); ++k) {
    SCOPED_TRACE("eps2 = " + std::to_string(eps2[k]));
    std::cout << "eps2 = " << eps2[k] << ": " << toString(s[k].status) << " " << s[k].message << "\n";
    if (ok(s[k])) {
      const Metrics me = evaluate(pb, s[k], eps2[k]);
      EXPECT_TRUE(me.valid) << me.error;
      EXPECT_LT(std::abs(s[k].details.numbers.at("miss")), o.acceptable_miss_tol * pb.length());
    } else {
      std::ostringstream named;
      named << "eps2 = " << eps2[k] << " ";
      EXPECT_EQ(s[k].message.rfind(named.str(), 0), 0u) << s[k].message;
    }
  }
  for (size_t k = 0; k < 4; ++k) EXPECT_TRUE(ok(s[k])) << eps2[k] << ": " << s[k].message;
  PmpOptions cold = shooting();
  cold.continuation_start_eps2 = 1e-30;  // no continuation: a cold start at eps2 = 1e-30
  const Solution c = solvePmp(pb, 1e-30, cold);
  std::cout << "cold start at eps2 = 1e-30: " << toString(c.status) << " " << c.message << "\n";
  if (ok(c)) {
    EXPECT_TRUE(evaluate(pb, c, 1e-30).valid);
  } else {
    EXPECT_NE(c.message.find("eps2"), std::string::npos) << c.message;
  }
}

TEST(Pmp, ArmThatCannotStartIsInfeasible) {
  // A constant force of 12 N against limits of +-10 N: s''_max(0, 0) = -1 < 0.
  const PathProblem pm = pointMass(2.0, 1.5, 12.0, -10.0, 10.0);
  const Solution s = solvePmp(pm, 1e-2, shooting());
  EXPECT_EQ(s.status, Status::kInfeasible) << s.message;
  EXPECT_NE(s.message.find("cannot accelerate forward"), std::string::npos) << s.message;
}

TEST(Pmp, NotApplicableAndInputErrors) {
  const PathProblem pb = loadProblem("two-link-line");
  EXPECT_EQ(solvePmp(pb, 0.0, shooting()).status, Status::kNotApplicable);
  EXPECT_THROW(solvePmp(pb, -1.0, shooting()), InputError);
  PmpOptions bad = shooting();
  bad.rtol = -1.0;
  EXPECT_THROW(solvePmp(pb, 1e-2, bad), InputError);
  const MethodInfo& info = findMethod("pmp");
  EXPECT_THROW(info.make({{"no_such_option", "1"}}), InputError);
  EXPECT_THROW(info.make({{"integrator", "rk4"}}), InputError);
  auto m = info.make({{"rtol", "1e-9"}, {"integrator", "bdf"}, {"time_limit_s", "5"}});
  const Solution s = m->solve(pb, 1e-2);
  ASSERT_TRUE(ok(s)) << s.message;
  // A velocity limit is a state constraint the shooting does not handle.
  Limits lim = pb.limits();
  lim.velocity_max = Eigen::Vector2d(100.0, 100.0);
  Planar2RParams p;
  const PathProblem vl("vl", std::make_unique<Planar2R>(p),
                       std::make_unique<Planar2RLinePath>(1.0, 1.0, Eigen::Vector2d(1.6, 0.4),
                                                          Eigen::Vector2d(0.4, 1.6), +1),
                       lim);
  const Solution v = solvePmp(vl, 1e-2, shooting());
  EXPECT_EQ(v.status, Status::kNotApplicable);
  EXPECT_NE(v.message.find("velocity"), std::string::npos) << v.message;
}

TEST(Pmp, BdfAndAdamsAgree) {
  const PathProblem pb = loadProblem("two-link-line");
  PmpOptions a = shooting(), b = shooting();
  b.integrator = "bdf";
  const Solution sa = solvePmp(pb, 1e-4, a), sb = solvePmp(pb, 1e-4, b);
  ASSERT_TRUE(ok(sa)) << sa.message;
  ASSERT_TRUE(ok(sb)) << sb.message;
  EXPECT_NEAR(sa.cost, sb.cost, 1e-7 * sa.cost);
}

}  // namespace
}  // namespace tebench

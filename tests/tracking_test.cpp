// Closed-loop tracking (harness/tracking.h) against closed forms, an exact sampled-data
// recursion, the vanishing error of a perfect model, the energy balance, and the directions in
// which saturation and the motor model change the answer.
#include "harness/tracking.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <sys/wait.h>

#include "harness/sweep.h"
#include "problems/input_error.h"
#include "problems/planar2r.h"
#include "problems/point_mass.h"
#include "problems/problem_file.h"
#include "tests/testing/command.h"

namespace {

using tebench::Controller;
using tebench::PathProblem;
using tebench::Solution;
using tebench::TrackingOptions;
using tebench::TrackingResult;
using Eigen::VectorXd;

// A point mass m with a constant force fg on it, moving from 0 to L (s = q).
PathProblem pointMass(double m, double fg, double L) {
  tebench::Limits lim;
  lim.tau_min = VectorXd::Constant(1, -1e3);
  lim.tau_max = VectorXd::Constant(1, 1e3);
  return PathProblem("pm", std::make_unique<tebench::PointMass>(m, fg),
                     std::make_unique<tebench::JointLinePath>(VectorXd::Zero(1), VectorXd::Constant(1, L), "m"), lim);
}

// Constant path acceleration a from rest: b = 2 a s, exactly linear (s = a t^2 / 2).
Solution constantAcceleration(double L, double a, int N) {
  Solution sol;
  sol.status = tebench::Status::kSolved;
  sol.profile_kind = Solution::ProfileKind::kPiecewiseConstantAccel;
  for (int k = 0; k <= N; ++k) {
    const double s = L * k / N;
    sol.s.push_back(s);
    sol.sdot.push_back(std::sqrt(2.0 * a * s));
  }
  return sol;
}

// A rest-to-rest profile b = B sin(pi s / s_f) on N intervals.
Solution sineProfile(double sf, double B, int N) {
  Solution sol;
  sol.status = tebench::Status::kSolved;
  sol.profile_kind = Solution::ProfileKind::kPiecewiseConstantAccel;
  for (int k = 0; k <= N; ++k) {
    const double s = sf * k / N;
    sol.s.push_back(s);
    sol.sdot.push_back(k == 0 || k == N ? 0.0 : std::sqrt(B * std::sin(std::numbers::pi * s / sf)));
  }
  return sol;
}

// Double integrator m q'' = tau under continuous PD tracking q_r = a t^2 / 2 (a ramp in
// velocity) from the exact initial state: m e'' + Kd e' + Kp e = m a, e(0) = e'(0) = 0. With the
// gains rule Kp = m w^2, Kd = 2 w m (zeta = 1): e(t) = (a / w^2) (1 - (1 + w t) e^(-w t)), whose
// steady state is m a / Kp.
TEST(Tracking, DoubleIntegratorRampMatchesClosedForm) {
  const double m = 2.0, a = 0.5, L = 1.0, w = 20.0;  // T = sqrt(2 L / a) = 2 s
  const PathProblem p = pointMass(m, 0.0, L);
  TrackingOptions o;
  o.rate_hz = 0.0;
  o.natural_frequency = w;
  o.damping = 1.0;
  o.tail_s = 0.0;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  const TrackingResult r = tebench::simulateTracking(p, constantAcceleration(L, a, 50), o);
  ASSERT_TRUE(r.valid) << r.error;
  EXPECT_NEAR(r.kp[0], m * w * w, 1e-12);
  EXPECT_NEAR(r.kd[0], 2.0 * w * m, 1e-12);
  EXPECT_NEAR(r.reference_time, 2.0, 1e-12);
  double worst = 0.0;
  for (size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    const double exact = a / (w * w) * (1.0 - (1.0 + w * t) * std::exp(-w * t));
    worst = std::max(worst, std::abs((r.q_ref[k][0] - r.q[k][0]) - exact));
    EXPECT_NEAR(r.q_ref[k][0], 0.5 * a * t * t, 1e-12);
  }
  EXPECT_LT(worst, 1e-9);
  // At T = 2 s (w T = 40) the transient is gone: the steady-state error m a / Kp.
  EXPECT_NEAR(r.metrics.final_joint_error, m * a / r.kp[0], 1e-9);
}

// A linear plant under sampled-data PD: (s m) q'' + s fg = u with u held over each period Delta,
// u_k = Kp (q_r(t_k) - q_k) + Kd (q_r'(t_k) - q_k'). Between samples the motion is an exact
// parabola, so the samples obey the recursion below exactly (here with a model error: the plant's
// mass and force are s = 1.3 times the controller's, and damping 0.3).
TEST(Tracking, SampledPdOnLinearPlantMatchesExactRecursion) {
  const double m = 1.5, fg = 4.0, a = 0.8, L = 0.9, w = 15.0, zeta = 0.3, scale = 1.3, rate = 50.0;
  const PathProblem p = pointMass(m, fg, L);
  TrackingOptions o;
  o.rate_hz = rate;
  o.natural_frequency = w;
  o.damping = zeta;
  o.mass_scale = scale;
  o.tail_s = 0.3;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  const TrackingResult r = tebench::simulateTracking(p, constantAcceleration(L, a, 20), o);
  ASSERT_TRUE(r.valid) << r.error;
  const double T = std::sqrt(2.0 * L / a), dt = 1.0 / rate, kp = m * w * w, kd = 2.0 * zeta * w * m;
  double q = 0.0, v = 0.0, worst = 0.0;
  for (size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    ASSERT_NEAR(t, std::min(static_cast<double>(k) * dt, T + o.tail_s), 1e-12);
    worst = std::max({worst, std::abs(r.q[k][0] - q), std::abs(r.qdot[k][0] - v)});
    const double qr = t < T ? 0.5 * a * t * t : L, vr = t < T ? a * t : 0.0;
    const double u = kp * (qr - q) + kd * (vr - v);
    EXPECT_NEAR(r.tau_cmd[k][0], u, 1e-7 * (1.0 + std::abs(u)));
    const double acc = (u - scale * fg) / (scale * m);
    const double h = k + 1 < r.t.size() ? r.t[k + 1] - t : 0.0;
    q += v * h + 0.5 * acc * h * h;
    v += acc * h;
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(r.metrics.peak_joint_error, 1e-3);  // the test is not trivially satisfied
}

const PathProblem& twoLinkLine() {
  static const PathProblem p = tebench::loadProblem("two-link-line");
  return p;
}

// Perfect model, exact initial state, continuous control: computed torque and reference-torque
// feedforward both leave e = 0 a solution of the closed loop, so the error is the integrator's and
// shrinks with its tolerance; PD alone does not.
TEST(Tracking, PerfectModelFeedforwardErrorVanishes) {
  const PathProblem& p = twoLinkLine();
  const Solution sol = sineProfile(p.length(), 8.0, 400);
  TrackingOptions o;
  o.rate_hz = 0.0;
  o.saturate = false;
  o.tail_s = 0.05;
  for (Controller c : {Controller::kPdComputedTorque, Controller::kPdFeedforward}) {
    o.controller = c;
    o.rtol = 1e-7;
    o.atol = 1e-9;
    const TrackingResult loose = tebench::simulateTracking(p, sol, o);
    o.rtol = 1e-11;
    o.atol = 1e-13;
    const TrackingResult tight = tebench::simulateTracking(p, sol, o);
    ASSERT_TRUE(loose.valid && tight.valid) << loose.error << tight.error;
    EXPECT_LT(tight.metrics.peak_joint_error, 1e-9) << toString(c);
    EXPECT_LT(tight.metrics.peak_tip_error_mm, 1e-6) << toString(c);
    EXPECT_LT(tight.metrics.peak_joint_error, 0.1 * loose.metrics.peak_joint_error) << toString(c);
  }
  o.controller = Controller::kPd;
  const TrackingResult pd = tebench::simulateTracking(p, sol, o);
  ASSERT_TRUE(pd.valid);
  EXPECT_GT(pd.metrics.peak_joint_error, 1e-3);
  // Sampled at 1 kHz the feedforward controllers are no longer exact, but close.
  o.controller = Controller::kPdComputedTorque;
  o.rate_hz = 1000.0;
  const TrackingResult zoh = tebench::simulateTracking(p, sol, o);
  ASSERT_TRUE(zoh.valid);
  EXPECT_GT(zoh.metrics.peak_joint_error, 1e-9);
  EXPECT_LT(zoh.metrics.peak_joint_error, 0.01 * pd.metrics.peak_joint_error);
}

// The two-link arm in a vertical plane: the potential energy written out, checked against the
// model's gravity torque by central differences.
double potential(const tebench::Planar2RParams& k, const VectorXd& q) {
  return k.gravity * (k.m1 * k.lc1 * std::sin(q[0]) + k.m2 * (k.l1 * std::sin(q[0]) + k.lc2 * std::sin(q[0] + q[1])));
}

// Work of the applied torques = change of kinetic + potential energy (of the plant, here with
// masses scaled by 1.2), under sampled PD with saturation, to the integrator's tolerance.
TEST(Tracking, EnergyBalance) {
  const PathProblem p = tebench::loadProblem("two-link-vertical");
  const auto* arm = dynamic_cast<const tebench::Planar2R*>(&p.robot());
  ASSERT_NE(arm, nullptr);
  const tebench::Planar2RParams& k = arm->params();
  ASSERT_GT(k.gravity, 0.0);
  VectorXd q = VectorXd::Zero(2), g(2);
  q << 0.3, 1.1;
  p.robot().gravity(q, g);
  for (int i = 0; i < 2; ++i) {
    VectorXd qp = q, qm = q;
    qp[i] += 1e-6;
    qm[i] -= 1e-6;
    EXPECT_NEAR((potential(k, qp) - potential(k, qm)) / 2e-6, g[i], 1e-6 * (1.0 + std::abs(g[i])));
  }
  const double scale = 1.2;
  TrackingOptions o;
  o.mass_scale = scale;
  o.tail_s = 0.1;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const TrackingResult r = tebench::simulateTracking(p, sineProfile(p.length(), 4.0, 200), o);
  ASSERT_TRUE(r.valid) << r.error;
  Eigen::MatrixXd M(2, 2);
  auto energy = [&](size_t j) {
    p.robot().inertia(r.q[j], M);
    return scale * (0.5 * r.qdot[j].dot(M * r.qdot[j]) + potential(k, r.q[j]));
  };
  double peak_work = 0.0;
  for (size_t j = 0; j < r.t.size(); ++j) peak_work = std::max(peak_work, std::abs(r.work[j]));
  ASSERT_GT(peak_work, 1.0);
  for (size_t j : {r.t.size() / 3, r.t.size() / 2, r.t.size() - 1})
    EXPECT_NEAR(r.work[j], energy(j) - energy(0), 1e-7 * peak_work) << "sample " << j;
}

// Saturation: a profile that asks for more than the limits. Clamping keeps the command within
// them, takes time, and makes the tracking worse than the unsaturated command would.
TEST(Tracking, SaturationClampsAndWorsensTracking) {
  const PathProblem& p = twoLinkLine();
  const Solution fast = sineProfile(p.length(), 60.0, 200);
  TrackingOptions o;
  o.controller = Controller::kPdFeedforward;
  o.tail_s = 0.1;
  o.saturate = false;
  const TrackingResult free = tebench::simulateTracking(p, fast, o);
  o.saturate = true;
  const TrackingResult sat = tebench::simulateTracking(p, fast, o);
  ASSERT_TRUE(free.valid && sat.valid);
  const double limit = p.limits().tau_max.maxCoeff();
  EXPECT_GT(free.metrics.peak_command_torque, limit * 1.05);
  EXPECT_EQ(free.metrics.saturated_time, 0.0);
  EXPECT_LE(sat.metrics.peak_command_torque, limit);
  for (const VectorXd& c : sat.tau_cmd)
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(c[i], p.limits().tau_max[i]);
      EXPECT_GE(c[i], p.limits().tau_min[i]);
    }
  EXPECT_GT(sat.metrics.saturated_time, 0.01);
  EXPECT_GT(sat.metrics.peak_tip_error_mm, 2.0 * free.metrics.peak_tip_error_mm);
}

// Motors: the armature's lag makes tracking worse than an ideal torque source, the more the larger
// L; as L -> 0 (here L/R = 10 us) with an ample voltage the motor becomes the torque source. The copper loss then is
// R / (G k_t)^2 times the torque's energy integral (the suite's energy term as motor heating).
TEST(Tracking, MotorModelLagsAndHeats) {
  const PathProblem& p = twoLinkLine();
  const Solution sol = sineProfile(p.length(), 8.0, 200);
  TrackingOptions o;
  o.controller = Controller::kPdFeedforward;
  o.tail_s = 0.0;
  const TrackingResult ideal = tebench::simulateTracking(p, sol, o);
  ASSERT_TRUE(ideal.valid);
  EXPECT_TRUE(std::isnan(ideal.metrics.copper_loss));
  tebench::MotorParams mp;
  mp.voltage_max = 1e4;
  double previous = 0.0;
  for (double L : {1e-5, 2e-3, 8e-3}) {
    mp.inductance = L;
    o.motors = {mp};
    const TrackingResult r = tebench::simulateTracking(p, sol, o);
    ASSERT_TRUE(r.valid) << r.error;
    const double e = r.metrics.peak_tip_error_mm;
    if (L == 1e-5) {
      // The lag L/R = 10 us adds to the hold's mean delay of 500 us: ~2 % more error, shrinking
      // about in proportion to L (first order: a quarter of the difference at L / 4; measured 1/3,
      // the peak being a maximum over samples rather than one smooth quantity).
      const double d = e - ideal.metrics.peak_tip_error_mm;
      EXPECT_GT(d, 0.0);
      EXPECT_LT(d, 0.05 * ideal.metrics.peak_tip_error_mm);
      tebench::MotorParams quarter = mp;
      quarter.inductance = L / 4;
      o.motors = {quarter};
      const TrackingResult rq = tebench::simulateTracking(p, sol, o);
      ASSERT_TRUE(rq.valid);
      const double ratio = d / (rq.metrics.peak_tip_error_mm - ideal.metrics.peak_tip_error_mm);
      EXPECT_GT(ratio, 2.5);
      EXPECT_LT(ratio, 5.0);
      // The current follows the held command within L/R = 10 us of each sample: the copper loss is
      // that of the piecewise-constant commanded torque.
      double energy = 0.0;
      for (size_t k = 0; k + 1 < r.t.size(); ++k) energy += (r.t[k + 1] - r.t[k]) * r.tau_cmd[k].squaredNorm();
      const double gk = mp.gear * mp.torque_constant;
      EXPECT_NEAR(r.metrics.copper_loss, mp.resistance / (gk * gk) * energy, 1e-3 * r.metrics.copper_loss);
    } else {
      EXPECT_GT(e, previous);
    }
    previous = e;
  }
  // A tight voltage limit saturates the drive and worsens tracking further.
  mp.inductance = 2e-3;
  o.motors = {mp};
  const TrackingResult ample = tebench::simulateTracking(p, sol, o);
  mp.voltage_max = 0.3 * ample.metrics.peak_voltage;
  o.motors = {mp};
  const TrackingResult tight = tebench::simulateTracking(p, sol, o);
  ASSERT_TRUE(ample.valid && tight.valid);
  EXPECT_EQ(ample.metrics.saturated_time, 0.0);
  EXPECT_GT(tight.metrics.saturated_time, 0.0);
  EXPECT_LE(tight.metrics.peak_voltage, mp.voltage_max * (1.0 + 1e-12));
  EXPECT_GT(tight.metrics.peak_tip_error_mm, ample.metrics.peak_tip_error_mm);
}

TEST(Tracking, BadInputIsAnInputError) {
  EXPECT_THROW(tebench::parseController("pid", "--controller"), tebench::InputError);
  EXPECT_EQ(tebench::parseController("pd-ct", "--controller"), Controller::kPdComputedTorque);
  const PathProblem p = pointMass(1.0, 0.0, 1.0);
  TrackingOptions o;
  o.mass_scale = -1.0;
  EXPECT_THROW(tebench::simulateTracking(p, constantAcceleration(1.0, 1.0, 4), o), tebench::InputError);
  o.mass_scale = 1.0;
  Solution bad = constantAcceleration(1.0, 1.0, 4);
  bad.s.back() = 0.5;
  const TrackingResult r = tebench::simulateTracking(p, bad, o);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.error.find("profile"), std::string::npos);
  // The CSV has one header and one row per sample.
  const TrackingResult ok = tebench::simulateTracking(p, constantAcceleration(1.0, 1.0, 4), o);
  ASSERT_TRUE(ok.valid);
  std::ostringstream csv;
  tebench::writeTrackingCsv(ok, csv);
  size_t lines = 0;
  for (char ch : csv.str()) lines += ch == '\n';
  EXPECT_EQ(lines, ok.t.size() + 1);
}

// The command line: `tebench track` prints the metrics and writes the CSV; a sweep with
// "tracking" fills the tracking columns of solved, feasible cases and the report's section with
// the claim row; a bad controller name is an error naming the field.
using Output = tebench::testing::CommandOutput;
Output runTebench(const std::string& args) {
  return tebench::testing::runShell(std::string("'") + TEBENCH_TESTING_BINARY + "' " + args);
}

TEST(TrackingCli, TrackCommandAndTrackingSweep) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tebench_tracking_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path csv = dir / "track.csv";
  Output o = runTebench("track --problem two-link-line --method bangbang --eps2 0 --csv '" + csv.string() + "'");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("tracking_peak_tip_error"), std::string::npos) << o.text;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,q1,qdot1,q_ref1", 0), 0u) << header;
  o = runTebench("track --problem two-link-line --method bangbang --eps2 0 --controller pid");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.text.find("--controller"), std::string::npos) << o.text;
  EXPECT_THROW(tebench::parseSweep(R"({"name": "x", "problems": ["point-mass"], "tracking": "pid"})", "s.json"),
               tebench::InputError);

  const fs::path sweep = dir / "sweep.json";
  std::ofstream(sweep) << R"({"name": "trk", "problems": ["two-link-line"], "methods": ["ipopt"],
                             "eps2": [0, 0.005], "tracking": "pd", "profile_points": 50})";
  o = runTebench("run '" + sweep.string() + "' --output '" + dir.string() + "' --jobs 1");
  ASSERT_EQ(o.code, 0) << o.text;
  std::ifstream rj(dir / "trk" / "results.json");
  const nlohmann::json results = nlohmann::json::parse(rj);
  const auto& recs = results.is_array() ? results : results["records"];
  ASSERT_EQ(recs.size(), 2u);
  double peak0 = NAN, peak1 = NAN;
  for (const auto& r : recs) {
    ASSERT_TRUE(r["tracking_peak_tip_error"].is_number()) << r.dump();
    (r["eps2"].get<double>() == 0.0 ? peak0 : peak1) = r["tracking_peak_tip_error"].get<double>();
  }
  std::ifstream rep(dir / "trk" / "report.md");
  std::stringstream report;
  report << rep.rdbuf();
  EXPECT_NE(report.str().find("## Closed-loop tracking"), std::string::npos);
  EXPECT_NE(report.str().find("Claim: time-energy tracks better"), std::string::npos);
  EXPECT_NE(report.str().find(peak1 < peak0 ? "| reproduces" : "does NOT reproduce"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace

#include "harness/tracking.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <sstream>

#include "methods/common/cvode_integrator.h"
#include "problems/input_error.h"
#include "problems/kinematics.h"

namespace tebench {

const char* toString(Controller c) {
  switch (c) {
    case Controller::kPd:
      return "pd";
    case Controller::kPdComputedTorque:
      return "pd-ct";
    case Controller::kPdFeedforward:
      return "pd-ff";
  }
  return "pd";
}

Controller parseController(const std::string& name, const std::string& field) {
  for (Controller c : {Controller::kPd, Controller::kPdComputedTorque, Controller::kPdFeedforward})
    if (name == toString(c)) return c;
  throw InputError(field + " = '" + name + "': expected pd, pd-ct or pd-ff");
}

namespace {

void validate(const PathProblem& problem, const TrackingOptions& o) {
  auto bad = [](const std::string& field, double v, const char* want) {
    std::ostringstream os;
    os << "tracking option " << field << " = " << v << ": " << want;
    throw InputError(os.str());
  };
  if (!(o.rate_hz >= 0.0) || !std::isfinite(o.rate_hz))
    bad("rate_hz", o.rate_hz, "expected a finite rate >= 0 (0: continuous)");
  if (!(o.natural_frequency > 0.0) || !std::isfinite(o.natural_frequency))
    bad("natural_frequency", o.natural_frequency, "expected a finite value > 0");
  if (!(o.damping >= 0.0) || !std::isfinite(o.damping)) bad("damping", o.damping, "expected a finite value >= 0");
  if (!(o.mass_scale > 0.0) || !std::isfinite(o.mass_scale))
    bad("mass_scale", o.mass_scale, "expected a finite value > 0");
  if (!(o.tail_s >= 0.0) || !std::isfinite(o.tail_s)) bad("tail_s", o.tail_s, "expected a finite value >= 0");
  if (!(o.settling_tolerance > 0.0)) bad("settling_tolerance", o.settling_tolerance, "expected a value > 0");
  if (!(o.continuous_sample_hz > 0.0)) bad("continuous_sample_hz", o.continuous_sample_hz, "expected a rate > 0");
  if (!(o.rtol > 0.0) || !(o.atol > 0.0)) bad("rtol", o.rtol, "tolerances must be > 0");
  if (o.reference_intervals < 2) bad("reference_intervals", o.reference_intervals, "expected at least 2");
  const size_t n = static_cast<size_t>(problem.dof());
  if (!o.motors.empty() && o.motors.size() != 1 && o.motors.size() != n)
    bad("motors (count)", static_cast<double>(o.motors.size()), "expected none, one for every joint or one per joint");
  for (const MotorParams& m : o.motors) {
    if (!(m.gear != 0.0) || !(m.torque_constant > 0.0) || !(m.emf_constant >= 0.0) || !(m.resistance > 0.0) ||
        !(m.inductance > 0.0) || !(m.voltage_max >= 0.0))
      bad("motor constants", m.gear, "need gear != 0, k_t > 0, k_b >= 0, R > 0, L > 0, v_max >= 0");
  }
}

// The reference as a function of time, read from the evaluator's resampled trajectory: between
// two nodes s'' is taken constant, (s'_k+1 - s'_k) / (t_k+1 - t_k), which is exact for the
// piecewise-constant-acceleration reading (b linear in s) and reaches s_k+1 at t_k+1 there.
class Reference {
 public:
  Reference(const PathProblem& problem, Trajectory tr)
      : problem_(problem), tr_(std::move(tr)), n_(problem.dof()), p_(n_), ws_(n_) {}
  double duration() const { return tr_.t.back(); }
  const Trajectory& trajectory() const { return tr_; }

  // q_r, q_r', q_r'' and the reference torque m s'' + c s'^2 + g at time t (held after the end).
  void at(double t, VectorXd& q, VectorXd& v, VectorXd& a, VectorXd& tau) {
    double s, sd, sdd;
    const size_t K = tr_.t.size();
    if (t >= tr_.t.back()) {
      s = tr_.s.back();
      sd = 0.0;
      sdd = 0.0;
    } else if (t <= 0.0) {
      s = tr_.s.front();
      sd = tr_.sdot.front();
      sdd = K > 1 ? (tr_.sdot[1] - tr_.sdot[0]) / (tr_.t[1] - tr_.t[0]) : 0.0;
    } else {
      if (!(cursor_ + 1 < K && tr_.t[cursor_] <= t && t < tr_.t[cursor_ + 1])) {
        const auto it = std::upper_bound(tr_.t.begin(), tr_.t.end(), t);
        cursor_ = static_cast<size_t>(it - tr_.t.begin()) - 1;
      }
      const size_t j = cursor_;
      const double h = tr_.t[j + 1] - tr_.t[j], x = t - tr_.t[j];
      sdd = (tr_.sdot[j + 1] - tr_.sdot[j]) / h;
      sd = tr_.sdot[j] + sdd * x;
      s = std::clamp(tr_.s[j] + tr_.sdot[j] * x + 0.5 * sdd * x * x, tr_.s[j], tr_.s[j + 1]);
    }
    // One evaluation for both: the values of the dynamics, with q, q', q'' left in ws_.path.
    problem_.evaluateValues(s, p_, ws_);
    const PathDerivatives& d = ws_.path;
    q = d.q;
    v = d.dq * sd;
    a = d.dq * sdd + d.ddq * (sd * sd);
    PathProblem::torque(p_, sdd, sd * sd, tau);
  }

 private:
  const PathProblem& problem_;
  Trajectory tr_;
  int n_;
  PathPoint p_;
  PathWorkspace ws_;
  size_t cursor_ = 0;
};

class ClosedLoop final : public OdeSystem {
 public:
  ClosedLoop(const PathProblem& problem, Reference& ref, const TrackingOptions& o, std::vector<MotorParams> motors)
      : problem_(problem),
        robot_(problem.robot()),
        ref_(ref),
        o_(o),
        motors_(std::move(motors)),
        n_(problem.dof()),
        has_motors_(!motors_.empty()),
        M_(n_, n_),
        llt_(n_),
        h_(n_), g_(n_), tau_a_(n_), acc_(n_), qr_(n_), vr_(n_), ar_(n_), taur_(n_), cmd_(n_), volt_(n_),
        held_cmd_(VectorXd::Zero(n_)), q_(n_), v_(n_), cur_(n_),
        kp_(n_), kd_(n_) {}

  int states() const { return (has_motors_ ? 3 : 2) * n_ + 2; }
  int workIndex() const { return (has_motors_ ? 3 : 2) * n_; }

  // Gains from the nominal inertia at q_r(0) (TrackingOptions::natural_frequency).
  void setGains() {
    ref_.at(0.0, qr_, vr_, ar_, taur_);
    robot_.inertia(qr_, M_);
    const double w = o_.natural_frequency, z = o_.damping;
    for (int i = 0; i < n_; ++i) {
      kp_[i] = M_(i, i) * w * w;
      kd_[i] = 2.0 * z * w * M_(i, i);
    }
  }

  // The controller at (t, state): commanded torque (clamped when saturating) into cmd_, the motor
  // voltages into volt_; returns whether some command was clamped.
  bool command(double t, const double* y) {
    load(y);
    ref_.at(t, qr_, vr_, ar_, taur_);
    switch (o_.controller) {
      case Controller::kPd:
        cmd_ = kp_.cwiseProduct(qr_ - q_) + kd_.cwiseProduct(vr_ - v_);
        break;
      case Controller::kPdFeedforward:
        cmd_ = kp_.cwiseProduct(qr_ - q_) + kd_.cwiseProduct(vr_ - v_) + taur_;
        break;
      case Controller::kPdComputedTorque: {
        const double w = o_.natural_frequency, z = o_.damping;
        robot_.inertia(q_, M_);
        robot_.velocityProduct(q_, v_, h_);
        robot_.gravity(q_, g_);
        acc_ = ar_ + (w * w) * (qr_ - q_) + (2.0 * z * w) * (vr_ - v_);
        cmd_.noalias() = M_ * acc_;
        cmd_ += h_ + g_;
        break;
      }
    }
    bool clamped = false;
    const Limits& lim = problem_.limits();
    if (o_.saturate) {
      for (int i = 0; i < n_; ++i) {
        const double c = std::clamp(cmd_[i], lim.tau_min[i], lim.tau_max[i]);
        if (c != cmd_[i]) clamped = true;
        cmd_[i] = c;
      }
    }
    if (has_motors_) {
      for (int i = 0; i < n_; ++i) {
        if (driveVoltage(i, cmd_[i], v_[i], &volt_[i])) clamped = true;
      }
    }
    return clamped;
  }

  // The drive's analog stage: the steady-state voltage of the commanded current tau_c / (G k_t)
  // plus the back-EMF of the joint speed, clamped at the motor's limit. True when clamped.
  bool driveVoltage(int i, double tau_c, double speed, double* volt) const {
    const MotorParams& m = motor(i);
    const double vm = m.resistance * tau_c / (m.gear * m.torque_constant) + m.emf_constant * m.gear * speed;
    *volt = std::clamp(vm, -m.voltage_max, m.voltage_max);
    return *volt != vm;
  }

  void hold() { held_cmd_ = cmd_; }

  int rhs(double t, const double* y, double* ydot) override {
    if (o_.rate_hz > 0.0) {
      load(y);
    } else {
      command(t, y);
      hold();
    }
    const double s = o_.mass_scale;
    double copper = 0.0;
    if (has_motors_) {
      for (int i = 0; i < n_; ++i) {
        const MotorParams& m = motor(i);
        tau_a_[i] = m.gear * m.torque_constant * cur_[i];
        double volt;
        driveVoltage(i, held_cmd_[i], v_[i], &volt);
        ydot[2 * n_ + i] = (volt - m.resistance * cur_[i] - m.emf_constant * m.gear * v_[i]) / m.inductance;
        copper += m.resistance * cur_[i] * cur_[i];
      }
    } else {
      tau_a_ = held_cmd_;
    }
    // Plant: s M q'' + s (h + g) = tau_a.
    robot_.inertia(q_, M_);
    robot_.velocityProduct(q_, v_, h_);
    robot_.gravity(q_, g_);
    llt_.compute(M_);
    if (llt_.info() != Eigen::Success) return 1;
    acc_ = tau_a_ / s - h_ - g_;
    llt_.solveInPlace(acc_);
    for (int i = 0; i < n_; ++i) {
      ydot[i] = v_[i];
      ydot[n_ + i] = acc_[i];
      if (!std::isfinite(acc_[i])) return -1;
    }
    ydot[workIndex()] = tau_a_.dot(v_);
    ydot[workIndex() + 1] = copper;
    return 0;
  }

  // Applied torque at the state y (with the held voltage / command).
  void applied(const double* y, VectorXd& out) {
    load(y);
    if (!has_motors_) {
      out = held_cmd_;
      return;
    }
    for (int i = 0; i < n_; ++i) out[i] = motor(i).gear * motor(i).torque_constant * cur_[i];
  }

  const MotorParams& motor(int i) const { return motors_.size() == 1 ? motors_[0] : motors_[static_cast<size_t>(i)]; }
  bool hasMotors() const { return has_motors_; }
  const VectorXd& cmd() const { return cmd_; }
  const VectorXd& volt() const { return volt_; }
  const VectorXd& qr() const { return qr_; }
  const VectorXd& vr() const { return vr_; }
  const VectorXd& taur() const { return taur_; }
  const VectorXd& kp() const { return kp_; }
  const VectorXd& kd() const { return kd_; }

 private:
  void load(const double* y) {
    for (int i = 0; i < n_; ++i) {
      q_[i] = y[i];
      v_[i] = y[n_ + i];
      if (has_motors_) cur_[i] = y[2 * n_ + i];
    }
  }

  const PathProblem& problem_;
  const RobotModel& robot_;
  Reference& ref_;
  const TrackingOptions& o_;
  std::vector<MotorParams> motors_;
  int n_;
  bool has_motors_;
  MatrixXd M_;
  Eigen::LLT<MatrixXd> llt_;
  VectorXd h_, g_, tau_a_, acc_, qr_, vr_, ar_, taur_, cmd_, volt_, held_cmd_, q_, v_, cur_, kp_, kd_;
};

}  // namespace

TrackingResult simulateTracking(const PathProblem& problem, const Solution& solution, const TrackingOptions& o) {
  validate(problem, o);
  TrackingResult res;
  const std::string bad = checkProfile(problem, solution);
  if (!bad.empty()) {
    res.error = "the profile cannot be read: " + bad;
    return res;
  }
  EvalOptions eo;
  eo.intervals = o.reference_intervals;
  Trajectory tr = sampleTrajectory(problem, solution, eo);
  if (tr.t.size() < 2) {
    res.error = "the profile cannot be read (the evaluator rejects it)";
    return res;
  }
  const int n = problem.dof();
  Reference ref(problem, std::move(tr));
  const double T = ref.duration();
  res.reference_time = T;

  // Motors: resolve the voltage limits (docs/tracking.md: sized for the torque limit and the
  // reference's peak joint speed, with 20 % headroom).
  std::vector<MotorParams> motors = o.motors;
  if (motors.size() == 1 && n > 1) motors.assign(static_cast<size_t>(n), motors[0]);
  if (!motors.empty()) {
    VectorXd peak_speed = VectorXd::Zero(n);
    PathDerivatives d(n);
    const Trajectory& rt = ref.trajectory();
    for (size_t k = 0; k < rt.s.size(); ++k) {
      problem.path().evaluate(rt.s[k], d);
      peak_speed = peak_speed.cwiseMax((d.dq * rt.sdot[k]).cwiseAbs());
    }
    const Limits& lim = problem.limits();
    for (int i = 0; i < n; ++i) {
      MotorParams& m = motors[static_cast<size_t>(i)];
      if (m.voltage_max > 0.0) continue;
      const double gk = std::abs(m.gear) * m.torque_constant;
      const double i_max = std::max(std::abs(lim.tau_min[i]), std::abs(lim.tau_max[i])) / gk;
      m.voltage_max = 1.2 * (m.resistance * i_max + m.emf_constant * std::abs(m.gear) * peak_speed[i]);
    }
  }
  res.motors = motors;

  ClosedLoop sys(problem, ref, o, motors);
  sys.setGains();
  res.kp = sys.kp();
  res.kd = sys.kd();
  CvodeConfig cfg;
  cfg.states = sys.states();
  cfg.rtol = o.rtol;
  cfg.atol = o.atol;
  cfg.silence_hnil = true;
  // An armature circuit with L/R below 0.1 ms is stiff against the motion's time scales: BDF with
  // Newton then; Adams otherwise (the default motor's 1 ms is not).
  for (const MotorParams& mp : motors)
    if (mp.inductance / mp.resistance < 1e-4) cfg.method = CvodeConfig::Method::kBdf;
  CvodeIntegrator cv(sys, cfg);
  if (!cv.ok()) {
    res.error = cv.message();
    return res;
  }
  double* y = cv.state();
  {
    VectorXd q(n), v(n), a(n), tau(n);
    ref.at(0.0, q, v, a, tau);
    for (int i = 0; i < n; ++i) {
      y[i] = q[i];
      y[n + i] = v[i];
    }
    for (int k = 2 * n; k < cfg.states; ++k) y[k] = 0.0;
    if (sys.hasMotors()) {
      // Start in electrical equilibrium with the first command.
      sys.command(0.0, y);
      for (int i = 0; i < n; ++i) y[2 * n + i] = sys.cmd()[i] / (sys.motor(i).gear * sys.motor(i).torque_constant);
    }
  }

  const double dt = o.rate_hz > 0.0 ? 1.0 / o.rate_hz : 1.0 / o.continuous_sample_hz;
  const double t_end = T + o.tail_s;
  const long steps = static_cast<long>(std::ceil(t_end / dt - 1e-9));
  const Kinematics* kin = problem.robot().kinematics();
  Jacobian J(6, n);
  Eigen::Vector3d p, pr;
  Eigen::Matrix3d R;
  VectorXd qv(n), vv(n), ta(n);
  std::vector<double> final_state(static_cast<size_t>(cfg.states));
  bool have_final = false;
  TrackingMetrics& m = res.metrics;
  double peak_e = 0.0, sum_e2 = 0.0, peak_tip = 0.0, sum_tip2 = 0.0, peak_cmd = 0.0, sat_time = 0.0;
  double peak_i = 0.0, peak_v = 0.0;
  auto record = [&](double t, bool clamped, double interval) {
    for (int i = 0; i < n; ++i) {
      qv[i] = y[i];
      vv[i] = y[n + i];
    }
    sys.applied(y, ta);
    res.t.push_back(t);
    res.q.push_back(qv);
    res.qdot.push_back(vv);
    res.q_ref.push_back(sys.qr());
    res.qdot_ref.push_back(sys.vr());
    res.tau_cmd.push_back(sys.cmd());
    res.tau_applied.push_back(ta);
    res.tau_ref.push_back(sys.taur());
    res.work.push_back(y[sys.workIndex()]);
    res.copper_loss.push_back(y[sys.workIndex() + 1]);
    const VectorXd e = sys.qr() - qv;
    peak_e = std::max(peak_e, e.cwiseAbs().maxCoeff());
    sum_e2 += e.squaredNorm();
    peak_cmd = std::max(peak_cmd, sys.cmd().cwiseAbs().maxCoeff());
    if (clamped) sat_time += interval;
    if (sys.hasMotors()) {
      VectorXd cur(n);
      for (int i = 0; i < n; ++i) cur[i] = y[2 * n + i];
      res.current.push_back(cur);
      res.voltage.push_back(sys.volt());
      peak_i = std::max(peak_i, cur.cwiseAbs().maxCoeff());
      peak_v = std::max(peak_v, sys.volt().cwiseAbs().maxCoeff());
    }
    if (kin != nullptr) {
      kin->toolPose(qv, p, R);
      kin->toolPose(sys.qr(), pr, R);
      const double te = (p - pr).norm();
      res.tip_error.push_back(te);
      peak_tip = std::max(peak_tip, te);
      sum_tip2 += te * te;
      kin->jacobian(qv, J);
      res.tip_speed.push_back((J.topRows(3) * vv).norm());
      kin->jacobian(sys.qr(), J);
      res.tip_speed_ref.push_back((J.topRows(3) * sys.vr()).norm());
    }
  };

  double t = 0.0;
  for (long k = 0; k <= steps; ++k) {
    const double t0 = std::min(static_cast<double>(k) * dt, t_end);
    const double t1 = std::min(static_cast<double>(k + 1) * dt, t_end);
    if (!have_final && t0 >= T) {
      std::copy(y, y + cfg.states, final_state.begin());
      have_final = true;
    }
    const bool clamped = sys.command(t0, y);
    sys.hold();
    record(t0, clamped, std::max(t1 - t0, 0.0));
    if (k == steps || !(t1 > t0)) break;
    // Integrate the held command over [t0, t1]; a step beyond t1 is interpolated back to t1 and
    // the integrator restarted there (the command jumps).
    if (!cv.reinit(t0)) {
      res.error = cv.message();
      return res;
    }
    while (t < t1) {
      if (cv.step(t1, &t) == CvodeIntegrator::Step::kFailure) {
        res.error = "closed-loop integration failed at t = " + std::to_string(t) + ": " + cv.message();
        return res;
      }
      if (!have_final && t >= T && T > t0) {
        if (!cv.interpolate(T, final_state.data())) {
          res.error = cv.message();
          return res;
        }
        have_final = true;
      }
    }
    if (!cv.interpolate(t1, y)) {
      res.error = cv.message();
      return res;
    }
    t = t1;
  }
  // The error at T (the control grid may not contain T).
  if (!have_final) std::copy(y, y + cfg.states, final_state.begin());
  {
    VectorXd q(n), v(n), a(n), tau(n);
    ref.at(T, q, v, a, tau);
    for (int i = 0; i < n; ++i) qv[i] = final_state[static_cast<size_t>(i)];
    m.final_joint_error = (q - qv).cwiseAbs().maxCoeff();
    if (kin != nullptr) {
      kin->toolPose(qv, p, R);
      kin->toolPose(q, pr, R);
      m.final_tip_error_mm = 1e3 * (p - pr).norm();
    }
  }
  const double samples = static_cast<double>(res.t.size());
  m.peak_joint_error = peak_e;
  m.rms_joint_error = std::sqrt(sum_e2 / samples);
  if (kin != nullptr) {
    m.peak_tip_error_mm = 1e3 * peak_tip;
    m.rms_tip_error_mm = 1e3 * std::sqrt(sum_tip2 / samples);
  }
  // Settling: the first sample at or after T from which every later sample is within tolerance.
  m.settling_time = TrackingMetrics::kNaN;
  for (size_t k = res.t.size(); k-- > 0;) {
    if ((res.q_ref[k] - res.q[k]).cwiseAbs().maxCoeff() > o.settling_tolerance) {
      if (k + 1 < res.t.size()) m.settling_time = std::max(0.0, res.t[k + 1] - T);
      break;
    }
    if (k == 0 || res.t[k - 1] < T) {
      m.settling_time = 0.0;
      break;
    }
  }
  m.peak_command_torque = peak_cmd;
  m.saturated_time = sat_time;
  if (sys.hasMotors()) {
    m.peak_current = peak_i;
    m.peak_voltage = peak_v;
    m.copper_loss = res.copper_loss.back();
  }
  res.valid = true;
  return res;
}

void writeTrackingCsv(const TrackingResult& r, std::ostream& out) {
  if (r.t.empty()) return;
  const int n = static_cast<int>(r.q.front().size());
  const bool motors = !r.current.empty(), tip = !r.tip_error.empty();
  out << "t";
  for (int i = 0; i < n; ++i) {
    const std::string j = std::to_string(i + 1);
    out << ",q" << j << ",qdot" << j << ",q_ref" << j << ",qdot_ref" << j << ",tau_cmd" << j << ",tau_applied" << j
        << ",tau_ref" << j;
    if (motors) out << ",current" << j << ",voltage" << j;
  }
  if (tip) out << ",tip_error_mm,tip_speed,tip_speed_ref";
  out << ",work,copper_loss\n";
  out.precision(10);
  for (size_t k = 0; k < r.t.size(); ++k) {
    out << r.t[k];
    for (int i = 0; i < n; ++i) {
      out << "," << r.q[k][i] << "," << r.qdot[k][i] << "," << r.q_ref[k][i] << "," << r.qdot_ref[k][i] << ","
          << r.tau_cmd[k][i] << "," << r.tau_applied[k][i] << "," << r.tau_ref[k][i];
      if (motors) out << "," << r.current[k][i] << "," << r.voltage[k][i];
    }
    if (tip) out << "," << 1e3 * r.tip_error[k] << "," << r.tip_speed[k] << "," << r.tip_speed_ref[k];
    out << "," << r.work[k] << "," << r.copper_loss[k] << "\n";
  }
}

}  // namespace tebench

namespace tebench {

nlohmann::json trackingRecord(const TrackingResult& r, const TrackingOptions& o, int points) {
  nlohmann::json j = nlohmann::json::object();
  j["controller"] = toString(o.controller);
  j["rate_hz"] = o.rate_hz;
  j["reference_time"] = r.reference_time;
  const size_t n = r.t.size();
  if (n == 0) return j;
  std::vector<size_t> idx;
  const size_t max_n = static_cast<size_t>(std::max(points, 1)) + 1;
  if (n <= max_n) {
    for (size_t k = 0; k < n; ++k) idx.push_back(k);
  } else {
    for (size_t k = 0; k < max_n; ++k)
      idx.push_back(static_cast<size_t>(std::lround(static_cast<double>(k) * static_cast<double>(n - 1) /
                                                    static_cast<double>(max_n - 1))));
  }
  // 7 significant digits, as the profile files (record.cpp): far below what a figure shows.
  auto round7 = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.7g", x);
    return std::strtod(buf, nullptr);
  };
  auto series = [&](const std::vector<double>& v, double scale) {
    nlohmann::json a = nlohmann::json::array();
    for (size_t k : idx) a.push_back(round7(scale * v[k]));
    return a;
  };
  auto joints = [&](const std::vector<VectorXd>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (Eigen::Index i = 0; i < v.front().size(); ++i) {
      nlohmann::json b = nlohmann::json::array();
      for (size_t k : idx) b.push_back(round7(v[k][i]));
      a.push_back(b);
    }
    return a;
  };
  j["t"] = series(r.t, 1.0);
  j["tau_cmd"] = joints(r.tau_cmd);
  j["tau_ref"] = joints(r.tau_ref);
  if (!r.tip_error.empty()) {
    j["tip_error_mm"] = series(r.tip_error, 1e3);
    j["tip_speed"] = series(r.tip_speed, 1.0);
    j["tip_speed_ref"] = series(r.tip_speed_ref, 1.0);
  }
  return j;
}

}  // namespace tebench

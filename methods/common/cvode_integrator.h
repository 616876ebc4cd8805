// One CVODE instance behind a small interface: RAII over the SUNDIALS context, state vector,
// integrator memory and the nonlinear or linear solver, and every SUNDIALS return code checked in
// one place. A failing call never goes unnoticed: setup failures leave ok() false, run-time
// failures return false / Step::kFailure, and message() says which call failed, its flag and
// CVODE's own text. SUNDIALS headers stay in cvode_integrator.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace tebench {

// The system y' = f(t, y) with optional root functions g(t, y), over raw arrays of the state size.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  // ydot = f(t, y). Return 0 on success, > 0 for a recoverable error (CVODE retries with a smaller
  // step), < 0 to stop the integration (Step::kFailure).
  virtual int rhs(double t, const double* y, double* ydot) = 0;
  // g = the root functions at (t, y) (as many as CvodeConfig::roots). Same return convention.
  virtual int roots(double t, const double* y, double* g) {
    (void)t;
    (void)y;
    (void)g;
    return 0;
  }
};

struct CvodeConfig {
  int states = 1;
  // kAdams: non-stiff Adams-Moulton with fixed-point iteration; kBdf: BDF with Newton iteration
  // on a dense matrix (finite-difference Jacobian).
  enum class Method { kAdams, kBdf } method = Method::kAdams;
  double rtol = 1e-10, atol = 1e-12;
  int roots = 0;                      // number of root functions of OdeSystem::roots
  std::vector<int> root_directions;   // empty: every direction; else one entry per root
  long max_steps = 0;                 // CVodeSetMaxNumSteps; 0 keeps CVODE's default
  bool silence_hnil = false;          // no "t + h = t" warnings
};

class CvodeIntegrator {
 public:
  // The system must outlive the integrator.
  CvodeIntegrator(OdeSystem& system, const CvodeConfig& config);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // Whether the setup succeeded (else message() says which call failed).
  bool ok() const { return ok_; }
  // The last failure: the SUNDIALS call, its flag and CVODE's own message.
  const std::string& message() const { return message_; }
  // The flag of the last failed call (0 when none failed).
  int lastFlag() const { return last_flag_; }

  // The state (config.states values); read after a step, written before reinit.
  double* state();
  // Restarts at (t0, state()). False on failure.
  bool reinit(double t0);
  // Sets the root directions (one per root: +1 rising, -1 falling, 0 both). False on failure.
  bool setRootDirections(const std::vector<int>& directions);
  // A wall-clock limit that holds inside CVODE: every right-hand-side and root-function call
  // first asks `expired`, and once it returns true the call stops the integration (step() returns
  // Step::kFailure and timedOut() is true until the next reinit). A check between steps cannot
  // reach CVODE's own loops (root location, step retries), which can run for minutes on extreme
  // inputs; empty: no limit.
  void setDeadline(std::function<bool()> expired) { expired_ = std::move(expired); }
  bool timedOut() const { return timed_out_; }

  // No step goes beyond t_stop (CVodeSetStopTime); the step that reaches it returns Step::kStop.
  // Held until changed (a value beyond the range integrated lifts it). False on failure.
  bool setStopTime(double t_stop);

  enum class Step { kStep, kRoot, kStop, kFailure };
  // One internal step towards t_out (CV_ONE_STEP); *t is the time reached, state() the solution.
  Step step(double t_out, double* t);
  // Which roots were found at the last Step::kRoot (one entry per root, nonzero where found).
  // False on failure.
  bool rootsFound(std::vector<int>& found);
  // The interpolated state at t inside the last step into out (config.states values).
  bool interpolate(double t, double* out);

 private:
  struct Impl;
  bool check(int flag, const char* call);
  bool pastDeadline();

  std::unique_ptr<Impl> impl_;
  OdeSystem& system_;
  int states_ = 0, roots_ = 0;
  bool ok_ = false;
  int last_flag_ = 0;
  std::function<bool()> expired_;
  bool timed_out_ = false;
  std::string message_, cvode_text_;
  friend struct CvodeCallbacks;
};

}  // namespace tebench

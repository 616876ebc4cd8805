#include "methods/common/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace tebench {

struct CvodeIntegrator::Impl {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, ytmp = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  SUNLinearSolver ls = nullptr;
  SUNMatrix A = nullptr;
  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (ytmp) N_VDestroy(ytmp);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// The C callbacks CVODE calls, forwarding to the OdeSystem (user data: the integrator).
struct CvodeCallbacks {
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<CvodeIntegrator*>(data);
    if (self->pastDeadline()) return -1;
    return self->system_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
    auto* self = static_cast<CvodeIntegrator*>(data);
    if (self->pastDeadline()) return -1;
    return self->system_.roots(t, N_VGetArrayPointer(y), g);
  }
  // Keeps CVODE's message for the failure report instead of printing it.
  static void error(int, const char* module, const char* function, char* msg, void* data) {
    auto* self = static_cast<CvodeIntegrator*>(data);
    self->cvode_text_ = std::string(module) + "/" + function + ": " + msg;
  }
};

bool CvodeIntegrator::check(int flag, const char* call) {
  if (flag >= 0) return true;
  last_flag_ = flag;
  message_ = std::string(call) + " failed (flag " + std::to_string(flag) + ")";
  if (!cvode_text_.empty()) message_ += ": " + cvode_text_;
  return false;
}

bool CvodeIntegrator::pastDeadline() {
  if (!timed_out_ && expired_ && expired_()) timed_out_ = true;
  return timed_out_;
}

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, const CvodeConfig& config)
    : impl_(std::make_unique<Impl>()), system_(system), states_(config.states), roots_(config.roots) {
  Impl& m = *impl_;
  auto fail = [&](const char* what) {
    message_ = std::string(what) + " failed";
    if (!cvode_text_.empty()) message_ += ": " + cvode_text_;
  };
  if (SUNContext_Create(nullptr, &m.ctx) != 0 || !m.ctx) {
    m.ctx = nullptr;
    fail("SUNContext_Create");
    return;
  }
  m.y = N_VNew_Serial(states_, m.ctx);
  m.ytmp = N_VNew_Serial(states_, m.ctx);
  if (!m.y || !m.ytmp) { fail("N_VNew_Serial"); return; }
  N_VConst(0.0, m.y);
  const bool bdf = config.method == CvodeConfig::Method::kBdf;
  m.mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, m.ctx);
  if (!m.mem) { fail("CVodeCreate"); return; }
  if (!check(CVodeSetErrHandlerFn(m.mem, &CvodeCallbacks::error, this), "CVodeSetErrHandlerFn") ||
      !check(CVodeInit(m.mem, &CvodeCallbacks::rhs, 0.0, m.y), "CVodeInit") ||
      !check(CVodeSetUserData(m.mem, this), "CVodeSetUserData") ||
      !check(CVodeSStolerances(m.mem, config.rtol, config.atol), "CVodeSStolerances"))
    return;
  if (config.max_steps > 0 && !check(CVodeSetMaxNumSteps(m.mem, config.max_steps), "CVodeSetMaxNumSteps")) return;
  if (config.silence_hnil && !check(CVodeSetMaxHnilWarns(m.mem, -1), "CVodeSetMaxHnilWarns")) return;
  if (roots_ > 0) {
    if (!check(CVodeRootInit(m.mem, roots_, &CvodeCallbacks::roots), "CVodeRootInit") ||
        !check(CVodeSetNoInactiveRootWarn(m.mem), "CVodeSetNoInactiveRootWarn"))
      return;
    if (!config.root_directions.empty() && !setRootDirections(config.root_directions)) return;
  }
  if (bdf) {
    m.A = SUNDenseMatrix(states_, states_, m.ctx);
    if (!m.A) { fail("SUNDenseMatrix"); return; }
    m.ls = SUNLinSol_Dense(m.y, m.A, m.ctx);
    if (!m.ls) { fail("SUNLinSol_Dense"); return; }
    if (!check(CVodeSetLinearSolver(m.mem, m.ls, m.A), "CVodeSetLinearSolver")) return;
  } else {
    m.nls = SUNNonlinSol_FixedPoint(m.y, 0, m.ctx);
    if (!m.nls) { fail("SUNNonlinSol_FixedPoint"); return; }
    if (!check(CVodeSetNonlinearSolver(m.mem, m.nls), "CVodeSetNonlinearSolver")) return;
  }
  ok_ = true;
}

CvodeIntegrator::~CvodeIntegrator() = default;

double* CvodeIntegrator::state() { return N_VGetArrayPointer(impl_->y); }

bool CvodeIntegrator::reinit(double t0) {
  cvode_text_.clear();
  timed_out_ = false;
  return check(CVodeReInit(impl_->mem, t0, impl_->y), "CVodeReInit");
}

bool CvodeIntegrator::setRootDirections(const std::vector<int>& directions) {
  if (static_cast<int>(directions.size()) != roots_) {
    message_ = "CVodeSetRootDirection: " + std::to_string(directions.size()) + " directions for " +
               std::to_string(roots_) + " roots";
    last_flag_ = CV_ILL_INPUT;
    return false;
  }
  std::vector<int> d = directions;  // CVODE takes a non-const pointer
  return check(CVodeSetRootDirection(impl_->mem, d.data()), "CVodeSetRootDirection");
}

bool CvodeIntegrator::setStopTime(double t_stop) {
  return check(CVodeSetStopTime(impl_->mem, t_stop), "CVodeSetStopTime");
}

CvodeIntegrator::Step CvodeIntegrator::step(double t_out, double* t) {
  const int flag = CVode(impl_->mem, t_out, impl_->y, t, CV_ONE_STEP);
  if (flag == CV_SUCCESS) return Step::kStep;
  if (flag == CV_ROOT_RETURN) return Step::kRoot;
  if (flag == CV_TSTOP_RETURN) return Step::kStop;
  if (flag >= 0) {
    // Any other nonnegative flag is unexpected.
    last_flag_ = flag;
    message_ = "CVode returned the unexpected flag " + std::to_string(flag);
    return Step::kFailure;
  }
  check(flag, "CVode");
  if (timed_out_) message_ = "time limit reached inside CVODE (" + message_ + ")";
  return Step::kFailure;
}

bool CvodeIntegrator::rootsFound(std::vector<int>& found) {
  found.resize(static_cast<size_t>(roots_));
  return check(CVodeGetRootInfo(impl_->mem, found.data()), "CVodeGetRootInfo");
}

bool CvodeIntegrator::interpolate(double t, double* out) {
  if (!check(CVodeGetDky(impl_->mem, t, 0, impl_->ytmp), "CVodeGetDky")) return false;
  const double* v = N_VGetArrayPointer(impl_->ytmp);
  for (int i = 0; i < states_; ++i) out[i] = v[i];
  return true;
}

}  // namespace tebench

// Hands an Nlp to Ipopt through its TNLP interface, under the process-wide lock.
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <regex>
#include <sstream>

#include "methods/ipopt/nlp.h"

namespace tebench::ipopt_detail {

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt 3.11 with MUMPS crashes when two solves run at once in one process, even on separate
// IpoptApplication objects (deps.md): every solve takes this lock for its whole duration.
std::mutex& ipoptMutex() {
  static std::mutex m;
  return m;
}

// Warm-start settings: start close to the previous optimum, with a small barrier parameter.
// Values from Ipopt's documentation on warm starts ("set the bound pushes to 1e-9 or smaller").
constexpr double kWarmBoundPush = 1e-9;
constexpr double kWarmMuInit = 1e-6;

const char* statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown Ipopt status";
}

Status mapStatus(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return Status::kSolved;
    case Ipopt::Solved_To_Acceptable_Level: return Status::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded: return Status::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded: return Status::kTimeLimit;
    case Ipopt::Infeasible_Problem_Detected: return Status::kInfeasible;
    default: return Status::kNumericalFailure;
  }
}

// Collects what Ipopt prints at warning level and below (the derivative checker's report).
class CaptureJournal final : public Ipopt::Journal {
 public:
  CaptureJournal() : Ipopt::Journal("tebench-capture", Ipopt::J_WARNING) {}
  std::string text;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override { text += str; }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* fmt, va_list ap) override {
    char buf[4096];
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    text += buf;
  }
  void FlushBufferImpl() override {}
};

class Tnlp final : public Ipopt::TNLP {
 public:
  Tnlp(Nlp& nlp, const PrimalDual& warm, IpoptRun& run) : nlp_(nlp), warm_(warm), run_(run) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp_.numVariables();
    m = nlp_.numConstraints();
    nnz_jac_g = nlp_.jacobianStructure().size();
    nnz_h_lag = nlp_.hessianStructure().size();
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    nlp_.bounds(x_l, x_u, g_l, g_u);
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    const bool have = !warm_.empty() && static_cast<Index>(warm_.x.size()) == n &&
                      static_cast<Index>(warm_.lambda.size()) == m;
    if (init_x) {
      if (have) std::copy(warm_.x.begin(), warm_.x.end(), x);
      else nlp_.initialPoint(x);
    }
    if (init_z) {
      if (!have) return false;
      std::copy(warm_.z_l.begin(), warm_.z_l.end(), z_L);
      std::copy(warm_.z_u.begin(), warm_.z_u.end(), z_U);
    }
    if (init_lambda) {
      if (!have) return false;
      std::copy(warm_.lambda.begin(), warm_.lambda.end(), lambda);
    }
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override { return nlp_.objective(x, &f); }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override { return nlp_.gradient(x, g); }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override { return nlp_.constraints(x, g); }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      const Triplets& t = nlp_.jacobianStructure();
      std::copy(t.row.begin(), t.row.begin() + nele, iRow);
      std::copy(t.col.begin(), t.col.begin() + nele, jCol);
      return true;
    }
    return nlp_.jacobian(x, values);
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele, Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      const Triplets& t = nlp_.hessianStructure();
      std::copy(t.row.begin(), t.row.begin() + nele, iRow);
      std::copy(t.col.begin(), t.col.begin() + nele, jCol);
      return true;
    }
    return nlp_.hessian(x, obj_factor, lambda, values);
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    run_.solution.x.assign(x, x + n);
    run_.solution.z_l.assign(z_L, z_L + n);
    run_.solution.z_u.assign(z_U, z_U + n);
    run_.solution.lambda.assign(lambda, lambda + m);
    run_.objective = obj_value;
  }

 private:
  Nlp& nlp_;
  const PrimalDual& warm_;
  IpoptRun& run_;
};

int countCheckerErrors(const std::string& text) {
  if (text.find("No errors detected by derivative checker") != std::string::npos) return 0;
  static const std::regex re("Derivative checker detected ([0-9]+) error");
  std::smatch m;
  if (std::regex_search(text, m, re)) return std::stoi(m[1]);
  return -1;
}

}  // namespace

IpoptRun runIpopt(Nlp& nlp, const IpoptSettings& st, const PrimalDual& warm) {
  IpoptRun run;
  std::lock_guard<std::mutex> lock(ipoptMutex());
  try {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication();
    Ipopt::SmartPtr<Ipopt::OptionsList> o = app->Options();
    o->SetStringValue("sb", "yes");  // no banner
    o->SetIntegerValue("print_level", st.print_level);
    o->SetNumericValue("tol", st.tol);
    o->SetIntegerValue("max_iter", st.max_iter);
    o->SetNumericValue("max_cpu_time", st.time_limit_s);
    o->SetStringValue("linear_solver", "mumps");
    o->SetIntegerValue("mumps_pivot_order", st.mumps_pivot_order);
    o->SetIntegerValue("mumps_mem_percent", st.mumps_mem_percent);
    // Bounds are not relaxed: interior b (ipopt) and s in [0, s_f] (ipopt-time) must stay inside.
    o->SetNumericValue("bound_relax_factor", 0.0);
    o->SetNumericValue("bound_push", st.bound_push);
    o->SetNumericValue("bound_frac", st.bound_push);
    o->SetStringValue("mu_strategy", st.mu_strategy);
    o->SetNumericValue("acceptable_tol", st.acceptable_tol);
    o->SetNumericValue("acceptable_constr_viol_tol", st.acceptable_constr_viol_tol);
    o->SetNumericValue("acceptable_compl_inf_tol", st.acceptable_compl_inf_tol);
    o->SetNumericValue("acceptable_obj_change_tol", st.acceptable_obj_change_tol);
    o->SetIntegerValue("acceptable_iter", st.acceptable_iter);
    // No iterative refinement unless the residual asks for it: one back-solve less per
    // iteration (MUMPS dominates the run time; measured -10% on two-link-line, N = 1000).
    o->SetIntegerValue("min_refinement_steps", 0);
    if (nlp.constraintsLinear()) {
      o->SetStringValue("jac_c_constant", "yes");
      o->SetStringValue("jac_d_constant", "yes");
    }
    if (!warm.empty() && st.warm_start_duals) {
      o->SetStringValue("warm_start_init_point", "yes");
      o->SetNumericValue("warm_start_bound_push", kWarmBoundPush);
      o->SetNumericValue("warm_start_slack_bound_push", kWarmBoundPush);
      o->SetNumericValue("warm_start_mult_bound_push", kWarmBoundPush);
      o->SetNumericValue("mu_init", kWarmMuInit);
    }
    Ipopt::SmartPtr<CaptureJournal> capture;
    if (st.derivative_test != "none") {
      o->SetStringValue("derivative_test", st.derivative_test);
      capture = new CaptureJournal();
      app->Jnlst()->AddJournal(Ipopt::GetRawPtr(capture));
    }
    std::istringstream no_options_file;  // never read ./ipopt.opt
    Ipopt::ApplicationReturnStatus s = app->Initialize(no_options_file);
    if (s == Ipopt::Solve_Succeeded) {
      Ipopt::SmartPtr<Ipopt::TNLP> tnlp = new Tnlp(nlp, warm, run);
      s = app->OptimizeTNLP(tnlp);
    }
    run.status = mapStatus(s);
    run.status_code = static_cast<int>(s);
    run.status_name = statusName(s);
    if (Ipopt::IsValid(app->Statistics())) run.iterations = app->Statistics()->IterationCount();
    if (Ipopt::IsValid(capture)) {
      run.checker_output = capture->text;
      run.derivative_errors = countCheckerErrors(capture->text);
    }
  } catch (const std::exception& e) {
    run.status = Status::kError;
    run.status_name = std::string("exception: ") + e.what();
  } catch (...) {
    run.status = Status::kError;
    run.status_name = "unknown exception from Ipopt";
  }
  return run;
}

}  // namespace tebench::ipopt_detail

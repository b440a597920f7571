#include "flexsim/integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "flexsim/exponential_adams.hpp"
#include "serial_ops.hpp"

namespace flexsim {

// ---- names and settings -----------------------------------------------------------------------

const MethodName kMethodNames[10] = {{"bdf", Method::BdfDense, true},
                                    {"bdf-spgmr", Method::BdfSpgmr, true},
                                    {"adams", Method::Adams, true},
                                    {"adams-fp", Method::AdamsFixedPoint, true},
                                    {"dopri5", Method::DormandPrince, true},
                                    {"rk8", Method::Fehlberg8, true},
                                    {"exp-adams", Method::ExponentialAdams, true},
                                    {"ark548", Method::Ark548, false},
                                    {"cashkarp5", Method::CashKarp5, false},
                                    {"auto", Method::Auto, true}};

bool method_from_name(const std::string& name, Method* out, bool user_facing_only) {
  for (const MethodName& m : kMethodNames) {
    if (name == m.name && (m.user_facing || !user_facing_only)) {
      *out = m.method;
      return true;
    }
  }
  return false;
}

const char* method_name(Method m) {
  for (const MethodName& mn : kMethodNames) {
    if (mn.method == m) return mn.name;
  }
  return "?";
}

std::string user_facing_method_names(const char* separator) {
  std::string s;
  for (const MethodName& m : kMethodNames) {
    if (m.user_facing) s += (s.empty() ? "" : separator) + std::string(m.name);
  }
  return s;
}

bool valid_rtol(double rtol) { return rtol > 0 && rtol <= 0.1; }

bool valid_max_local_error(double e) { return e > 0; }

bool fixed_step_method(Method method) { return method == Method::ExponentialAdams; }

bool fixed_step_method(const std::string& integrator) {
  Method m;
  return method_from_name(integrator, &m, false) && fixed_step_method(m);
}

IntegratorOptions integrator_options(const SimulationSettings& s) {
  IntegratorOptions opt;
  if (!method_from_name(s.integrator, &opt.method)) {
    throw std::invalid_argument("unknown integrator " + s.integrator + " (" + user_facing_method_names() + ")");
  }
  opt.rtol = s.rtol;
  opt.atol_factor = s.atol_factor;
  opt.max_step = s.max_step;
  opt.max_local_error = s.max_local_error;
  return opt;
}

// ---- the SUNDIALS driver ----------------------------------------------------------------------

namespace {
struct Callback {
  Plant* plant;
  std::string error;
};

int rhs_cb(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* cb = static_cast<Callback*>(data);
  try {
    cb->plant->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    for (sunindextype i = 0; i < N_VGetLength(ydot); ++i) {
      if (!std::isfinite(NV_Ith_S(ydot, i))) {
        cb->error = "right-hand side is not finite in " + cb->plant->state_name(static_cast<int>(i)) +
                    " at t = " + std::to_string(t);
        return 1;
      }
    }
    return 0;
  } catch (const RecoverableRhsError& e) {
    cb->error = e.what();
    return 1;   // recoverable: the integrator retries with a smaller step
  } catch (const std::exception& e) {
    cb->error = e.what();
    return -1;
  }
}

void err_cb(int, const char* module, const char* function, char* msg, void* data) {
  auto* cb = static_cast<Callback*>(data);
  if (!cb->error.empty()) cb->error += "; ";
  cb->error += std::string(module) + "/" + function + ": " + msg;
}

}  // namespace

struct Integrator::Sundials {
  Sundials(Plant& plant, const IntegratorOptions& opt) : plant_(plant), opt_(opt), cb_{&plant, {}} {
    if (opt.method == Method::Auto) throw std::logic_error("integrator auto: resolve_method() first (stiffness.hpp)");
    const bool exp_adams = opt.method == Method::ExponentialAdams;
    const bool explicit_rk = opt.method == Method::DormandPrince || opt.method == Method::Fehlberg8 ||
                             opt.method == Method::Ark548 || opt.method == Method::CashKarp5 || exp_adams;
    if (exp_adams) {
      // its step: the fewest equal steps of at most max_step in each output interval
      if (!(opt.max_step > 0)) throw std::invalid_argument("exp-adams takes fixed steps: give max_step > 0 (s), its step");
      if (plant.size() > kExpAdamsMaxStates) {
        throw std::invalid_argument("integrator exp-adams forms n x n matrix functions of its Jacobian at the start, O(n^3): " +
                                    std::to_string(plant.size()) + " states, over its limit of " +
                                    std::to_string(kExpAdamsMaxStates) + " (use adams-fp or bdf-spgmr)");
      }
      if (!valid_max_local_error(opt.max_local_error)) throw std::invalid_argument("exp-adams: max_local_error must be > 0");
      opt_.fixed_step = opt.max_step;
    }
    if (opt.fixed_step > 0 && !explicit_rk) {
      throw std::invalid_argument(std::string("a fixed step needs an explicit method, not ") + method_name(opt.method));
    }
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    const int n = plant.size();
    y_ = N_VNew_Serial(n, ctx_);
    yout_ = N_VNew_Serial(n, ctx_);
    atol_ = N_VNew_Serial(n, ctx_);
    if (!opt.library_vector_ops) use_compiled_serial_ops(y_);   // the integrators' own vectors are clones of y_
    const std::vector<double> y0 = plant.initial_state(), scale = plant.state_scale();
    for (int i = 0; i < n; ++i) {
      NV_Ith_S(y_, i) = y0[i];
      NV_Ith_S(atol_, i) = opt.rtol * opt.atol_factor * scale[i];
      if (exp_adams) le_size_.push_back(opt.atol_factor * scale[i]);
    }
    erk_ = explicit_rk;
    if (erk_) {
      mem_ = ERKStepCreate(rhs_cb, 0.0, y_, ctx_);
      check(mem_ != nullptr, "ERKStepCreate");
      check(ERKStepSetUserData(mem_, &cb_) == 0, "ERKStepSetUserData");
      ERKStepSetErrHandlerFn(mem_, err_cb, &cb_);
      check(ERKStepSVtolerances(mem_, opt.rtol, atol_) == 0, "ERKStepSVtolerances");
      ARKODE_ERKTableID table = ARKODE_DORMAND_PRINCE_7_4_5;
      if (opt.method == Method::Fehlberg8 || exp_adams) table = ARKODE_FEHLBERG_13_7_8;
      if (opt.method == Method::Ark548) table = ARKODE_ARK548L2SAb_ERK_8_4_5;
      if (opt.method == Method::CashKarp5) table = ARKODE_CASH_KARP_6_4_5;
      check(ERKStepSetTableNum(mem_, table) == 0, "ERKStepSetTableNum");
      ERKStepSetMaxNumSteps(mem_, opt.max_steps);
      if (opt.max_step > 0) ERKStepSetMaxStep(mem_, opt.max_step);
      if (opt_.fixed_step > 0) {
        table_ = ARKodeButcherTable_LoadERK(table);
        check(table_ != nullptr, "ARKodeButcherTable_LoadERK");
        for (int j = 0; j < table_->stages; ++j) k_.push_back(N_VClone(y_));
        ytmp_ = N_VClone(y_);
      }
    } else {
      const bool adams = opt.method == Method::Adams || opt.method == Method::AdamsFixedPoint;
      mem_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx_);
      check(mem_ != nullptr, "CVodeCreate");
      check(CVodeInit(mem_, rhs_cb, 0.0, y_) == 0, "CVodeInit");
      check(CVodeSetUserData(mem_, &cb_) == 0, "CVodeSetUserData");
      CVodeSetErrHandlerFn(mem_, err_cb, &cb_);
      check(CVodeSVtolerances(mem_, opt.rtol, atol_) == 0, "CVodeSVtolerances");
      CVodeSetMaxNumSteps(mem_, opt.max_steps);
      if (opt.max_step > 0) CVodeSetMaxStep(mem_, opt.max_step);
      if (opt.method == Method::BdfSpgmr) {
        ls_ = SUNLinSol_SPGMR(y_, SUN_PREC_NONE, 0, ctx_);
        check(CVodeSetLinearSolver(mem_, ls_, nullptr) == 0, "CVodeSetLinearSolver");
      } else if (opt.method == Method::BdfDense || opt.method == Method::Adams) {
        // Adams with Newton iteration and a dense difference-quotient Jacobian as well
        A_ = SUNDenseMatrix(n, n, ctx_);
        ls_ = SUNLinSol_Dense(y_, A_, ctx_);
        if (!opt.library_vector_ops) use_compiled_dense_ops(A_, ls_);
        check(CVodeSetLinearSolver(mem_, ls_, A_) == 0, "CVodeSetLinearSolver");
      } else if (opt.method == Method::AdamsFixedPoint) {
        // functional iteration of the corrector: no Jacobian, no linear solve
        nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);   // no Anderson acceleration: it doubled the steps on Fig. 8
        check(nls_ != nullptr, "SUNNonlinSol_FixedPoint");
        check(CVodeSetNonlinearSolver(mem_, nls_) == 0, "CVodeSetNonlinearSolver");
      }
    }
  }
  ~Sundials() {
    for (N_Vector k : k_) N_VDestroy(k);
    if (ytmp_) N_VDestroy(ytmp_);
    if (table_) ARKodeButcherTable_Free(table_);
    if (erk_) {
      ERKStepFree(&mem_);
    } else {
      CVodeFree(&mem_);
    }
    if (nls_) SUNNonlinSolFree(nls_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    N_VDestroy(atol_);
    N_VDestroy(yout_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  Sundials(const Sundials&) = delete;
  Sundials& operator=(const Sundials&) = delete;

  /// One step towards tout (the explicit methods: never past it); false on failure.
  bool step(double tout) {
    if (opt_.method == Method::ExponentialAdams) return exp_adams_step(tout);
    if (opt_.fixed_step > 0) return fixed_step(tout);
    int flag;
    if (erk_) {
      ERKStepSetStopTime(mem_, tout);
      flag = ERKStepEvolve(mem_, tout, y_, &tn_, ARK_ONE_STEP);
    } else {
      flag = CVode(mem_, tout, y_, &tn_, CV_ONE_STEP);
    }
    return flag >= 0;
  }

  /// The next fixed step towards tout: the output interval [t0, tout] in m equal steps of at
  /// most fixed_step, t_i = t0 + i (tout - t0) / m with no sum of steps (ARKODE's own fixed step,
  /// once cut short at a stop time, kept the shortened step, and its step sequence drifted: an
  /// h/2 reference of case 1 was 1e-9 off an h one after 130 s, 2e-11 without it).  Sets *t, *H.
  void next_fixed_step(double tout, double* t, double* H) {
    if (tout != fx_tout_) {
      fx_tout_ = tout;
      fx_t0_ = tn_;
      fx_m_ = std::max(1.0, std::ceil((tout - tn_) / opt_.fixed_step * (1 - 1e-12)));
      fx_i_ = 0;
    }
    *H = (tout - fx_t0_) / fx_m_;
    *t = fx_t0_ + fx_i_ * *H;
  }
  /// After a fixed step: its counts and tn.
  void end_fixed_step(double tout, double H) {
    ++fx_i_;
    ++fx_steps_;
    fx_last_ = H;
    tn_ = fx_i_ == fx_m_ ? tout : fx_t0_ + fx_i_ * H;
  }

  /// One step of the explicit table from (t, y_) to t + H, in y_.
  bool table_step(double t, double H) {
    const int S = table_->stages;
    for (int j = 0; j < S; ++j) {
      // k_j = f(t + c_j H, y + H sum_l A_jl k_l)
      N_VScale(1.0, y_, ytmp_);
      for (int l = 0; l < j; ++l) {
        if (table_->A[j][l] != 0) N_VLinearSum(1.0, ytmp_, H * table_->A[j][l], k_[l], ytmp_);
      }
      ++fx_rhs_;
      if (rhs_cb(t + table_->c[j] * H, ytmp_, k_[j], &cb_) != 0) return false;
    }
    for (int j = 0; j < S; ++j) {
      if (table_->b[j] != 0) N_VLinearSum(1.0, y_, H * table_->b[j], k_[j], y_);   // y += H sum_j b_j k_j
    }
    return true;
  }

  /// One step of the explicit table at a fixed step (next_fixed_step()).
  bool fixed_step(double tout) {
    double t, H;
    next_fixed_step(tout, &t, &H);
    if (!table_step(t, H)) return false;
    end_fixed_step(tout, H);
    return true;
  }

  /// One step of the exponential Adams method (exponential_adams.hpp) at a fixed step
  /// (next_fixed_step()).  At the start, and wherever the step changes (a shorter last output
  /// interval) or the plant's inputs do (reinit()): J = df/dy at (t, y) by central differences,
  /// then the first k - 1 steps by the rk8 table in 4 substeps each (at omega h = 0.3, rk8's
  /// error on an oscillation is 3e-17 of its amplitude a substep: its stability polynomial), one
  /// right-hand side a step after that.  Its rhs_evals count the Jacobian's columns and the
  /// starting steps.  Its error test: local_error_test() after every step from the (k + 1)-th
  /// value of a start on; a step too large for it ends the run there, or as a right-hand side
  /// that is not finite or cannot be evaluated (IntegratorError).
  bool exp_adams_step(double tout) {
    double t, H;
    next_fixed_step(tout, &t, &H);
    if (!ea_ || std::fabs(H - ea_->h()) > 1e-12 * H) {
      if (!start_exp_adams(t, H)) return false;
    }
    double* y = N_VGetArrayPointer(y_);
    if (ea_->ready()) {
      ea_->advance(y);
    } else {
      for (int sub = 0; sub < 4; ++sub) {
        if (!table_step(t + sub * H / 4, H / 4)) return false;
      }
    }
    ++fx_rhs_;
    if (rhs_cb(t + H, y_, ytmp_, &cb_) != 0) return false;
    ea_->push(y, N_VGetArrayPointer(ytmp_));
    if (ea_->has_local_error() && !local_error_test(t + H)) return false;
    end_fixed_step(tout, H);
    return true;
  }

  /// exp-adams' error test of the step to t: its local error estimate le (exponential_adams.hpp)
  /// relative to the state's size, r = max_i |le_i| / (|y_i| + atol_factor scale_i), is recorded
  /// (the largest in stats()); r > max_local_error fails the step, and since the step is fixed,
  /// the run (false, with the reason).
  bool local_error_test(double t) {
    // the largest |le_i| / s_i, s_i = |y_i| + atol_factor scale_i, as a / b: no division a
    // component (a NaN, which rhs_cb's check of f leaves to an overflow, takes over and fails)
    const Eigen::VectorXd& le = ea_->local_error();
    double a = std::fabs(le[0]), b = std::fabs(NV_Ith_S(y_, 0)) + le_size_[0];
    le_last_in_ = 0;
    for (int i = 1; i < plant_.size(); ++i) {
      const double e = std::fabs(le[i]), s = std::fabs(NV_Ith_S(y_, i)) + le_size_[i];
      if (!(e * b <= a * s)) a = e, b = s, le_last_in_ = i;
    }
    const double r = a / b;
    if (le_max_in_ < 0 || r > le_max_ || std::isnan(r)) {
      le_max_ = r;
      le_max_t_ = t;
      le_max_in_ = le_last_in_;
    }
    if (r <= opt_.max_local_error) return true;
    std::ostringstream os;
    os << "exp-adams: the local error estimate of the step to t = " << t << " s is " << r << " of the size of "
       << plant_.state_name(le_last_in_) << " (|y| + atol_factor scale), over max_local_error " << opt_.max_local_error
       << ": the step is too large here, for accuracy or stability (docs/numerics.md); a smaller max_step";
    cb_.error = os.str();
    return false;
  }

  bool start_exp_adams(double t, double H) {
    const int n = plant_.size();
    const std::vector<double> scale = plant_.state_scale();
    Eigen::MatrixXd J(n, n);
    N_Vector yp = N_VClone(y_), fp = N_VClone(y_), fm = N_VClone(y_);
    bool ok = true;
    for (int j = 0; j < n && ok; ++j) {
      // central difference: O(d^2) truncation, round-off eps |f| / d
      const double d = 1e-5 * std::max(std::fabs(NV_Ith_S(y_, j)), scale[j]);
      N_VScale(1.0, y_, yp);
      NV_Ith_S(yp, j) += d;
      ok = rhs_cb(t, yp, fp, &cb_) == 0;
      NV_Ith_S(yp, j) -= 2 * d;
      ok = ok && rhs_cb(t, yp, fm, &cb_) == 0;
      fx_rhs_ += 2;
      for (int i = 0; i < n && ok; ++i) J(i, j) = (NV_Ith_S(fp, i) - NV_Ith_S(fm, i)) / (2 * d);
    }
    ok = ok && rhs_cb(t, y_, fp, &cb_) == 0;
    ++fx_rhs_;
    if (ok) {
      ea_ = std::make_unique<ExponentialAdams>(J, H, kExpAdamsOrder);
      ea_->push(N_VGetArrayPointer(y_), N_VGetArrayPointer(fp));
    }
    N_VDestroy(yp);
    N_VDestroy(fp);
    N_VDestroy(fm);
    return ok;
  }

  /// y(t) for t <= tn into yout (the explicit methods: exactly y_ when t is the step's end).
  void interpolate(double t) {
    if (t == tn_) {
      N_VScale(1.0, y_, yout_);
      return;
    }
    if (table_) throw std::logic_error("a fixed-step run stops only at output times (t = tout)");
    const int flag = erk_ ? ERKStepGetDky(mem_, t, 0, yout_) : CVodeGetDky(mem_, t, 0, yout_);
    if (flag != 0) throw std::runtime_error("SUNDIALS interpolation failed at t = " + std::to_string(t));
  }

  void reinit(double t, const double* y) {
    base_ += stats();
    for (int i = 0; i < plant_.size(); ++i) NV_Ith_S(y_, i) = y[i];
    tn_ = t;
    fx_tout_ = NAN;
    fx_steps_ = fx_rhs_ = 0;
    le_max_ = le_max_t_ = 0;
    le_max_in_ = le_last_in_ = -1;
    ea_.reset();
    const int flag = erk_ ? ERKStepReInit(mem_, rhs_cb, t, y_) : CVodeReInit(mem_, t, y_);
    check(flag == 0, "ReInit");
  }

  /// Statistics since the last reinit().

  IntegratorStats stats() const {
    IntegratorStats s;
    long v = 0;
    if (table_) {
      s.steps = fx_steps_;
      s.rhs_evals = fx_rhs_;
      s.last_step = fx_last_;
      s.local_error = le_max_;
      s.local_error_t = le_max_t_;
      s.local_error_in = le_max_in_;
    } else if (erk_) {
      long nfe = 0;
      ERKStepGetNumSteps(mem_, &v);
      s.steps = v;
      ERKStepGetNumRhsEvals(mem_, &nfe);
      s.rhs_evals = nfe;
      ERKStepGetNumErrTestFails(mem_, &v);
      s.err_test_fails = v;
      ERKStepGetLastStep(mem_, &s.last_step);
    } else {
      CVodeGetNumSteps(mem_, &v);
      s.steps = v;
      CVodeGetNumRhsEvals(mem_, &v);
      s.rhs_evals = v;
      CVodeGetNumErrTestFails(mem_, &v);
      s.err_test_fails = v;
      CVodeGetNumNonlinSolvConvFails(mem_, &v);
      s.nonlin_fails = v;
      if (ls_) {
        CVodeGetNumJacEvals(mem_, &v);
        s.jac_evals = v;
        CVodeGetNumLinIters(mem_, &v);
        s.lin_iters = v;
        long nfels = 0;
        CVodeGetNumLinRhsEvals(mem_, &nfels);
        s.rhs_evals += nfels;   // difference-quotient Jacobian and Jacobian-vector products
      }
      CVodeGetLastStep(mem_, &s.last_step);
    }
    return s;
  }

  /// The failure diagnostic: time, last step, the component with the largest weighted error.
  std::string diagnose(double t, const IntegratorStats& s) const {
    std::ostringstream os;
    os << "integrator failed at t = " << t << " s (last step " << s.last_step << " s";
    N_Vector ele = N_VClone(y_), ewt = N_VClone(y_);
    // a fixed step (table_) has no error estimate: SUNDIALS' would be of no step it took
    const int a = table_ ? -1 : erk_ ? ERKStepGetEstLocalErrors(mem_, ele) : CVodeGetEstLocalErrors(mem_, ele);
    const int b = table_ ? -1 : erk_ ? ERKStepGetErrWeights(mem_, ewt) : CVodeGetErrWeights(mem_, ewt);
    if (a == 0 && b == 0) {
      int worst = 0;
      double wmax = -1;
      for (sunindextype i = 0; i < N_VGetLength(ele); ++i) {
        const double e = std::fabs(NV_Ith_S(ele, i) * NV_Ith_S(ewt, i));
        if (e > wmax) {
          wmax = e;
          worst = static_cast<int>(i);
        }
      }
      os << ", largest weighted local error in " << plant_.state_name(worst);
    } else if (ea_ && le_last_in_ >= 0) {   // exp-adams' own estimate of its last step
      os << ", largest weighted local error in " << plant_.state_name(le_last_in_);
    }
    N_VDestroy(ele);
    N_VDestroy(ewt);
    os << ")";
    if (!cb_.error.empty()) os << ": " << cb_.error;
    return os.str();
  }

  static void check(bool ok, const char* what) {
    if (!ok) throw std::runtime_error(std::string("SUNDIALS setup failed: ") + what);
  }
  Plant& plant_;
  IntegratorOptions opt_;
  Callback cb_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, yout_ = nullptr, atol_ = nullptr;   // state at tn; at the last output
  double tn_ = 0;      // time of the last step
  IntegratorStats base_;   // counts before the last reinit()
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  void* mem_ = nullptr;
  bool erk_ = false;
  // the fixed step (fixed_step()): the table, its stages, the interval and the counts
  ARKodeButcherTable table_ = nullptr;
  std::vector<N_Vector> k_;
  N_Vector ytmp_ = nullptr;
  double fx_tout_ = NAN, fx_t0_ = 0, fx_m_ = 1, fx_last_ = 0;
  long fx_i_ = 0, fx_steps_ = 0, fx_rhs_ = 0;
  std::unique_ptr<ExponentialAdams> ea_;   // exp-adams: the method at the current step
  // exp-adams' error test (local_error_test()): the largest estimate since the last
  // reinit(), its time and component, and the component of the last step's (-1: none)
  double le_max_ = 0, le_max_t_ = 0;
  int le_max_in_ = -1, le_last_in_ = -1;
  std::vector<double> le_size_;   // atol_factor scale_i
};

Integrator::Integrator(Plant& plant, const IntegratorOptions& opt) : s_(std::make_unique<Sundials>(plant, opt)) {
  N_VScale(1.0, s_->y_, s_->yout_);
}

Integrator::~Integrator() = default;

const double* Integrator::y() const { return N_VGetArrayPointer(s_->yout_); }

IntegratorStats Integrator::stats() const {
  IntegratorStats s = s_->stats();
  s += s_->base_;
  return s;
}

bool Integrator::advance_to(double t, double tout, const std::function<bool()>& stop) {
  Sundials& s = *s_;
  s.cb_.error.clear();
  for (long n = 0; s.tn_ < t; ++n) {
    if (stop && stop()) {
      t_ = s.tn_;
      N_VScale(1.0, s.y_, s.yout_);
      return false;
    }
    if (n >= s.opt_.max_steps) {
      // keep what made the steps shrink (a right-hand side that kept failing, say)
      const std::string why = s.cb_.error.empty() ? "" : " (after: " + s.cb_.error + ")";
      s.cb_.error = std::to_string(s.opt_.max_steps) + " steps taken before reaching t = " + std::to_string(tout) + why;
      throw IntegratorError(s.diagnose(s.tn_, stats()), s.tn_, stats());
    }
    if (!s.step(tout)) throw IntegratorError(s.diagnose(s.tn_, stats()), s.tn_, stats());
  }
  s.interpolate(t);
  t_ = t;
  return true;
}

void Integrator::reinit(double t, const double* y) {
  s_->reinit(t, y);
  t_ = t;
  N_VScale(1.0, s_->y_, s_->yout_);
}

IntegratorStats integrate(Plant& plant, double t_end, double output_dt, const IntegratorOptions& opt,
                          const std::function<void(double, const double*)>& output) {
  Integrator integ(plant, opt);
  output(0.0, integ.y());
  for (long k = 1; integ.t() < t_end; ++k) {
    const double tout = std::min(t_end, k * output_dt);
    integ.advance_to(tout, tout);
    output(integ.t(), integ.y());
  }
  return integ.stats();
}

}  // namespace flexsim

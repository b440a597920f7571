// CVODE's methods (method_family.hpp): BDF (the paper's Gear method) with a dense direct or a
// matrix-free SPGMR linear solver, and Adams with a Newton corrector on a dense
// difference-quotient Jacobian (adams) or a fixed-point corrector (adams-fp).  CVODE steps past
// the output time and interpolates there with its own order.
#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "method_family.hpp"
#include "serial_ops.hpp"

namespace flexsim {

namespace {

class CvodeFamily : public MethodFamily {
 public:
  CvodeFamily(Plant& plant, const IntegratorOptions& opt) : MethodFamily(plant, opt), atol_(new_atol()) {
    const bool adams = opt.method == Method::Adams || opt.method == Method::AdamsFixedPoint;
    mem_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx);
    check(mem_ != nullptr, "CVodeCreate");
    check(CVodeInit(mem_, rhs_cb, 0.0, y) == 0, "CVodeInit");
    check(CVodeSetUserData(mem_, &cb) == 0, "CVodeSetUserData");
    CVodeSetErrHandlerFn(mem_, err_cb, &cb);
    check(CVodeSVtolerances(mem_, opt.rtol, atol_) == 0, "CVodeSVtolerances");
    CVodeSetMaxNumSteps(mem_, opt.max_steps);
    if (opt.max_step > 0) CVodeSetMaxStep(mem_, opt.max_step);
    if (opt.method == Method::BdfSpgmr) {
      ls_ = SUNLinSol_SPGMR(y, SUN_PREC_NONE, 0, ctx);
      check(CVodeSetLinearSolver(mem_, ls_, nullptr) == 0, "CVodeSetLinearSolver");
    } else if (opt.method == Method::BdfDense || opt.method == Method::Adams) {
      // Adams with Newton iteration and a dense difference-quotient Jacobian as well
      A_ = SUNDenseMatrix(plant.size(), plant.size(), ctx);
      ls_ = SUNLinSol_Dense(y, A_, ctx);
      if (!opt.library_vector_ops) use_compiled_dense_ops(A_, ls_);
      check(CVodeSetLinearSolver(mem_, ls_, A_) == 0, "CVodeSetLinearSolver");
    } else {
      // functional iteration of the corrector: no Jacobian, no linear solve
      nls_ = SUNNonlinSol_FixedPoint(y, 0, ctx);   // no Anderson acceleration: it doubled the steps on Fig. 8
      check(nls_ != nullptr, "SUNNonlinSol_FixedPoint");
      check(CVodeSetNonlinearSolver(mem_, nls_) == 0, "CVodeSetNonlinearSolver");
    }
  }
  ~CvodeFamily() override {
    CVodeFree(&mem_);
    if (nls_) SUNNonlinSolFree(nls_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    N_VDestroy(atol_);
  }

  bool step(double tout) override { return CVode(mem_, tout, y, &tn, CV_ONE_STEP) >= 0; }

 protected:
  bool dense_output(double t, N_Vector out) const override { return CVodeGetDky(mem_, t, 0, out) == 0; }

  void restart() override { check(CVodeReInit(mem_, tn, y) == 0, "ReInit"); }

  IntegratorStats stretch_stats() const override {
    IntegratorStats s;
    long v = 0;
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
      CVodeGetNumLinRhsEvals(mem_, &v);
      s.rhs_evals += v;   // difference-quotient Jacobian and Jacobian-vector products
    }
    CVodeGetLastStep(mem_, &s.last_step);
    return s;
  }

  int worst_component() const override {
    N_Vector ele = N_VClone(y), ewt = N_VClone(y);
    int worst = -1;
    if (CVodeGetEstLocalErrors(mem_, ele) == 0 && CVodeGetErrWeights(mem_, ewt) == 0) {
      worst = weighted_worst(ele, ewt);
    }
    N_VDestroy(ele);
    N_VDestroy(ewt);
    return worst;
  }

 private:
  N_Vector atol_;
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
};

}   // namespace

std::unique_ptr<MethodFamily> make_cvode_family(Plant& plant, const IntegratorOptions& opt) {
  return std::make_unique<CvodeFamily>(plant, opt);
}

}   // namespace flexsim

// ARKODE's explicit Runge-Kutta tables with error control (method_family.hpp): Dormand-Prince
// 5(4), Fehlberg 8(7), and two reference-only ones, Kennedy-Carpenter ARK5(4)8L[2]SAb and Cash-Karp
// 5(4).  They step exactly onto each output time (ARKODE's Hermite interpolant is of lower order
// than Fehlberg 8, and at tight tolerances its error, ~1e-8 here, would hide theirs).
#include <arkode/arkode_erkstep.h>

#include "method_family.hpp"

namespace flexsim {

ARKODE_ERKTableID explicit_table(Method method) {
  switch (method) {
    case Method::DormandPrince:
      return ARKODE_DORMAND_PRINCE_7_4_5;
    case Method::Fehlberg8:
    case Method::ExponentialAdams:   // its starting steps
      return ARKODE_FEHLBERG_13_7_8;
    case Method::Ark548:
      return ARKODE_ARK548L2SAb_ERK_8_4_5;
    case Method::CashKarp5:
      return ARKODE_CASH_KARP_6_4_5;
    default:
      return ARKODE_ERK_NONE;
  }
}

bool explicit_table_method(Method method) {
  return method != Method::ExponentialAdams && explicit_table(method) != ARKODE_ERK_NONE;
}

namespace {

class ArkodeFamily : public MethodFamily {
 public:
  ArkodeFamily(Plant& plant, const IntegratorOptions& opt) : MethodFamily(plant, opt), atol_(new_atol()) {
    mem_ = ERKStepCreate(rhs_cb, 0.0, y, ctx);
    check(mem_ != nullptr, "ERKStepCreate");
    check(ERKStepSetUserData(mem_, &cb) == 0, "ERKStepSetUserData");
    ERKStepSetErrHandlerFn(mem_, err_cb, &cb);
    check(ERKStepSVtolerances(mem_, opt.rtol, atol_) == 0, "ERKStepSVtolerances");
    check(ERKStepSetTableNum(mem_, explicit_table(opt.method)) == 0, "ERKStepSetTableNum");
    ERKStepSetMaxNumSteps(mem_, opt.max_steps);
    if (opt.max_step > 0) ERKStepSetMaxStep(mem_, opt.max_step);
  }
  ~ArkodeFamily() override {
    ERKStepFree(&mem_);
    N_VDestroy(atol_);
  }

  bool step(double tout) override {
    ERKStepSetStopTime(mem_, tout);
    return ERKStepEvolve(mem_, tout, y, &tn, ARK_ONE_STEP) >= 0;
  }

 protected:
  bool dense_output(double t, N_Vector out) const override { return ERKStepGetDky(mem_, t, 0, out) == 0; }

  void restart() override { check(ERKStepReInit(mem_, rhs_cb, tn, y) == 0, "ReInit"); }

  IntegratorStats stretch_stats() const override {
    IntegratorStats s;
    long v = 0;
    ERKStepGetNumSteps(mem_, &v);
    s.steps = v;
    ERKStepGetNumRhsEvals(mem_, &v);
    s.rhs_evals = v;
    ERKStepGetNumErrTestFails(mem_, &v);
    s.err_test_fails = v;
    ERKStepGetLastStep(mem_, &s.last_step);
    return s;
  }

  int worst_component() const override {
    N_Vector ele = N_VClone(y), ewt = N_VClone(y);
    int worst = -1;
    if (ERKStepGetEstLocalErrors(mem_, ele) == 0 && ERKStepGetErrWeights(mem_, ewt) == 0) {
      worst = weighted_worst(ele, ewt);
    }
    N_VDestroy(ele);
    N_VDestroy(ewt);
    return worst;
  }

 private:
  N_Vector atol_;
  void* mem_ = nullptr;
};

}   // namespace

std::unique_ptr<MethodFamily> make_arkode_family(Plant& plant, const IntegratorOptions& opt) {
  return std::make_unique<ArkodeFamily>(plant, opt);
}

}   // namespace flexsim

// The fixed-step families (method_family.hpp), which share the step sequence and the explicit
// tables' step: the explicit tables at IntegratorOptions::fixed_step, no error control (the
// work-precision reference), and exp-adams at max_step (exponential_adams.hpp), started by rk8.
#include <cstdio>   // before arkode_butcher.h, which uses FILE without it

#include <arkode/arkode_butcher_erk.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "flexsim/exponential_adams.hpp"
#include "method_family.hpp"

namespace flexsim {

namespace {

/// The steps of each output interval [t0, tout]: m equal steps of at most h_max, t_i = t0 + i
/// (tout - t0) / m with no sum of steps (ARKODE's own fixed step, once cut short at a stop time,
/// kept the shortened step, and its step sequence drifted: an h/2 reference of case 1 was 1e-9
/// off an h one after 130 s, 2e-11 without it).
class StepSequence {
 public:
  explicit StepSequence(double h_max) : h_max_(h_max) {}
  /// The next step from tn towards tout: its start *t and size *H.
  void next(double tn, double tout, double* t, double* H) {
    if (tout != tout_) {
      tout_ = tout;
      t0_ = tn;
      m_ = std::max(1.0, std::ceil((tout - tn) / h_max_ * (1 - 1e-12)));
      i_ = 0;
    }
    *H = (tout - t0_) / m_;
    *t = t0_ + i_ * *H;
  }
  /// After the step of size H: the time at its end.
  double end(double H) {
    ++i_;
    return i_ == m_ ? tout_ : t0_ + i_ * H;
  }
  void restart() { tout_ = NAN; }

 private:
  double h_max_, tout_ = NAN, t0_ = 0;
  double m_ = 1;   // steps in [t0, tout]
  long i_ = 0;   // steps taken of them
};

/// One step of an explicit Butcher table on the vectors of y (their operations: serial_ops.hpp).
class TableStep {
 public:
  TableStep(ARKODE_ERKTableID id, N_Vector like) : table_(ARKodeButcherTable_LoadERK(id)) {
    if (!table_) throw std::runtime_error("SUNDIALS setup failed: ARKodeButcherTable_LoadERK");
    for (int j = 0; j < table_->stages; ++j) k_.push_back(N_VClone(like));
    ytmp_ = N_VClone(like);
  }
  ~TableStep() {
    for (N_Vector k : k_) N_VDestroy(k);
    N_VDestroy(ytmp_);
    ARKodeButcherTable_Free(table_);
  }
  TableStep(const TableStep&) = delete;
  TableStep& operator=(const TableStep&) = delete;

  /// y(t) -> y(t + H), counting the right-hand sides; false if one fails.
  bool operator()(double t, double H, N_Vector y, Callback& cb, long* rhs_evals) {
    const int S = table_->stages;
    for (int j = 0; j < S; ++j) {
      // k_j = f(t + c_j H, y + H sum_l A_jl k_l)
      N_VScale(1.0, y, ytmp_);
      for (int l = 0; l < j; ++l) {
        if (table_->A[j][l] != 0) N_VLinearSum(1.0, ytmp_, H * table_->A[j][l], k_[l], ytmp_);
      }
      ++*rhs_evals;
      if (rhs_cb(t + table_->c[j] * H, ytmp_, k_[j], &cb) != 0) return false;
    }
    for (int j = 0; j < S; ++j) {
      if (table_->b[j] != 0) N_VLinearSum(1.0, y, H * table_->b[j], k_[j], y);   // y += H sum_j b_j k_j
    }
    return true;
  }

 private:
  ARKodeButcherTable table_;
  std::vector<N_Vector> k_;
  N_Vector ytmp_;
};

/// What the fixed-step families share: the step sequence, the counts, no interpolant.
class FixedSteps : public MethodFamily {
 public:
  FixedSteps(Plant& plant, const IntegratorOptions& opt, double h)
      : MethodFamily(plant, opt), sequence_(h), table_(explicit_table(opt.method), y) {}

 protected:
  bool dense_output(double, N_Vector) const override {
    throw std::logic_error("a fixed-step run stops only at output times (t = tout)");
  }
  void restart() override {
    sequence_.restart();
    steps_ = rhs_evals_ = 0;
  }
  IntegratorStats stretch_stats() const override {
    IntegratorStats s;
    s.steps = steps_;
    s.rhs_evals = rhs_evals_;
    s.last_step = last_step_;
    return s;
  }
  int worst_component() const override { return -1; }   // no error estimate
  /// After a step of size H towards tout: its count and tn.
  void end_step(double H) {
    ++steps_;
    last_step_ = H;
    tn = sequence_.end(H);
  }

  StepSequence sequence_;
  TableStep table_;
  long steps_ = 0, rhs_evals_ = 0;
  double last_step_ = 0;   // kept over a restart, as SUNDIALS' last step is
};

class FixedStepFamily : public FixedSteps {
 public:
  FixedStepFamily(Plant& plant, const IntegratorOptions& opt) : FixedSteps(plant, opt, opt.fixed_step) {}

  bool step(double tout) override {
    double t, H;
    sequence_.next(tn, tout, &t, &H);
    if (!table_(t, H, y, cb, &rhs_evals_)) return false;
    end_step(H);
    return true;
  }
};

/// exp-adams at a fixed step of at most max_step.  At the start, and wherever the step changes
/// (a shorter last output interval) or the plant's inputs do (reinit()): J = df/dy at (t, y) by
/// central differences, then the first k - 1 steps by the rk8 table in 4 substeps each (at
/// omega h = 0.3, rk8's error on an oscillation is 3e-17 of its amplitude a substep: its
/// stability polynomial), one right-hand side a step after that.  Its rhs_evals count the
/// Jacobian's columns and the starting steps.  Its error test: local_error_test() after every
/// step from the (k + 1)-th value of a start on; a step too large for it ends the run there, or
/// as a right-hand side that is not finite or cannot be evaluated (IntegratorError).
class ExpAdamsFamily : public FixedSteps {
 public:
  ExpAdamsFamily(Plant& plant, const IntegratorOptions& opt) : FixedSteps(plant, opt, opt.max_step), f_(N_VClone(y)) {
    const std::vector<double> scale = plant.state_scale();
    for (int i = 0; i < plant.size(); ++i) error_scale_.push_back(opt.atol_factor * scale[i]);
  }
  ~ExpAdamsFamily() override { N_VDestroy(f_); }

  bool step(double tout) override {
    double t, H;
    sequence_.next(tn, tout, &t, &H);
    if (!ea_ || std::fabs(H - ea_->h()) > 1e-12 * H) {
      if (!start(t, H)) return false;
    }
    double* yp = N_VGetArrayPointer(y);
    if (ea_->ready()) {
      ea_->advance(yp);
    } else {
      for (int sub = 0; sub < 4; ++sub) {
        if (!table_(t + sub * H / 4, H / 4, y, cb, &rhs_evals_)) return false;
      }
    }
    ++rhs_evals_;
    if (rhs_cb(t + H, y, f_, &cb) != 0) return false;
    ea_->push(yp, N_VGetArrayPointer(f_));
    if (ea_->has_local_error() && !local_error_test(t + H)) return false;
    end_step(H);
    return true;
  }

 protected:
  void restart() override {
    FixedSteps::restart();
    worst_ = worst_t_ = 0;
    worst_in_ = last_in_ = -1;
    ea_.reset();
  }
  IntegratorStats stretch_stats() const override {
    IntegratorStats s = FixedSteps::stretch_stats();
    s.local_error = worst_;
    s.local_error_t = worst_t_;
    s.local_error_in = worst_in_;
    return s;
  }
  int worst_component() const override { return ea_ ? last_in_ : -1; }   // its own estimate of its last step

 private:
  bool start(double t, double H);
  bool local_error_test(double t);

  N_Vector f_;   // f at the newest point
  std::unique_ptr<ExponentialAdams> ea_;   // the method at the current step
  std::vector<double> error_scale_;   // atol_factor scale_i
  // local_error_test(): the largest estimate since the last restart, its time and component,
  // and the component of the last step's (-1: none)
  double worst_ = 0, worst_t_ = 0;
  int worst_in_ = -1, last_in_ = -1;
};

/// The method at step H from (t, y): its Jacobian there and the first point of its history.
bool ExpAdamsFamily::start(double t, double H) {
  const int n = plant.size();
  const std::vector<double> scale = plant.state_scale();
  Eigen::MatrixXd J(n, n);
  N_Vector yp = N_VClone(y), fp = N_VClone(y), fm = N_VClone(y);
  bool ok = true;
  for (int j = 0; j < n && ok; ++j) {
    // central difference: O(d^2) truncation, round-off eps |f| / d
    const double d = 1e-5 * std::max(std::fabs(NV_Ith_S(y, j)), scale[j]);
    N_VScale(1.0, y, yp);
    NV_Ith_S(yp, j) += d;
    ok = rhs_cb(t, yp, fp, &cb) == 0;
    NV_Ith_S(yp, j) -= 2 * d;
    ok = ok && rhs_cb(t, yp, fm, &cb) == 0;
    rhs_evals_ += 2;
    for (int i = 0; i < n && ok; ++i) J(i, j) = (NV_Ith_S(fp, i) - NV_Ith_S(fm, i)) / (2 * d);
  }
  ok = ok && rhs_cb(t, y, fp, &cb) == 0;
  ++rhs_evals_;
  if (ok) {
    ea_ = std::make_unique<ExponentialAdams>(J, H, kExpAdamsOrder);
    ea_->push(N_VGetArrayPointer(y), N_VGetArrayPointer(fp));
  }
  N_VDestroy(yp);
  N_VDestroy(fp);
  N_VDestroy(fm);
  return ok;
}

/// The error test of the step to t: the local error estimate le (exponential_adams.hpp)
/// relative to the state's size, r = max_i |le_i| / (|y_i| + atol_factor scale_i), is recorded
/// (the largest in stats()); r > max_local_error fails the step, and since the step is fixed,
/// the run (false, with the reason).
bool ExpAdamsFamily::local_error_test(double t) {
  // the largest |le_i| / s_i, s_i = |y_i| + atol_factor scale_i, as a / b: no division a
  // component (a NaN, which rhs_cb's check of f leaves to an overflow, takes over and fails)
  const Eigen::VectorXd& le = ea_->local_error();
  double a = std::fabs(le[0]), b = std::fabs(NV_Ith_S(y, 0)) + error_scale_[0];
  last_in_ = 0;
  for (int i = 1; i < plant.size(); ++i) {
    const double e = std::fabs(le[i]), s = std::fabs(NV_Ith_S(y, i)) + error_scale_[i];
    if (!(e * b <= a * s)) a = e, b = s, last_in_ = i;
  }
  const double r = a / b;
  if (worst_in_ < 0 || r > worst_ || std::isnan(r)) {
    worst_ = r;
    worst_t_ = t;
    worst_in_ = last_in_;
  }
  if (r <= opt.max_local_error) return true;
  std::ostringstream os;
  os << "exp-adams: the local error estimate of the step to t = " << t << " s is " << r << " of the size of "
     << plant.state_name(last_in_) << " (|y| + atol_factor scale), over max_local_error " << opt.max_local_error
     << ": the step is too large here, for accuracy or stability (docs/numerics.md); a smaller max_step";
  cb.error = os.str();
  return false;
}

}   // namespace

std::unique_ptr<MethodFamily> make_fixed_step_family(Plant& plant, const IntegratorOptions& opt) {
  return std::make_unique<FixedStepFamily>(plant, opt);
}

std::unique_ptr<MethodFamily> make_exp_adams_family(Plant& plant, const IntegratorOptions& opt) {
  // its step: the fewest equal steps of at most max_step in each output interval
  if (!(opt.max_step > 0)) throw std::invalid_argument("exp-adams takes fixed steps: give max_step > 0 (s), its step");
  if (plant.size() > kExpAdamsMaxStates) {
    throw std::invalid_argument(
        "integrator exp-adams forms n x n matrix functions of its Jacobian at the start, O(n^3): " +
        std::to_string(plant.size()) + " states, over its limit of " + std::to_string(kExpAdamsMaxStates) +
        " (use adams-fp or bdf-spgmr)");
  }
  if (!valid_max_local_error(opt.max_local_error))
    throw std::invalid_argument("exp-adams: max_local_error must be > 0");
  return std::make_unique<ExpAdamsFamily>(plant, opt);
}

}   // namespace flexsim

#include "flexsim/simulation.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "flexsim/forward_dynamics.hpp"
#include "flexsim/kinematics.hpp"

namespace flexsim {

// ---- Plant ------------------------------------------------------------------------------------

Plant::Plant(const Model& m, StateForm form)
    : m_(m), form_(form), ws_(m), q_(m.n), qd_(m.n), qdd_(m.n), Q_(m.n), qdd_spec_(m.specified.size()),
      lambda_(m.specified.size()) {
  for (int c : m.integrated) {
    const Coordinate& co = m.coords[c];
    double r0 = 0, rate = 0;
    if (form == StateForm::Absolute) {
      // no reference: the state holds r ~ 6.8e6 m itself
    } else if (co.kind == CoordKind::R) {
      r0 = m.r0;
    } else if (co.kind == CoordKind::Theta || co.kind == CoordKind::PlatformPsi) {
      r0 = co.initial;   // theta(0) and psi_1(0): the reference turns at the mean motion
      rate = m.n0;
    }
    ref0_.push_back(r0);
    ref_rate_.push_back(rate);
  }
}

std::vector<double> Plant::initial_state() const {
  std::vector<double> q(m_.n), qd(m_.n);
  for (int i = 0; i < m_.n; ++i) {
    q[i] = m_.coords[i].initial;
    qd[i] = m_.coords[i].rate;
  }
  // Flexible joints: psi_k = eta_k + beta_k(0), in chain order (eta_k depends on psi_{k-1}).
  Workspace ws(m_);
  for (const Body& b : m_.bodies) {
    if (b.unit < 0 || b.psi_local != 3) continue;
    kinematics(m_, ws, q.data(), qd.data());
    const BodyWork& w = ws.bodies[&b - m_.bodies.data()];
    const UnitDesc& u = m_.desc.units[b.unit];
    q[b.offset + 3] = w.qt[2] + u.beta0;
    qd[b.offset + 3] = w.qtd[2] + u.beta_rate0;
  }
  const int ni = n_integrated();
  std::vector<double> y(size(), 0.0);
  for (int k = 0; k < ni; ++k) {
    const int c = m_.integrated[k];
    y[k] = q[c] - ref0_[k];
    y[ni + k] = qd[c] - ref_rate_[k];
  }
  return y;
}

void Plant::full_state(double t, const double* y, double* q, double* qd, double* qdd_spec) const {
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    const int c = m_.integrated[k];
    q[c] = ref0_[k] + ref_rate_[k] * t + y[k];
    qd[c] = ref_rate_[k] + y[ni + k];
  }
  for (std::size_t r = 0; r < m_.specified.size(); ++r) {
    const int c = m_.specified[r];
    m_.coords[c].profile.eval(t, &q[c], &qd[c], qdd_spec ? &qdd_spec[r] : nullptr);
  }
}

void Plant::generalized_forces(double t) {
  std::fill(Q_.begin(), Q_.end(), 0.0);
  for (int c : m_.integrated) {
    if (m_.coords[c].mode == CoordMode::Actuated) Q_[c] = m_.coords[c].force;
  }
  if (extra_forces) extra_forces(t, q_.data(), qd_.data(), Q_.data());
}

double Plant::power() const {
  double p = 0;
  for (int i = 0; i < m_.n; ++i) p += Q_[i] * qd_[i];
  for (std::size_t r = 0; r < m_.specified.size(); ++r) p += lambda_[r] * qd_[m_.specified[r]];
  for (std::size_t i = 0; i < m_.bodies.size(); ++i) {
    const Body& b = m_.bodies[i];
    const BodyWork& w = ws_.bodies[i];
    if (b.joint_damping != 0) {
      const double beta_t = w.qtd[3] - w.qtd[2];
      p -= b.joint_damping * beta_t * beta_t;
    }
    const int d0 = b.psi_local + 1;
    for (std::size_t j = 0; j < b.modal_damping.size(); ++j) p -= b.modal_damping[j] * w.qtd[d0 + j] * w.qtd[d0 + j];
  }
  return p;
}

void Plant::rhs(double t, const double* y, double* ydot) {
  full_state(t, y, q_.data(), qd_.data(), qdd_spec_.data());
  for (const Body& b : m_.bodies) {
    if (!b.kernel->telescopic) continue;
    const double l = q_[b.offset + b.n - 1];
    const double lo = std::max(b.params.slewing.L, b.params.deployable.L);
    const double hi = b.params.slewing.L + b.params.deployable.L;
    if (!(l >= lo - 1e-9 && l <= hi + 1e-9)) {
      std::ostringstream os;
      os << "length_" << b.unit + 1 << " = " << l << " m left its range [" << lo << ", " << hi << "]";
      throw std::domain_error(os.str());
    }
  }
  generalized_forces(t);
  forward_dynamics(m_, ws_, q_.data(), qd_.data(), Q_.data(), qdd_spec_.data(), qdd_.data(), lambda_.data());
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    ydot[k] = y[ni + k];
    ydot[ni + k] = qdd_[m_.integrated[k]];
  }
  ydot[2 * ni] = power();
}

EnergyTerms Plant::energy(double t, const double* y) {
  full_state(t, y, q_.data(), qd_.data());
  OrbitDeviation dev;
  const int ni = n_integrated();
  for (int k = 0; k < ni; ++k) {
    const CoordKind kind = m_.coords[m_.integrated[k]].kind;
    // y holds the deviations themselves (Encke), or r and theta' (absolute form)
    const bool encke = form_ == StateForm::Encke;
    if (kind == CoordKind::R) {
      dev.dr = encke ? y[k] : y[k] - m_.r0;
      dev.dr_t = y[ni + k];
    } else if (kind == CoordKind::Theta) {
      dev.dtheta_t = encke ? y[ni + k] : y[ni + k] - m_.n0;
    }
  }
  return flexsim::energy(m_, ws_, q_.data(), qd_.data(), m_.env == EnvType::Orbit ? &dev : nullptr);
}

std::vector<double> Plant::state_scale() const {
  // Nominal sizes: what a small but significant deviation of each coordinate is.
  const int ni = n_integrated();
  std::vector<double> s(size());
  for (int k = 0; k < ni; ++k) {
    const Coordinate& c = m_.coords[m_.integrated[k]];
    double pos = 1e-2, rate = 1e-2;   // angles (rad), lengths and base (m)
    switch (c.kind) {
      case CoordKind::R: pos = 1.0; rate = 1e-3; break;                 // orbit radius deviation (m)
      case CoordKind::Theta: pos = 1.0 / m_.r0; rate = 1e-3 / m_.r0; break;   // along-track ~ 1 m
      case CoordKind::Delta: case CoordKind::Eps: pos = 1e-3; rate = 1e-3; break;   // modal (m)
      default: break;
    }
    s[k] = pos;
    s[ni + k] = rate;
  }
  s[2 * ni] = 1.0;   // work (J)
  return s;
}

std::string Plant::state_name(int i) const {
  const int ni = n_integrated();
  if (i == 2 * ni) return "W (work)";
  const std::string& name = m_.coords[m_.integrated[i % ni]].name;
  return i < ni ? name : name + "_rate";
}

// ---- integrators ------------------------------------------------------------------------------

namespace {
const std::pair<const char*, Method> kMethods[] = {{"bdf", Method::BdfDense},
                                                   {"bdf-spgmr", Method::BdfSpgmr},
                                                   {"adams", Method::Adams},
                                                   {"dopri5", Method::DormandPrince},
                                                   {"rk8", Method::Fehlberg8},
                                                   {"ark548", Method::Ark548},
                                                   {"cashkarp5", Method::CashKarp5}};
}  // namespace

bool method_from_name(const std::string& name, Method* out) {
  for (const auto& [n, m] : kMethods) {
    if (name == n) {
      *out = m;
      return true;
    }
  }
  return false;
}

const char* method_name(Method m) {
  for (const auto& [n, mm] : kMethods) {
    if (mm == m) return n;
  }
  return "?";
}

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
  } catch (const std::domain_error& e) {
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

class Sundials {
 public:
  Sundials(Plant& plant, const IntegratorOptions& opt) : plant_(plant), opt_(opt), cb_{&plant, {}} {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    const int n = plant.size();
    y_ = N_VNew_Serial(n, ctx_);
    atol_ = N_VNew_Serial(n, ctx_);
    const std::vector<double> y0 = plant.initial_state(), scale = plant.state_scale();
    for (int i = 0; i < n; ++i) {
      NV_Ith_S(y_, i) = y0[i];
      NV_Ith_S(atol_, i) = opt.rtol * opt.atol_factor * scale[i];
    }
    erk_ = opt.method == Method::DormandPrince || opt.method == Method::Fehlberg8 || opt.method == Method::Ark548 ||
           opt.method == Method::CashKarp5;
    if (erk_) {
      mem_ = ERKStepCreate(rhs_cb, 0.0, y_, ctx_);
      check(mem_ != nullptr, "ERKStepCreate");
      check(ERKStepSetUserData(mem_, &cb_) == 0, "ERKStepSetUserData");
      ERKStepSetErrHandlerFn(mem_, err_cb, &cb_);
      check(ERKStepSVtolerances(mem_, opt.rtol, atol_) == 0, "ERKStepSVtolerances");
      ARKODE_ERKTableID table = ARKODE_DORMAND_PRINCE_7_4_5;
      if (opt.method == Method::Fehlberg8) table = ARKODE_FEHLBERG_13_7_8;
      if (opt.method == Method::Ark548) table = ARKODE_ARK548L2SAb_ERK_8_4_5;
      if (opt.method == Method::CashKarp5) table = ARKODE_CASH_KARP_6_4_5;
      check(ERKStepSetTableNum(mem_, table) == 0, "ERKStepSetTableNum");
      ERKStepSetMaxNumSteps(mem_, opt.max_steps);
      if (opt.max_step > 0) ERKStepSetMaxStep(mem_, opt.max_step);
    } else {
      mem_ = CVodeCreate(opt.method == Method::Adams ? CV_ADAMS : CV_BDF, ctx_);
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
        check(CVodeSetLinearSolver(mem_, ls_, A_) == 0, "CVodeSetLinearSolver");
      }
    }
  }
  ~Sundials() {
    if (erk_) {
      ERKStepFree(&mem_);
    } else {
      CVodeFree(&mem_);
    }
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    N_VDestroy(atol_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  Sundials(const Sundials&) = delete;
  Sundials& operator=(const Sundials&) = delete;

  const double* y() const { return N_VGetArrayPointer(y_); }

  /// Advances to tout; returns false on failure.  The explicit methods step exactly onto
  /// tout: ARKODE's Hermite interpolant is of lower order than Fehlberg 8, and at
  /// tight tolerances its error (~1e-8 here) would hide theirs.  CVODE interpolates with its
  /// own order.
  bool advance(double tout, double* t) {
    cb_.error.clear();
    int flag;
    if (erk_) {
      ERKStepSetStopTime(mem_, tout);
      flag = ERKStepEvolve(mem_, tout, y_, t, ARK_NORMAL);
    } else {
      flag = CVode(mem_, tout, y_, t, CV_NORMAL);
    }
    return flag >= 0;
  }

  IntegratorStats stats() const {
    IntegratorStats s;
    long v = 0;
    if (erk_) {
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
  std::string diagnose(double t) const {
    std::ostringstream os;
    const IntegratorStats s = stats();
    os << "integrator failed at t = " << t << " s (last step " << s.last_step << " s";
    N_Vector ele = N_VClone(y_), ewt = N_VClone(y_);
    const int a = erk_ ? ERKStepGetEstLocalErrors(mem_, ele) : CVodeGetEstLocalErrors(mem_, ele);
    const int b = erk_ ? ERKStepGetErrWeights(mem_, ewt) : CVodeGetErrWeights(mem_, ewt);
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
    }
    N_VDestroy(ele);
    N_VDestroy(ewt);
    os << ")";
    if (!cb_.error.empty()) os << ": " << cb_.error;
    return os.str();
  }

 private:
  static void check(bool ok, const char* what) {
    if (!ok) throw std::runtime_error(std::string("SUNDIALS setup failed: ") + what);
  }
  Plant& plant_;
  IntegratorOptions opt_;
  Callback cb_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, atol_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* mem_ = nullptr;
  bool erk_ = false;
};

}  // namespace

IntegratorStats integrate(Plant& plant, double t_end, double output_dt, const IntegratorOptions& opt,
                          const std::function<void(double, const double*)>& output) {
  Sundials s(plant, opt);
  output(0.0, s.y());
  double t = 0;
  for (long k = 1; t < t_end; ++k) {
    const double tout = std::min(t_end, k * output_dt);
    if (!s.advance(tout, &t)) throw IntegratorError(s.diagnose(t), t, s.stats());
    output(t, s.y());
  }
  return s.stats();
}

}  // namespace flexsim

#include "flexsim/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "method_family.hpp"
#include "serial_ops.hpp"

namespace flexsim {

// ---- names and settings -----------------------------------------------------------------------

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

std::vector<std::string> user_facing_methods() {
  std::vector<std::string> names;
  for (const MethodName& m : kMethodNames) {
    if (m.user_facing) names.push_back(m.name);
  }
  return names;
}

std::string user_facing_method_names(const char* separator) {
  std::string s;
  for (const std::string& name : user_facing_methods()) s += (s.empty() ? "" : separator) + name;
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

// ---- the families' common part ----------------------------------------------------------------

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

MethodFamily::MethodFamily(Plant& plant, const IntegratorOptions& opt) : plant(plant), opt(opt), cb{&plant, {}} {
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  const int n = plant.size();
  y = N_VNew_Serial(n, ctx);
  yout = N_VNew_Serial(n, ctx);
  if (!opt.library_vector_ops) use_compiled_serial_ops(y);   // the methods' own vectors are clones of y
  const std::vector<double> y0 = plant.initial_state();
  for (int i = 0; i < n; ++i) NV_Ith_S(y, i) = y0[i];
  N_VScale(1.0, y, yout);
}

MethodFamily::~MethodFamily() {
  N_VDestroy(yout);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}

void MethodFamily::check(bool ok, const char* what) {
  if (!ok) throw std::runtime_error(std::string("SUNDIALS setup failed: ") + what);
}

N_Vector MethodFamily::new_atol() const {
  N_Vector atol = N_VNew_Serial(plant.size(), ctx);
  const std::vector<double> scale = plant.state_scale();
  for (int i = 0; i < plant.size(); ++i) NV_Ith_S(atol, i) = opt.rtol * opt.atol_factor * scale[i];
  return atol;
}

void MethodFamily::interpolate(double t) {
  if (t == tn) {
    N_VScale(1.0, y, yout);
    return;
  }
  if (!dense_output(t, yout)) throw std::runtime_error("SUNDIALS interpolation failed at t = " + std::to_string(t));
}

void MethodFamily::reinit(double t, const double* y0) {
  base_ += stretch_stats();
  for (int i = 0; i < plant.size(); ++i) NV_Ith_S(y, i) = y0[i];
  tn = t;
  restart();
  N_VScale(1.0, y, yout);
}

IntegratorStats MethodFamily::stats() const {
  IntegratorStats s = stretch_stats();
  s += base_;
  return s;
}

std::string MethodFamily::diagnose(double t) const {
  std::ostringstream os;
  os << "integrator failed at t = " << t << " s (last step " << stats().last_step << " s";
  const int worst = worst_component();
  if (worst >= 0) os << ", largest weighted local error in " << plant.state_name(worst);
  os << ")";
  if (!cb.error.empty()) os << ": " << cb.error;
  return os.str();
}

int weighted_worst(N_Vector ele, N_Vector ewt) {
  int worst = 0;
  double wmax = -1;
  for (sunindextype i = 0; i < N_VGetLength(ele); ++i) {
    const double e = std::fabs(NV_Ith_S(ele, i) * NV_Ith_S(ewt, i));
    if (e > wmax) {
      wmax = e;
      worst = static_cast<int>(i);
    }
  }
  return worst;
}

std::unique_ptr<MethodFamily> make_method_family(Plant& plant, const IntegratorOptions& opt) {
  switch (opt.method) {
    case Method::Auto:
      throw std::logic_error("integrator auto: resolve_method() first (stiffness.hpp)");
    case Method::ExponentialAdams:
      return make_exp_adams_family(plant, opt);
    default:
      break;
  }
  if (opt.fixed_step > 0) {
    if (!explicit_table_method(opt.method)) {
      throw std::invalid_argument(std::string("a fixed step needs an explicit method, not ") + method_name(opt.method));
    }
    return make_fixed_step_family(plant, opt);
  }
  return explicit_table_method(opt.method) ? make_arkode_family(plant, opt) : make_cvode_family(plant, opt);
}

// ---- the driver -------------------------------------------------------------------------------

Integrator::Integrator(Plant& plant, const IntegratorOptions& opt) : f_(make_method_family(plant, opt)) {}

Integrator::~Integrator() = default;

const double* Integrator::y() const { return N_VGetArrayPointer(f_->yout); }

IntegratorStats Integrator::stats() const { return f_->stats(); }

bool Integrator::advance_to(double t, double tout, const std::function<bool()>& stop) {
  MethodFamily& f = *f_;
  f.cb.error.clear();
  for (long n = 0; f.tn < t; ++n) {
    if (stop && stop()) {
      t_ = f.tn;
      N_VScale(1.0, f.y, f.yout);
      return false;
    }
    if (n >= f.opt.max_steps) {
      // keep what made the steps shrink (a right-hand side that kept failing, say)
      const std::string why = f.cb.error.empty() ? "" : " (after: " + f.cb.error + ")";
      f.cb.error = std::to_string(f.opt.max_steps) + " steps taken before reaching t = " + std::to_string(tout) + why;
      throw IntegratorError(f.diagnose(f.tn), f.tn, stats());
    }
    if (!f.step(tout)) throw IntegratorError(f.diagnose(f.tn), f.tn, stats());
  }
  f.interpolate(t);
  t_ = t;
  return true;
}

void Integrator::reinit(double t, const double* y) {
  f_->reinit(t, y);
  t_ = t;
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

}   // namespace flexsim

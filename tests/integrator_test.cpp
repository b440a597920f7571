// The integrator driver (runtime/integration/integrator.cpp): a right-hand side that is not finite is a
// recoverable failure (the step is retried smaller), and one that stays non-finite ends the run
// with a diagnostic naming the state component and the time, under CVODE and ARKODE alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "flexsim/exponential_adams.hpp"
#include "flexsim/integrator.hpp"
#include "flexsim/plant.hpp"

namespace flexsim {
namespace {

// A ground cantilever, released from a 5 cm tip deflection (the paper's link, 8.98 rad/s).
Model cantilever() {
  SystemDesc d;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  UnitDesc u;
  u.slewing = {200, 7.5, 5.5e5, 0};
  u.modes = 1;
  u.deflection = {0.05};
  u.alpha.mode = CoordMode::Locked;
  d.units.push_back(u);
  return Model::build(d);
}

struct Outcome {
  std::vector<double> y_end;
  IntegratorStats stats;
};

// nan_from: every evaluation at t >= nan_from is NaN; nan_once: only the first one
Outcome run(const Model& m, Method method, double nan_from, bool nan_once, long max_steps = 1000000) {
  Plant plant(m);
  bool spent = false;
  plant.extra_forces = [&](double t, const double*, const double*, double* Q) {
    if (t >= nan_from && !(nan_once && spent)) {
      Q[m.integrated[0]] = NAN;
      spent = true;
    }
  };
  IntegratorOptions opt;
  opt.method = method;
  opt.rtol = 1e-10;
  opt.max_steps = max_steps;
  Outcome out;
  out.stats = integrate(plant, 2.0, 0.5, opt, [&](double, const double* y) { out.y_end.assign(y, y + plant.size()); });
  return out;
}

class NonFiniteRhs : public ::testing::TestWithParam<Method> {};

// One NaN evaluation in mid-run.  CVODE retries the step smaller and ends where a clean run
// ends, within the two runs' integration errors (rtol 1e-10 on a 0.05 m deflection: bound
// 1e-8 m, 1e-7 m/s).  ARKODE's ERKStep (SUNDIALS 6.4.1) does not retry a recoverable failure
// ("no recovery is possible"): the run stops there with the diagnostic, never with NaN outputs.
TEST_P(NonFiniteRhs, OneNaNEvaluationIsRetriedByCvode) {
  const Model m = cantilever();
  const Outcome clean = run(m, GetParam(), 1e9, false);
  if (GetParam() == Method::DormandPrince) {
    try {
      run(m, GetParam(), 1.1, true);
      ADD_FAILURE() << "ERKStep recovered: this test's note (and docs/numerics.md) are out of date";
    } catch (const IntegratorError& e) {
      EXPECT_NE(std::string(e.what()).find("right-hand side is not finite in"), std::string::npos) << e.what();
    }
    return;
  }
  const Outcome hit = run(m, GetParam(), 1.1, true);
  ASSERT_EQ(hit.y_end.size(), clean.y_end.size());
  EXPECT_NEAR(hit.y_end[0], clean.y_end[0], 1e-8);   // delta_1
  EXPECT_NEAR(hit.y_end[1], clean.y_end[1], 1e-7);   // its rate
  EXPECT_NE(hit.stats.rhs_evals, clean.stats.rhs_evals);   // the retry happened
}

// A NaN that stays: the run ends with the component and the time.  CVODE shrinks its step
// towards t = 1.1 without end (a million steps, 5 s, with the default max_steps), so the
// step limit is lowered here.
TEST_P(NonFiniteRhs, PersistentNaNEndsTheRunWithTheComponentAndTime) {
  const Model m = cantilever();
  try {
    run(m, GetParam(), 1.1, false, 5000);   // CVODE creeps up to t = 1.1 in ever smaller steps
    ADD_FAILURE() << "no error for a NaN right-hand side";
  } catch (const IntegratorError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("right-hand side is not finite in"), std::string::npos) << what;
    EXPECT_GE(e.t, 1.0);   // the last output reached
    EXPECT_LE(e.t, 1.11);
    std::printf("%s: stopped at t = %.6g after %ld right-hand sides, %ld steps\n", method_name(GetParam()), e.t,
                e.stats.rhs_evals, e.stats.steps);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, NonFiniteRhs,
                         ::testing::Values(Method::BdfDense, Method::AdamsFixedPoint, Method::DormandPrince),
                         [](const ::testing::TestParamInfo<Method>& i) {
                           std::string name = method_name(i.param);
                           std::replace(name.begin(), name.end(), '-', '_');   // a test name allows no '-'
                           return name;
                         });

// Every method a scene may name, on the cantilever released from 5 cm: a linear oscillator whose
// exact motion is delta(t) = 0.05 cos(omega t), omega the clamped-free closed form (MODEL.md §8;
// the one-mode shape is the exact mode, so the model's frequency is exact).  At rtol 1e-10 the
// global errors after 2 s (three periods) are of the order 1e-10 m; bound 1e-8 m (0.05 m x 2e-7,
// which a method of order 1 less would miss).  adams-fp takes no Jacobian and no linear step:
// its corrector is the fixed-point iteration, nothing else.
TEST(EveryMethod, FollowsTheCantileverClosedForm) {
  const Model m = cantilever();
  const double lam = 1.87510406871196116645;
  const double omega = lam * lam * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4)));
  for (const MethodName& mn : kMethodNames) {
    if (!mn.user_facing || mn.method == Method::Auto) continue;
    Plant plant(m);
    IntegratorOptions opt;
    opt.method = mn.method;
    opt.rtol = 1e-10;
    if (fixed_step_method(mn.name)) opt.max_step = 0.02;   // omega h = 0.18
    double worst = 0;
    const IntegratorStats st = integrate(plant, 2.0, 0.25, opt, [&](double t, const double* y) {
      worst = std::max(worst, std::fabs(y[0] - 0.05 * std::cos(omega * t)));
    });
    EXPECT_LT(worst, 1e-8) << mn.name;
    if (mn.method == Method::AdamsFixedPoint) {
      EXPECT_EQ(st.jac_evals, 0) << mn.name;
      EXPECT_EQ(st.lin_iters, 0) << mn.name;
    }
    if (mn.method == Method::Adams) EXPECT_GT(st.jac_evals, 0) << mn.name;
    std::printf("%-9s max |delta - closed form| %.2g m, %ld steps, %ld right-hand sides, %ld Jacobians\n", mn.name,
                worst, st.steps, st.rhs_evals, st.jac_evals);
  }
}

// The compiled vector operations (serial_ops.hpp) against SUNDIALS' own, on every method: a
// slewing cantilever (alpha free, two modes, released from 5 cm and 0.2 rad/s: seven states
// that all move) over 2 s at rtol 1e-10 ends on the same state bit for bit, with the same
// steps.  A planted bug (the weighted sum of squares summed from the last element) changes the
// steps of bdf and the states of every method; one in the a = b case of the linear sum (a x + a y
// for a (x + y)) goes unseen: no integrator here calls it.
TEST(EveryMethod, CompiledVectorOperationsGiveTheLibrarysResultsBitForBit) {
  SystemDesc d;
  d.env.type = EnvType::Ground;
  d.env.gravity = GravityModel::None;
  UnitDesc u;
  u.slewing = {200, 7.5, 5.5e5, 0};
  u.modes = 2;
  u.deflection = {0.05, 0.0};
  u.alpha.mode = CoordMode::Free;
  u.alpha.rate = 0.2;
  d.units.push_back(u);
  const Model m = Model::build(d);
  for (const MethodName& mn : kMethodNames) {
    if (mn.method == Method::Auto) continue;
    std::vector<double> ends[2];
    IntegratorStats stats[2];
    for (int library = 0; library < 2; ++library) {
      Plant plant(m);
      IntegratorOptions opt;
      opt.method = mn.method;
      opt.rtol = 1e-10;
      // exp-adams: stable where |df/dy - J| h is below about 1e-3 (docs/numerics.md); the
      // slewing beam's Coriolis terms, 2 alpha' = 0.4 1/s, are not at 0.02 s (a blow-up at 0.38 s),
      // nor quite at 0.002 s (its local error estimate grows from 0.08 to 0.59 in 2 s and stops
      // the run at 0.032 s); at 0.001 s it stays below 1.5e-4
      if (fixed_step_method(mn.name)) opt.max_step = 0.001;
      opt.library_vector_ops = library == 1;
      stats[library] =
          integrate(plant, 2.0, 0.5, opt, [&](double, const double* y) { ends[library].assign(y, y + plant.size()); });
    }
    EXPECT_EQ(stats[0].steps, stats[1].steps) << mn.name;
    ASSERT_EQ(ends[0].size(), ends[1].size());
    for (std::size_t i = 0; i < ends[0].size(); ++i) EXPECT_EQ(ends[0][i], ends[1][i]) << mn.name << " component " << i;
  }
}

// The fixed step (IntegratorOptions::fixed_step, the work-precision reference): every output
// interval in whole equal steps, and the global error on the cantilever's closed form falling as
// h^p, p the table's order.  Measured error ratios on halving h: rk8 272 from 1/20 s to 1/40 s
// (omega h = 0.45, 0.22; finer, round-off takes over), dopri5 30.6 from 1/40 s to 1/80 s; bounds
// 0.7-1.4 times 2^p (one order less halves the ratio).  A planted bug, the fourth stage's weight
// left out of y += H sum b_j k_j, makes dopri5's ratio 1.1 (Fehlberg's b_4 is 0).
TEST(FixedStep, ConvergesAtTheTablesOrderAndLandsOnEveryOutput) {
  const Model m = cantilever();
  const double lam = 1.87510406871196116645;
  const double omega = lam * lam * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4)));
  struct Case {
    Method method;
    int order, per_second;   // the coarser step 1/per_second s
  };
  for (const Case c : {Case{Method::Fehlberg8, 8, 20}, Case{Method::DormandPrince, 5, 40}}) {
    double err[2];
    for (int k = 0; k < 2; ++k) {
      Plant plant(m);
      IntegratorOptions opt;
      opt.method = c.method;
      opt.fixed_step = 1.0 / (c.per_second << k);
      double worst = 0;
      long rows = 0;
      const IntegratorStats st = integrate(plant, 2.0, 0.25, opt, [&](double t, const double* y) {
        EXPECT_EQ(t, 0.25 * rows++);   // on the output time itself, not beside it
        worst = std::max(worst, std::fabs(y[0] - 0.05 * std::cos(omega * t)));
      });
      EXPECT_EQ(st.steps, 2 * (c.per_second << k)) << method_name(c.method);   // 2 s in steps of exactly h
      err[k] = worst;
    }
    const double ratio = err[0] / err[1];
    std::printf("%-7s fixed step 1/%d s: %.3g m, 1/%d s: %.3g m, ratio %.1f (2^%d = %d)\n", method_name(c.method),
                c.per_second, err[0], 2 * c.per_second, err[1], ratio, c.order, 1 << c.order);
    EXPECT_GT(ratio, 0.7 * (1 << c.order)) << method_name(c.method);
    EXPECT_LT(ratio, 1.4 * (1 << c.order)) << method_name(c.method);
  }
  Plant plant(m);
  IntegratorOptions opt;
  opt.method = Method::Adams;
  opt.fixed_step = 0.01;
  EXPECT_THROW(Integrator(plant, opt), std::invalid_argument);   // the CVODE methods choose their own steps
}

// A fixed step has no error control, so its options' tolerances have no effect
// (IntegratorOptions::fixed_step): the work-precision reference gives none.  The same outputs bit
// for bit at rtol 0.1, atol_factor 7 and at the defaults, for the reference's table and exp-adams.
// A planted bug, the fixed step scaled by 1 + rtol 1e-9, makes them differ.
TEST(FixedStep, TolerancesHaveNoEffect) {
  const Model m = cantilever();
  for (const Method method : {Method::Fehlberg8, Method::ExponentialAdams}) {
    std::vector<std::vector<double>> out[2];
    for (int k = 0; k < 2; ++k) {
      Plant plant(m);
      IntegratorOptions opt;
      opt.method = method;
      if (method == Method::ExponentialAdams) {
        opt.max_step = 0.02;
      } else {
        opt.fixed_step = 0.02;
      }
      if (k == 1) opt.rtol = 0.1, opt.atol_factor = 7;
      integrate(plant, 2.0, 0.25, opt, [&](double, const double* y) { out[k].emplace_back(y, y + plant.size()); });
    }
    ASSERT_EQ(out[0].size(), 9u) << method_name(method);
    EXPECT_EQ(out[0], out[1]) << method_name(method);
  }
}

// Every family's restart (method_family.hpp): reinit at the state an integrator has reached
// leaves y() that state bit for bit, the counts go on from the stretch before (steps and
// right-hand sides add up, the last step is the new stretch's), and the solution goes on as
// before: every method of kMethodNames and the fixed-step tables, on the cantilever to 1 s, a
// restart, then to 2 s, within the closed form's bound of FollowsTheCantileverClosedForm.
TEST(EveryMethod, ReinitContinuesTheCountsAndTheSolution) {
  const Model m = cantilever();
  const double lam = 1.87510406871196116645;
  const double omega = lam * lam * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4)));
  for (const MethodName& mn : kMethodNames) {
    if (mn.method == Method::Auto) continue;
    for (const double fixed : {0.0, 0.005}) {
      if (fixed > 0 &&
          (fixed_step_method(mn.method) || mn.method == Method::BdfDense || mn.method == Method::BdfSpgmr ||
           mn.method == Method::Adams || mn.method == Method::AdamsFixedPoint)) {
        continue;   // a fixed step: the explicit tables only
      }
      const std::string what = std::string(mn.name) + (fixed > 0 ? " at a fixed step" : "");
      Plant plant(m);
      IntegratorOptions opt;
      opt.method = mn.method;
      opt.rtol = 1e-10;
      opt.fixed_step = fixed;
      if (fixed_step_method(mn.method)) opt.max_step = 0.02;
      Integrator integ(plant, opt);
      for (int k = 1; k <= 4; ++k) integ.advance_to(0.25 * k, 0.25 * k);
      const IntegratorStats before = integ.stats();
      const std::vector<double> y1(integ.y(), integ.y() + plant.size());
      integ.reinit(1.0, y1.data());
      EXPECT_EQ(std::vector<double>(integ.y(), integ.y() + plant.size()), y1) << what;
      EXPECT_EQ(integ.t(), 1.0) << what;
      EXPECT_EQ(integ.stats().steps, before.steps) << what;
      double worst = 0;
      for (int k = 5; k <= 8; ++k) {
        integ.advance_to(0.25 * k, 0.25 * k);
        worst = std::max(worst, std::fabs(integ.y()[0] - 0.05 * std::cos(omega * integ.t())));
      }
      const IntegratorStats after = integ.stats();
      EXPECT_GT(after.steps, before.steps) << what;
      EXPECT_GT(after.rhs_evals, before.rhs_evals) << what;
      EXPECT_GT(after.last_step, 0) << what;
      EXPECT_LT(worst, 1e-8) << what;
    }
  }
}

// `auto` is a name, not a method: an integrator is never made with it.
TEST(EveryMethod, AutoMustBeResolvedFirst) {
  const Model m = cantilever();
  Plant plant(m);
  IntegratorOptions opt;
  opt.method = Method::Auto;
  EXPECT_THROW(Integrator(plant, opt), std::logic_error);
}

// ---- exp-adams (exponential_adams.hpp) ---------------------------------------------------------

// At J = 0 the weights are h times the classical Adams-Bashforth coefficients of the backward
// differences (Hairer, Nørsett & Wanner I, III.1: 1, 1/2, 5/12, 3/8, 251/720, ...); at a scalar
// J = z, the first two are phi_1(z) = (e^z - 1)/z and phi_2(z) = (e^z - 1 - z)/z^2, and on a
// rotation generator [[0, w], [-w, 0]] (w h = 5: four doublings of the series) phi_1 is
// (e^{iwh} - 1)/(iwh) in its real form.
TEST(ExponentialAdams, WeightsAreAdamsBashforthsAndPhiFunctions) {
  const double gamma[12] = {1.0,
                            1.0 / 2,
                            5.0 / 12,
                            3.0 / 8,
                            251.0 / 720,
                            95.0 / 288,
                            19087.0 / 60480,
                            5257.0 / 17280,
                            1070017.0 / 3628800,
                            25713.0 / 89600,
                            26842253.0 / 95800320,
                            4777223.0 / 17418240};
  const ExponentialAdams ab(Eigen::MatrixXd::Zero(1, 1), 0.5, 12);
  for (int j = 0; j < 12; ++j) EXPECT_NEAR(ab.weights()(0, j), 0.5 * gamma[j], 1e-16) << "nabla^" << j;
  for (double z : {-0.3, -1.7, 2.5}) {
    const ExponentialAdams e(Eigen::MatrixXd::Constant(1, 1, z), 1.0, 3);
    EXPECT_NEAR(e.weights()(0, 0), std::expm1(z) / z, 1e-15 * std::fabs(std::expm1(z) / z)) << z;
    EXPECT_NEAR(e.weights()(0, 1), (std::expm1(z) - z) / (z * z), 1e-14) << z;
  }
  Eigen::MatrixXd W(2, 2);
  W << 0, 5, -5, 0;
  const ExponentialAdams r(W, 1.0, 1);
  const double re = std::sin(5.0) / 5, im = (1 - std::cos(5.0)) / 5;   // (e^{5i} - 1)/(5i) = re + i im
  EXPECT_NEAR(r.weights()(0, 0), re, 1e-15);
  EXPECT_NEAR(r.weights()(1, 1), re, 1e-15);
  EXPECT_NEAR(std::fabs(r.weights()(0, 1)), im, 1e-15);
  EXPECT_NEAR(r.weights()(0, 1), -r.weights()(1, 0), 1e-15);
}

// The order on a closed form: x'' = -x (y = (x, x'), x = cos t) with J the matrix of a
// frequency 0.1 % off (w0^2 = 0.998: N = (0, -0.002 x)), k = kExpAdamsOrder, the first k values
// exact, over 20 s at w h = 0.5 and 0.25.  Measured: errors 8.4e-7 and 2.4e-10, ratio 3445
// (2^12 = 4096); bounds 0.6-1.6 times 2^k (one order less halves it).  A planted bug, p_j's
// recursion with (s + j) for (s + j - 1), gives ratio 2 (and fails the weights' test).
TEST(ExponentialAdams, ConvergesAtItsOrderOnAnOscillatorWithAnOffJacobian) {
  const int k = kExpAdamsOrder;
  Eigen::MatrixXd J(2, 2);
  J << 0, 1, -0.998, 0;
  double err[2];
  for (int level = 0; level < 2; ++level) {
    const double h = 0.5 / (1 << level);
    ExponentialAdams ea(J, h, k);
    double y[2], f[2];
    for (int i = 0; i < k; ++i) {
      const double t = i * h;
      y[0] = std::cos(t), y[1] = -std::sin(t);
      f[0] = y[1], f[1] = -y[0];
      ea.push(y, f);
    }
    double worst = 0;
    const int steps = static_cast<int>(std::lround(20 / h));
    for (int n = k - 1; n < steps; ++n) {
      ea.advance(y);
      f[0] = y[1], f[1] = -y[0];
      ea.push(y, f);
      worst = std::max(worst, std::fabs(y[0] - std::cos((n + 1) * h)));
    }
    err[level] = worst;
  }
  const double ratio = err[0] / err[1];
  std::printf("exp-adams k = %d: w h = 0.5: %.3g, 0.25: %.3g, ratio %.0f (2^k = %d)\n", k, err[0], err[1], ratio,
              1 << k);
  EXPECT_GT(ratio, 0.6 * (1 << k));
  EXPECT_LT(ratio, 1.6 * (1 << k));
}

// The local error estimate (exponential_adams.hpp) against the true local error of one step, on
// a closed form: y' = J y + b e^t with J = [[0, 1], [-1, 0]] (an oscillator at w = 1), whose
// solution y = c e^t, c = (I - J)^-1 b, makes N = b e^t exactly.  The history exact at
// T - k h, ..., T - h, one step to T, le against y(T) - y_k at h = 0.4, 0.2, 0.1, with T = 3 +
// k h / 2 (the nodes' centre fixed at t = 3, so that the true error falls as h^13 without the
// e^t of a moving window).  Measured: le / true 1.0096, 1.0044, 0.9957 (x) and 1.0060, 1.0030,
// 0.9983 (x'); the true error falls by 8985 and 8470 (x), 8209 and 8123 (x') on halving h
// (2^13 = 8192: order 12, local error h^13; x's coarse pair is the furthest, by the h^14 of
// g_k(hJ)'s coupling of x' into x).  Bounds: the ratio within 3 % of 1 (the estimate's own error:
// O(h) where N^(k) varies, and g_k taken as a multiple of g_{k-1}, within 2 %), the fall 0.9-1.15
// times 2^13 (an order more or less doubles or halves it).  A planted bug, the estimate from
// nabla^{k-1} N (the last term of the sum: the error of the method of order k - 1, h^12), gives
// ratios 3.1, 5.5 and 10.6, doubling with each halving of h.
TEST(ExponentialAdams, LocalErrorEstimateIsTheStepsErrorAndFallsAsHToThe13) {
  const int k = kExpAdamsOrder;
  Eigen::MatrixXd J(2, 2);
  J << 0, 1, -1, 0;
  const Eigen::Vector2d b(1, 1);
  const Eigen::Vector2d c = (Eigen::Matrix2d::Identity() - J).inverse() * b;
  double truth[3][2];
  for (int level = 0; level < 3; ++level) {
    const double h = 0.4 / (1 << level), T = 3 + k * h / 2;
    ExponentialAdams ea(J, h, k);
    Eigen::Vector2d y, f;
    for (int i = 0; i < k; ++i) {
      const double t = T - (k - i) * h;
      y = c * std::exp(t);
      f = J * y + b * std::exp(t);
      ea.push(y.data(), f.data());
    }
    EXPECT_FALSE(ea.has_local_error());
    ea.advance(y.data());
    f = J * y + b * std::exp(T);
    ea.push(y.data(), f.data());
    ASSERT_TRUE(ea.has_local_error());
    const Eigen::VectorXd& le = ea.local_error();
    for (int i = 0; i < 2; ++i) {
      truth[level][i] = c[i] * std::exp(T) - y[i];
      const double ratio = le[i] / truth[level][i];
      std::printf("exp-adams one step to t = %g at h = %g: component %d: true %.4g, estimate / true %.5f\n", T, h, i,
                  truth[level][i], ratio);
      EXPECT_GT(ratio, 0.97) << "h " << h << " component " << i;
      EXPECT_LT(ratio, 1.03) << "h " << h << " component " << i;
    }
  }
  for (int level = 0; level < 2; ++level) {
    for (int i = 0; i < 2; ++i) {
      const double fall = truth[level][i] / truth[level + 1][i];
      std::printf("  component %d: the true local error falls by %.0f from h = %g to %g (2^13 = 8192)\n", i, fall,
                  0.4 / (1 << level), 0.2 / (1 << level));
      EXPECT_GT(fall, 0.9 * 8192) << i;
      EXPECT_LT(fall, 1.15 * 8192) << i;
    }
  }
}

// Through the integrator: every output interval in whole equal steps of at most max_step, one
// right-hand side a step after the start (the Jacobian's 2n + 1 evaluations and k - 1 starting
// steps of 4 rk8 substeps); on the linear cantilever the linear part is all there is, so the
// result is its closed form to round-off (measured 2.5e-13 m), at a step (omega h = 0.75) where
// rk8 at a fixed step would be about 7e-8 m off (its stability polynomial, 48 steps); bound
// 1e-11 m, 2e-10 of the amplitude.  No max_step: refused.
TEST(ExponentialAdams, StepsOnEveryOutputWithOneRightHandSideAStep) {
  const Model m = cantilever();
  const double lam = 1.87510406871196116645;
  const double omega = lam * lam * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4)));
  Plant plant(m);
  IntegratorOptions opt;
  opt.method = Method::ExponentialAdams;
  opt.max_step = 0.1;
  double worst = 0;
  long rows = 0;
  const IntegratorStats st = integrate(plant, 4.0, 0.25, opt, [&](double t, const double* y) {
    EXPECT_EQ(t, 0.25 * rows++);
    worst = std::max(worst, std::fabs(y[0] - 0.05 * std::cos(omega * t)));
  });
  const int n = plant.size(), steps = 4 * 3 * 4;   // 0.25 s in 3 steps of 0.0833 s
  EXPECT_EQ(st.steps, steps);
  EXPECT_EQ(st.rhs_evals, (2 * n + 1) + (kExpAdamsOrder - 1) * 4 * 13 + steps);
  std::printf("exp-adams on the cantilever at h = %.4g s: max |delta - closed form| %.2g m\n", 0.25 / 3, worst);
  EXPECT_LT(worst, 1e-11);
  Plant again(m);
  opt.max_step = 0;
  EXPECT_THROW(Integrator(again, opt), std::invalid_argument);
}

}   // namespace
}   // namespace flexsim

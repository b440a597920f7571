// Flexible fixed-length spatial units through the command line (issue 25): Southwell's spinning
// cantilever from `flexsim modes` of the spinning state and from a run's own time series, the
// uniform twist's frequency, and a free flexible arm that keeps its angular momentum.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "flexsim/json.hpp"

namespace {

namespace fs = std::filesystem;
using flexsim::Json;
constexpr double kPi = 3.14159265358979323846;

const std::string kBin = FLEXSIM_BINARY;
const std::string kSrc = FLEXSIM_SOURCE_DIR;

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::string& args) {
  const fs::path err_file = fs::temp_directory_path() / ("flexsim_spruns_err_" + std::to_string(::getpid()));
  const std::string cmd = kBin + " " + args + " 2>" + err_file.string();
  Result r{};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream ef(err_file);
  std::stringstream ss;
  ss << ef.rdbuf();
  r.err = ss.str();
  fs::remove(err_file);
  return r;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("flexsim_spruns_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A CSV's columns by name.
std::map<std::string, std::vector<double>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string s; std::getline(hs, s, ',');) names.push_back(s);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string v;
    for (std::size_t i = 0; std::getline(ls, v, ','); ++i) cols[names.at(i)].push_back(std::stod(v));
  }
  return cols;
}

/// text with each key replaced by its value; every key must be there (a scene edited by the test)
std::string edit(std::string text, const std::vector<std::pair<std::string, std::string>>& subs) {
  for (const auto& [from, to] : subs) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("scene text has no '" + from + "'");
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// ---- the closed forms (SPATIAL.md S7), from the test's own first clamped-free mode ------------

/// A uniform link: total mass (kg), length (m), EI (N m^2).
struct Link {
  const char* name;
  double mass, length, EI;
};
constexpr Link kPaperLink{"7.5 m link", 200, 7.5, 5.5e5};           // scenes/case1.yaml's slewing segment
constexpr Link kKaneBeam{"Kane-Ryan-Banerjee beam", 12, 10, 14000};  // MODEL.md §2a: rho A = 1.2 kg/m

/// The first root of cos l cosh l + 1 = 0 by Newton's method on cos l + 1 / cosh l.
double lambda1() {
  double l = 1.875;
  for (int i = 0; i < 20; ++i) l -= (std::cos(l) + 1 / std::cosh(l)) / (-std::sin(l) - std::tanh(l) / std::cosh(l));
  return l;
}

/// phi'(xi) of the first mode, phi = cosh l xi - cos l xi - sigma (sinh l xi - sin l xi)
double dphi(double l, double s, double x) {
  return l * (std::sinh(l * x) + std::sin(l * x) - s * (std::cosh(l * x) - std::cos(l * x)));
}
double phi(double l, double s, double x) {
  return std::cosh(l * x) - std::cos(l * x) - s * (std::sinh(l * x) - std::sin(l * x));
}

/// Southwell's coefficient kappa = (1/2) int_0^1 (1 - xi^2) phi'^2 / int_0^1 phi^2 (Simpson, 4000
/// intervals: its error ~ h^4 l^8 / 180 ~ 1e-15): flap^2 = w0^2 + kappa Omega^2, lag kappa - 1.
double southwell_kappa() {
  const double l = lambda1(), s = (std::cosh(l) + std::cos(l)) / (std::sinh(l) + std::sin(l));
  const int n = 4000;
  double num = 0, den = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = double(i) / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    num += w * 0.5 * (1 - x * x) * dphi(l, s, x) * dphi(l, s, x);
    den += w * phi(l, s, x) * phi(l, s, x);
  }
  return num / den;
}

/// w0 = (lambda / L)^2 sqrt(EI / rho A), the exact first mode's frequency
double w0(const Link& b) {
  const double l = lambda1() / b.length;
  return l * l * std::sqrt(b.EI * b.length / b.mass);
}

struct Southwell {
  double lag2, flap2;   // the squared frequencies, rad^2/s^2
};
Southwell southwell(const Link& b, double omega, bool stiffening) {
  const double k = stiffening ? southwell_kappa() : 0, w2 = w0(b) * w0(b);
  return {w2 + (k - 1) * omega * omega, w2 + k * omega * omega};
}

TEST(SpatialRuns, SouthwellCoefficientsAreTheOneModeValues) {
  EXPECT_NEAR(southwell_kappa(), 1.1933, 5e-5);        // SPATIAL.md S7
  EXPECT_NEAR(w0(kPaperLink), 8.976876, 1e-6);         // docs/spatial.md (MODEL.md §8's 8.977)
}

// ---- Southwell from flexsim modes of the spinning state ----------------------------------------

const std::string kSouthwellScene = kSrc + "/scenes/spatial/southwell_link.yaml";

/// southwell_link.yaml on link b, stiffened or not, with the joint's alpha line replaced.
std::string southwell_text(const Link& b, bool stiffening, const std::string& alpha) {
  return edit(read_text(kSouthwellScene),
              {{"slewing: {mass: 200, length: 7.5, EI: 5.5e5, stiffening: true}",
                "slewing: {mass: " + number(b.mass) + ", length: " + number(b.length) + ", EI: " + number(b.EI) +
                    ", stiffening: " + (stiffening ? "true" : "false") + "}"},
               {"alpha: {initial_deg: 0, mode: ramps, rate_ramps: [[0, 5, 171.88733853924697]]}", alpha}});
}

/// The spinning state at t = 0, where `flexsim modes` linearizes: a specified coordinate starts at
/// rest, so the joint is free, started at Omega, under a rotor of J_R = 1e16 kg m^2: the link's
/// reaction changes its rate by I_link / J_R (3.8e-13 of the 7.5 m link's, 4e-14 of the beam's),
/// a constant rate to below the bound. No initial deflection: the state is the relative equilibrium.
std::string spinning_text(const Link& b, double omega, bool stiffening) {
  return edit(southwell_text(b, stiffening, "alpha: {initial_deg: 0, rate_deg: " + number(omega * 180 / kPi) +
                                                ", mode: free}"),
              {{"rotor_inertia: 10", "rotor_inertia: 1e16"},
               {"deflection: {initial: [0.01]}", "deflection: {initial: [0]}"},
               {"deflection_w: {initial: [0.01]}", "deflection_w: {initial: [0]}"}});
}

Json modes_of(const fs::path& scene_file) {
  const Result r = run("modes " + scene_file.string() + " --json");
  if (r.code != 0) throw std::runtime_error("flexsim modes " + scene_file.string() + ": " + r.err);
  return Json::parse(r.out);
}

/// omega of the pair whose eigenvector is dominated by `coordinate` (NaN if none)
double pair_omega(const Json& j, const std::string& coordinate) {
  for (const Json& m : j["modes"])
    if (m["root"] == "pair" && m["dominant"][0]["coordinate"] == coordinate) return m["omega_rad_s"].get<double>();
  return std::nan("");
}

// Lag (delta_1_1, in the plane of the spin) and flap (delta_w_1_1, out of it) of both links at
// Omega = 1, 3, 6 rad/s, with stiffening and without, against the closed forms to 1e-9 relative
// (the plant's Jacobian by Richardson-extrapolated central differences: 1.8e-13 measured). The
// unstiffened Kane beam at 6 rad/s is past its w0 = 3.80 rad/s: its lag is a real pair, the growing
// root sqrt(Omega^2 - w0^2).
TEST(SpatialRuns, SouthwellFrequenciesFromTheModesOfTheSpinningState) {
  const fs::path dir = scratch("southwell_modes");
  double worst = 0;   // the largest relative error seen
  for (const Link& b : {kPaperLink, kKaneBeam})
    for (bool stiffening : {true, false})
      for (double omega : {1.0, 3.0, 6.0}) {
        const std::string what = std::string(b.name) + (stiffening ? " stiffened" : " unstiffened") +
                                 " at Omega = " + number(omega);
        const fs::path sc = dir / "spinning.yaml";
        std::ofstream(sc) << spinning_text(b, omega, stiffening);
        const Json j = modes_of(sc);
        EXPECT_EQ(j["equilibrium"], true) << what;
        const Southwell want = southwell(b, omega, stiffening);
        EXPECT_NEAR(pair_omega(j, "delta_w_1_1"), std::sqrt(want.flap2), 1e-9 * std::sqrt(want.flap2)) << what;
        worst = std::max(worst, std::fabs(pair_omega(j, "delta_w_1_1") / std::sqrt(want.flap2) - 1));
        if (want.lag2 > 0) {
          EXPECT_NEAR(pair_omega(j, "delta_1_1"), std::sqrt(want.lag2), 1e-9 * std::sqrt(want.lag2)) << what;
          worst = std::max(worst, std::fabs(pair_omega(j, "delta_1_1") / std::sqrt(want.lag2) - 1));
          continue;
        }
        double growth = std::nan("");
        for (const Json& m : j["modes"])
          if (m["unstable"].get<bool>() && m["dominant"][0]["coordinate"] == "delta_1_1")
            growth = m["real_part_1_s"].get<double>();
        EXPECT_NEAR(growth, std::sqrt(-want.lag2), 1e-9 * std::sqrt(-want.lag2)) << what;
        worst = std::max(worst, std::fabs(growth / std::sqrt(-want.lag2) - 1));
      }
  std::printf("largest relative error of the modes: %.3g\n", worst);
  fs::remove_all(dir);
}

/// The label (`flexsim modes --json`) of the pair nearest omega.
std::string label_near(const Json& j, double omega) {
  std::string label;
  double best = INFINITY;
  for (const Json& m : j["modes"])
    if (m["root"] == "pair" && std::fabs(m["omega_rad_s"].get<double>() - omega) < best) {
      best = std::fabs(m["omega_rad_s"].get<double>() - omega);
      label = m["label"];
    }
  return label;
}

// The modes' labels (mode_label) by their physics: the stiffened link spinning at 3 rad/s about z
// and about y has its flap at Southwell's flap frequency and its lag at the lag frequency, whichever
// bending plane each lies in (about y the flap is delta_1_1, along y_k; about z delta_w_1_1).
TEST(SpatialRuns, FlapAndLagAreLabelledByTheSpinPlane) {
  const fs::path dir = scratch("southwell_labels");
  const Southwell want = southwell(kPaperLink, 3, true);
  for (const char* axis : {"z", "y"}) {
    const fs::path sc = dir / "spinning.yaml";
    std::ofstream(sc) << edit(spinning_text(kPaperLink, 3, true), {{"axis: z", std::string("axis: ") + axis}});
    const Json j = modes_of(sc);
    EXPECT_EQ(label_near(j, std::sqrt(want.flap2)), "flap 1") << axis;
    EXPECT_EQ(label_near(j, std::sqrt(want.lag2)), "lag 1") << axis;
    const std::string flap = std::string(axis) == "z" ? "delta_w_1_1" : "delta_1_1";
    EXPECT_NEAR(pair_omega(j, flap), std::sqrt(want.flap2), 1e-9 * std::sqrt(want.flap2)) << axis;
  }
  fs::remove_all(dir);
}

// `flexsim modes --at T` linearizes about the state the scene's own run reaches at T: the Southwell
// link spun up by its specified rate ramp (3 rad/s after 5 s) with modal dampers (zeta ~ 0.05),
// whose vibration has decayed by e^-25 at T = 60 s. A damper leaves |lambda|^2 = k / m, so each
// pair's |lambda| is Southwell's frequency at 3 rad/s (the same 1e-9 as from the free joint's
// spinning state above), the flap and the lag labelled, the state the relative equilibrium. The
// same scene at t = 0 (not spinning) gives w0 for both.
TEST(SpatialRuns, ModesAtTheSpunUpStateOfTheRun) {
  const fs::path dir = scratch("southwell_at");
  const fs::path sc = dir / "damped.yaml";
  std::ofstream(sc) << edit(read_text(kSouthwellScene), {{"deflection: {initial: [0.01]}",
                                                          "deflection: {initial: [0.01]}\n    modal_damping: [45]\n"
                                                          "    modal_damping_w: [45]"},
                                                         {"t_end: 15, output_dt: 0.002", "t_end: 60, output_dt: 0.1"}});
  const Southwell want = southwell(kPaperLink, 3, true);
  const Result r = run("modes " + sc.string() + " --at 60 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = Json::parse(r.out);
  std::map<std::string, double> magnitude;
  for (const Json& m : j["modes"])
    if (m["root"] == "pair") magnitude[m["label"].get<std::string>()] = m["magnitude_rad_s"].get<double>();
  EXPECT_NEAR(magnitude["flap 1"], std::sqrt(want.flap2), 1e-9 * std::sqrt(want.flap2)) << r.out;
  EXPECT_NEAR(magnitude["lag 1"], std::sqrt(want.lag2), 1e-9 * std::sqrt(want.lag2)) << r.out;
  EXPECT_EQ(j["equilibrium"], true) << r.out;
  const Json at0 = modes_of(sc);
  for (const Json& m : at0["modes"])
    EXPECT_NEAR(m["magnitude_rad_s"].get<double>(), w0(kPaperLink), 1e-9 * w0(kPaperLink));
  std::printf("flap %.17g, lag %.17g rad/s at t = 60 s; Southwell %.17g, %.17g\n", magnitude["flap 1"],
              magnitude["lag 1"], std::sqrt(want.flap2), std::sqrt(want.lag2));
  fs::remove_all(dir);
}

// ---- Southwell from the run's own time series ---------------------------------------------------

/// The times where x crosses zero after t_from, each refined on the cubic Hermite interpolant of
/// x and its rate xd between the two rows (Newton from the chord's crossing): the rows' spacing
/// then costs O((omega dt)^4), nothing at the bounds below.
std::vector<double> zero_crossings(const std::vector<double>& t, const std::vector<double>& x,
                                   const std::vector<double>& xd, double t_from) {
  std::vector<double> out;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i - 1] < t_from || (x[i - 1] < 0) == (x[i] < 0)) continue;
    const double h = t[i] - t[i - 1];
    double s = x[i - 1] / (x[i - 1] - x[i]);
    for (int it = 0; it < 8; ++it) {   // Hermite: h00 x0 + h10 h v0 + h01 x1 + h11 h v1
      const double s2 = s * s, s3 = s2 * s;
      const double f = (2 * s3 - 3 * s2 + 1) * x[i - 1] + (s3 - 2 * s2 + s) * h * xd[i - 1] +
                       (-2 * s3 + 3 * s2) * x[i] + (s3 - s2) * h * xd[i];
      const double df = (6 * s2 - 6 * s) * x[i - 1] + (3 * s2 - 4 * s + 1) * h * xd[i - 1] +
                        (-6 * s2 + 6 * s) * x[i] + (3 * s2 - 2 * s) * h * xd[i];
      s -= f / df;
    }
    out.push_back(t[i - 1] + s * h);
  }
  return out;
}

/// The frequency of an oscillation from its first and last zero crossings: pi per half period.
double crossing_frequency(const std::vector<double>& c) {
  return c.size() < 3 ? std::nan("") : kPi * double(c.size() - 1) / (c.back() - c.front());
}

/// The scene as written (alpha specified: a 5 s sine ramp of its rate, then constant) on link b at
/// Omega = 1, 3, 6 rad/s, stiffened: the lag and flap frequencies from the zero crossings of the
/// --full modal columns after the spin-up (from t = 6 s to t_end).
void expect_southwell_run(const Link& b, double t_end) {
  const fs::path dir = scratch("southwell_run");
  for (double omega : {1.0, 3.0, 6.0}) {
    const std::string what = std::string(b.name) + " at Omega = " + number(omega);
    const std::string alpha =
        "alpha: {initial_deg: 0, mode: ramps, rate_ramps: [[0, 5, " + number(omega * 180 / kPi) + "]]}";
    const fs::path sc = dir / "southwell.yaml";
    std::ofstream(sc) << edit(southwell_text(b, true, alpha),
                              {{"t_end: 15", "t_end: " + number(t_end)}, {"output_dt: 0.002", "output_dt: 0.04"}});
    const fs::path out = dir / ("out_" + number(omega));
    const Result r = run("run " + sc.string() + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << what << ": " << r.err;
    auto c = read_csv(out / "timeseries.csv");
    const Southwell want = southwell(b, omega, true);
    const double lag = crossing_frequency(zero_crossings(c["t"], c["q_delta_1_1"], c["qd_delta_1_1"], 6));
    const double flap = crossing_frequency(zero_crossings(c["t"], c["q_delta_w_1_1"], c["qd_delta_w_1_1"], 6));
    EXPECT_NEAR(lag, std::sqrt(want.lag2), 1e-5 * std::sqrt(want.lag2)) << what;
    EXPECT_NEAR(flap, std::sqrt(want.flap2), 1e-5 * std::sqrt(want.flap2)) << what;
    std::printf("%s: lag %.10g (closed form %.10g), flap %.10g (%.10g)\n", what.c_str(), lag,
                std::sqrt(want.lag2), flap, std::sqrt(want.flap2));
  }
  fs::remove_all(dir);
}

// The record: 9 s of the 7.5 m link's (12 to 16 periods), 19 s of the beam's (11 to 23); the
// crossings' times, from an integration at rtol 1e-11 and the Hermite interpolant of rows 0.04 s
// apart (|omega dt| <= 0.45: some 1e-6 of a period a crossing), give the frequency to ~1e-7 over
// the record. What limits it is the motion's amplitude, at most 1 cm in either plane after the
// spin-up (the 1 cm starts; the ramp adds less): the modes' nonlinear terms are of relative size
// (delta / L)^2 <= 1.8e-6. Allowed 1e-5 relative.
TEST(SpatialRuns, SouthwellFrequenciesFromTheRunsTimeSeriesOfThe75mLink) { expect_southwell_run(kPaperLink, 15); }
TEST(SpatialRuns, SouthwellFrequenciesFromTheRunsTimeSeriesOfTheKaneBeam) { expect_southwell_run(kKaneBeam, 25); }

// ---- the uniform twist from flexsim modes --------------------------------------------------------

// The 7.5 m link of southwell_link.yaml clamped (alpha locked) with one twist mode, GJ = 1e5 N m^2,
// iota = 0.5 kg m: omega = (pi / 2L) sqrt(GJ / iota) = 93.66 rad/s (SPATIAL.md S7; exact for the
// uniform shaft, its first mode sin(pi x / 2L) the exact one), to 1e-10 relative (the Jacobian's
// differences: 1.5e-15 measured); and spinning at 3 rad/s (the
// heavy rotor above), where the twist, moving no mass, keeps its frequency.
TEST(SpatialRuns, UniformTwistFrequencyFromModes) {
  const fs::path dir = scratch("twist");
  const double L = 7.5, GJ = 1e5, iota = 0.5, want = kPi / (2 * L) * std::sqrt(GJ / iota);
  const std::string twist = "stiffening: true, GJ: 1e5, torsional_inertia: 0.5}\n    torsion_modes: 1";
  const std::vector<std::pair<std::string, std::string>> subs = {
      {"stiffening: true}\n    modes: 1", twist + "\n    modes: 1"}};
  const std::string clamped = edit(
      edit(southwell_text(kPaperLink, true, "alpha: {initial_deg: 0, mode: locked}"), subs),
      {{"deflection: {initial: [0.01]}", "deflection: {initial: [0]}"},
       {"deflection_w: {initial: [0.01]}", "deflection_w: {initial: [0]}"}});
  const std::string spinning = edit(spinning_text(kPaperLink, 3, true), subs);
  for (const std::string& text : {clamped, spinning}) {
    const fs::path sc = dir / "twist.yaml";
    std::ofstream(sc) << text;
    const Json j = modes_of(sc);
    EXPECT_NEAR(pair_omega(j, "tau_1_1"), want, 1e-10 * want) << text;
    std::printf("twist: %.15g (closed form %.15g)\n", pair_omega(j, "tau_1_1"), want);
  }
  fs::remove_all(dir);
}

// ---- a free flexible arm keeps H ----------------------------------------------------------------

// scenes/spatial/free_arm_flexible.yaml (free_arm_3's arm with every unit of fixed length and
// flexible: bending in both planes, twist, stiffening; a ramp, a constant torque, no dissipation)
// over its 100 s: H about the mass centre constant to 1e-10 of |H| at rtol 1e-12 with the scene's
// rk8 (1.0e-11 measured; dopri5 keeps 1.9e-11 but takes 3.0e6 right-hand sides to rk8's 1.8e6),
// and E - E0 - W within the planar energy tests' 1e3 rtol of E_ref (1.9e-13 measured).
TEST(SpatialRuns, FreeFlexibleArmKeepsItsAngularMomentum) {
  const fs::path out = scratch("free_arm_flexible") / "out";
  const Result r = run("run " + kSrc + "/scenes/spatial/free_arm_flexible.yaml --out " + out.string() + " --full");
  ASSERT_EQ(r.code, 0) << r.err;
  auto c = read_csv(out / "timeseries.csv");
  ASSERT_EQ(c["t"].size(), 201u);
  EXPECT_EQ(c["t"].back(), 100);
  double norm = 0;
  for (const char* h : {"H_x", "H_y", "H_z"}) norm += c[h][0] * c[h][0];
  norm = std::sqrt(norm);
  ASSERT_GT(norm, 0);
  for (const char* h : {"H_x", "H_y", "H_z"}) {
    double drift = 0;
    for (double v : c[h]) drift = std::max(drift, std::fabs(v - c[h][0]));
    EXPECT_LE(drift, 1e-10 * norm) << h;
    std::printf("%s drifts %.3g of |H| = %.6g\n", h, drift / norm, norm);
  }
  double e_ref = 0, residual = 0;   // E_ref = max(|E - E0|, |W|), W = E - E0 - residual
  for (std::size_t i = 0; i < c["t"].size(); ++i) {
    const double de = c["energy"][i] - c["energy"][0];
    e_ref = std::max({e_ref, std::fabs(de), std::fabs(de - c["energy_residual"][i])});
    residual = std::max(residual, std::fabs(c["energy_residual"][i]));
  }
  EXPECT_LE(residual, 1e3 * 1e-12 * e_ref);
  std::printf("max |E - E0 - W| = %.3g J = %.3g of E_ref %.6g J\n", residual, residual / e_ref, e_ref);
  for (const char* q : {"q_delta_1_1", "q_delta_w_2_1", "q_tau_1_1", "q_tau_2_1", "q_tau_3_1"}) {
    double moved = 0;   // every kind of deflection takes part
    for (double v : c[q]) moved = std::max(moved, std::fabs(v));
    EXPECT_GT(moved, 1e-5) << q;
  }
  fs::remove_all(out.parent_path());
}

}  // namespace

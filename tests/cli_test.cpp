// End-to-end: the flexsim command line on scene files, checking the physics in its outputs.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "flexsim/json.hpp"
#include "flexsim/output_rows.hpp"
#include "flexsim/run_files.hpp"
#include "flexsim/scene.hpp"
#include "flexsim/spatial/dynamics.hpp"
#include "flexsim/spatial/reference.hpp"
#include "flexsim/work_precision.hpp"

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
  const fs::path err_file = fs::temp_directory_path() / ("flexsim_cli_err_" + std::to_string(::getpid()));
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

std::string scene(const std::string& name) { return kSrc + "/scenes/" + name; }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("flexsim_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

/// The columns of a CSV in the header's order.
std::vector<std::string> csv_header(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string s; std::getline(hs, s, ',');) names.push_back(s);
  return names;
}

/// A CSV's columns by name.
std::map<std::string, std::vector<double>> read_csv(const fs::path& path) {
  const std::vector<std::string> names = csv_header(path);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);   // the header
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string v;
    for (std::size_t i = 0; std::getline(ls, v, ','); ++i) cols[names.at(i)].push_back(std::stod(v));
  }
  return cols;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

// Eq. (38), one phase
double ramp(double t, double q0, double t0, double dur, double delta) {
  const double tau = t - t0;
  if (tau <= 0) return q0;
  if (tau >= dur) return q0 + delta;
  return q0 + delta / dur * (tau - dur / (2 * kPi) * std::sin(2 * kPi * tau / dur));
}

TEST(Cli, Case1ConservesEnergyToThePapersFigure) {
  const fs::path out = fresh_dir("case1");
  const Result r = run("run " + scene("case1.yaml") + " --out " + out.string() + " --t-end 200 --rtol 1e-10");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto c = read_csv(out / "timeseries.csv");
  ASSERT_GE(c.at("t").size(), 100u);
  EXPECT_DOUBLE_EQ(c.at("t").back(), 200);
  EXPECT_LE(max_abs(c.at("energy_var_pct")), 1e-12);   // the paper: "of the order of 1e-12 %"
  EXPECT_LE(max_abs(c.at("energy_residual")), 0.02);   // J
  std::printf("case 1, 200 s: max |energy_var_pct| = %.3g %%, max |energy_residual| = %.3g J\n",
              max_abs(c.at("energy_var_pct")), max_abs(c.at("energy_residual")));
  // the locked coordinates sit exactly at their values; the pitch starts at 30 deg
  for (double a : c.at("alpha_deg_1")) EXPECT_NEAR(a, 50, 1e-12);
  for (double l : c.at("length_1")) EXPECT_EQ(l, 10);
  EXPECT_NEAR(c.at("pitch_deg").front(), 30, 1e-12);
  EXPECT_NEAR(c.at("platform_defl_base").front(), 1.0, 1e-12);
  // the joint oscillates: the paper's "slew oscillation approaching 20 deg" builds up over the orbit
  EXPECT_GT(max_abs(c.at("beta_deg_1")), 1.0);
  const std::string json = read_text(out / "run.json");
  EXPECT_NE(json.find("\"status\": \"completed\""), std::string::npos);
  EXPECT_NE(json.find("\"scene_name\": \"case1\""), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "timeseries.csv.partial"));
}

TEST(Cli, RampedManeuverBalancesEnergyAndFollowsItsProfiles) {
  const fs::path out = fresh_dir("case3");
  const Result r = run("run " + scene("case3.yaml") + " --out " + out.string() + " --t-end 300 --rtol 1e-10");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto c = read_csv(out / "timeseries.csv");
  EXPECT_LE(max_abs(c.at("energy_residual")), 0.02);
  std::printf("case 3 (slew, deployment, base translation), 300 s: max |energy_residual| = %.3g J\n",
              max_abs(c.at("energy_residual")));
  const auto& t = c.at("t");
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(c.at("alpha_deg_1")[i], ramp(t[i], 0, 0, 100, 90), 1e-12 * 90) << t[i];
    EXPECT_NEAR(c.at("length_1")[i], ramp(t[i], 7.5, 0, 100, 7.5), 1e-12 * 15) << t[i];
    EXPECT_NEAR(c.at("s")[i], ramp(t[i], 0, 150, 100, 40), 1e-12 * 40) << t[i];
  }
}

TEST(Cli, ModesOfTheCantilever) {
  const Result r = run("modes " + scene("cantilever.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::stringstream ss(r.out);
  std::string header, role;
  std::getline(ss, header);
  EXPECT_NE(header.find("omega (rad/s)"), std::string::npos) << r.out;
  int k = 0;
  double w = 0, f = 0, period = 0, zeta = 1, re = 1;
  std::string name, root, growth, is, is_unit;
  ss >> k >> w >> f >> period >> zeta >> re >> root >> growth >> is >> is_unit >> name;
  EXPECT_EQ(is + " " + is_unit, "lag 1");   // a planar joint turns about z: bending along y_k is lag
  EXPECT_EQ(k, 1);
  EXPECT_EQ(zeta, 0);   // no damping: an exact pair
  EXPECT_EQ(root, "pair");
  EXPECT_EQ(growth, "-");
  EXPECT_NEAR(w, 8.977, 8.977e-4);   // +-0.01 %
  EXPECT_NEAR(f, w / (2 * kPi), 5e-6 * f);   // printed to 6 significant digits: 5e-6 relative at most
  EXPECT_NEAR(period, 2 * kPi / w, 5e-6 * period);
  EXPECT_EQ(name, "delta_1_1");
  EXPECT_NE(r.out.find("delta_1_1 link bending (1.00)"), std::string::npos) << r.out;
}

TEST(Cli, AccelOfTheCantileverIsMinusOmegaSquaredDelta) {
  const Result r = run("accel " + scene("cantilever.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::stringstream ss(r.out);
  std::string name;
  double v = 0, dd = 0;
  std::string unit, line;
  while (std::getline(ss, line)) {   // NAME VALUE UNIT
    std::istringstream ls(line);
    ASSERT_TRUE(ls >> name >> v >> unit) << line;
    if (name == "delta_1_1") dd = v;
    if (name == "delta_1_1") EXPECT_EQ(unit, "m/s^2");   // a modal amplitude is metres (the tip's deflection)
  }
  // case 1's: the angles in rad/s^2, the lengths in m/s^2 (issue 23: accel printed no units)
  const Result c1 = run("accel " + scene("case1.yaml"));
  ASSERT_EQ(c1.code, 0) << c1.err;
  std::map<std::string, std::string> units;
  std::stringstream s1(c1.out);
  while (std::getline(s1, line)) {
    std::istringstream ls(line);
    ASSERT_TRUE(ls >> name >> v >> unit) << line;
    units[name] = unit;
  }
  EXPECT_EQ(units["r"], "m/s^2");
  EXPECT_EQ(units["theta"], "rad/s^2");
  EXPECT_EQ(units["pitch"], "rad/s^2");
  EXPECT_EQ(units["platform_delta_1"], "m/s^2");
  const double lam = 1.87510406871196116645, w = lam * lam * std::sqrt(5.5e5 / (200 / 7.5 * std::pow(7.5, 4)));
  EXPECT_NEAR(dd, -w * w * 0.05, 1e-9 * w * w);
}

TEST(Cli, CheckAcceptsThePapersScenes) {
  for (const char* s :
       {"case1.yaml", "case2.yaml", "case2_rigid.yaml", "case3.yaml", "case4.yaml", "cantilever.yaml"}) {
    const Result r = run("check " + scene(s));
    EXPECT_EQ(r.code, 0) << s << ": " << r.err;
  }
}

// Issue 23: `check` said "1 bodies", and did not say what `run` warns of at t = 0 (planar or spatial).  Its preview is
// the run's own first row: the warnings it names are those of a run whose first_t is 0.
TEST(Cli, CheckCountsInTheSingularAndPreviewsTheWarningsOfTheFirstRow) {
  const Result one = run("check " + scene("cantilever.yaml"));
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_NE(one.out.find("(1 body, "), std::string::npos) << one.out;
  const Result r = run("check " + scene("fig8.yaml"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> previewed;
  std::stringstream lines(r.out);
  const std::string tag = "warning at t = 0: ";
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(tag, 0) == 0) previewed.push_back(line.substr(tag.size(), line.find(':', tag.size()) - tag.size()));
  }
  EXPECT_FALSE(previewed.empty()) << r.out;   // fig8's controller is within 5 of a flexible mode
  const fs::path out = fresh_dir("check_preview");
  const Result full = run("run " + scene("fig8.yaml") + " --t-end 0.5 --out " + out.string());
  ASSERT_EQ(full.code, 0) << full.err;
  const Json warnings = Json::parse(read_text(out / "run.json"))["warnings"];
  std::vector<std::string> at_zero;
  for (const Json& w : warnings) {
    if (w["first_t"] == 0) at_zero.push_back(w["kind"]);
  }
  EXPECT_EQ(previewed, at_zero) << r.out << warnings.dump();
  fs::remove_all(out);
  // a spatial scene's the same way (its checks: validity.hpp); free_arm_control's pitch loop is
  // within 5 of its flexible arm's lowest mode
  const Result sp = run("check " + scene("spatial/free_arm_control.yaml"));
  ASSERT_EQ(sp.code, 0) << sp.err;
  EXPECT_NE(sp.out.find("\nwarning at t = 0: control_bandwidth: "), std::string::npos) << sp.out;
}

TEST(Cli, MalformedScenesAreRefusedWithTheirKeyAndNothingIsWritten) {
  const fs::path bad = fs::path(kSrc) / "tests" / "scenes" / "bad";
  int n = 0;
  for (const auto& e : fs::directory_iterator(bad)) {
    if (e.path().extension() != ".yaml") continue;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    const std::string tag = "# expect-key: ";
    ASSERT_EQ(first.rfind(tag, 0), 0u) << e.path();
    const std::string key = first.substr(tag.size());
    const fs::path out = fresh_dir("bad");
    const Result r = run("run " + e.path().string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << e.path();
    if (key != "(none)") {   // syntax errors and empty files have no key, only a line
      EXPECT_NE(r.err.find(key), std::string::npos) << e.path() << " should name " << key << ": " << r.err;
    }
    EXPECT_NE(r.err.find(e.path().string()), std::string::npos) << e.path() << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << e.path() << ": output written for a refused scene";
    ++n;
  }
  EXPECT_GE(n, 30);
}

// The shaping refusals of tests/scenes/bad/shaping_*.yaml (each also in the test above): the
// message is FILE:LINE: KEY: REASON with the line of the `shaping:` entry, whose keys are all on it.
TEST(Cli, BadShapingIsRefusedAtItsLine) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(kSrc) / "tests" / "scenes" / "bad")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("shaping_", 0) != 0) continue;
    std::ifstream in(e.path());
    std::string line, key;
    int shaping_line = 0;
    for (int k = 1; std::getline(in, line); ++k) {
      if (k == 1) key = line.substr(std::string("# expect-key: ").size());
      if (line.find("  shaping:") == 0) shaping_line = k;
    }
    const fs::path out = fresh_dir("bad_shaping");
    const Result r = run("run " + e.path().string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << name;
    const std::string prefix = "flexsim: " + e.path().string() + ":" + std::to_string(shaping_line) + ": " + key + ": ";
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << name;
    ++n;
  }
  EXPECT_GE(n, 10);
}

// shaping's `mode: auto` takes the first flexible mode of `flexsim modes`' table: the first pair
// whose largest share is an elastic coordinate (controlled.yaml: not its first pair, the
// deployment's 0.0024 rad/s, but the platform's bending); run.json gives its frequency, the
// impulses and the time the shaper adds.
TEST(Cli, ShapingAutoIsTheFirstFlexibleModeOfFlexsimModes) {
  for (const char* path : {"tests/scenes/shaping/slew.yaml", "tests/scenes/good/controlled.yaml"}) {
    SCOPED_TRACE(path);
    std::string text = read_text(fs::path(kSrc) / path);
    text.replace(text.find("control:\n"), 9, "control:\n  shaping: {type: zvd, mode: auto}\n");
    const fs::path dir = fresh_dir("shaping_auto");
    fs::create_directories(dir);
    const fs::path sc = dir / "shaped.yaml";
    std::ofstream(sc) << text;
    const Result modes = run("modes " + sc.string() + " --json");
    ASSERT_EQ(modes.code, 0) << modes.err;
    const Json table = Json::parse(modes.out);
    Json first;
    for (const Json& m : table["modes"]) {
      const std::string role = m["dominant"][0]["role"];
      const bool elastic = role.find("bending") != std::string::npos || role.find("axial") != std::string::npos ||
                           role == "joint";
      if (m["root"] == "pair" && elastic) {
        first = m;
        break;
      }
    }
    ASSERT_FALSE(first.is_null()) << modes.out;
    const Result r = run("run " + sc.string() + " --t-end 0.5 --out " + (dir / "out").string());
    ASSERT_EQ(r.code, 0) << r.err;
    const Json shaping = Json::parse(read_text(dir / "out" / "run.json"))["control"]["shaping"];
    EXPECT_EQ(shaping["type"], "zvd");
    EXPECT_EQ(shaping["mode"], "auto");
    EXPECT_DOUBLE_EQ(shaping["frequency_hz"].get<double>(), first["magnitude_rad_s"].get<double>() / (2 * M_PI));
    const double zeta = first["damping_ratio"], Td = 1 / (shaping["frequency_hz"].get<double>() * std::sqrt(1 - zeta * zeta));
    ASSERT_EQ(shaping["impulses"].size(), 3u);
    EXPECT_NEAR(shaping["impulses"][2]["t"].get<double>(), Td, 1e-12 * Td);
    EXPECT_EQ(shaping["added_time_s"], shaping["impulses"][2]["t"]);
    fs::remove_all(dir);
  }
}

TEST(Cli, SolverFailureEndsWithADiagnosticAndAFailedRun) {
  // case 1 with a free length: the deployable segment is thrown to its end stop within 25 s
  std::string text = read_text(scene("case1.yaml"));
  const std::string locked = "length: {initial: 10, mode: locked}";
  ASSERT_NE(text.find(locked), std::string::npos);
  text.replace(text.find(locked), locked.size(), "length: {initial: 10, mode: free}");
  const fs::path dir = fresh_dir("fail");
  fs::create_directories(dir);
  const fs::path sc = dir / "case1_free.yaml";
  std::ofstream(sc) << text;
  const fs::path out = dir / "out";
  const Result r = run("run " + sc.string() + " --out " + out.string() + " --t-end 100");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("failed at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("length_1"), std::string::npos) << r.err;
  const auto c = read_csv(out / "timeseries.csv");
  ASSERT_GT(c.at("t").size(), 5u);
  EXPECT_LT(c.at("t").back(), 100);
  const std::string json = read_text(out / "run.json");
  EXPECT_NE(json.find("\"status\": \"failed\""), std::string::npos);
}

// Largest |a_c - b_c| / max |b_c| over the monitored outputs (docs/accuracy.md's norm), rows in step.
using Columns = std::map<std::string, std::vector<double>>;

double monitored_gap(const Columns& a, const Columns& b) {
  double gap = 0;
  for (const char* c : {"pitch_deg", "beta_deg_1", "tip_defl_1"}) {
    const std::vector<double>&x = a.at(c), &y = b.at(c);
    EXPECT_EQ(x.size(), y.size()) << c;
    for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
      gap = std::max(gap, std::fabs(x[i] - y[i]) / max_abs(y));
    }
  }
  return gap;
}

// Every integrator of the command line, against Fehlberg 8(7) at the same rtol 1e-10 on 10 s
// of case 1 (rk8 is 1.2e-9 from Cash-Karp 5(4); the two reference methods, not offered by
// run, are exercised by the wp test below).  The gaps are the methods' global errors: 1.1e-7
// for both BDF variants, 3e-9 for Adams, 2e-9 for dopri5 (docs/accuracy.md: BDF is the least
// accurate at a given rtol), 8.3e-11 for exp-adams at a fixed 8 ms.  Bound 1e-6, 9x over BDF.
// Energy residual: case 1's 1e9 J x rtol (tests/physics_test.cpp), 0.1 J; the largest is
// 2.1e-3 J (bdf-spgmr).
TEST(Cli, EveryIntegratorRunsCase1AndAgreesWithTheReference) {
  const auto run_with = [](const std::string& method, const std::string& extra = "") {
    const fs::path out = fresh_dir("method_" + method);
    const Result r =
        run("run " + scene("case1.yaml") + " --out " + out.string() + " --t-end 10 --integrator " + method + extra);
    EXPECT_EQ(r.code, 0) << method << ": " << r.err;
    EXPECT_NE(read_text(out / "run.json").find("\"integrator\": \"" + method + "\""), std::string::npos) << method;
    return read_csv(out / "timeseries.csv");
  };
  const auto ref = run_with("rk8");
  ASSERT_GE(ref.at("t").size(), 5u);
  EXPECT_DOUBLE_EQ(ref.at("t").back(), 10);
  for (const char* method : {"bdf", "bdf-spgmr", "adams", "adams-fp", "dopri5"}) {
    const auto c = run_with(method);
    const double gap = monitored_gap(c, ref);
    EXPECT_LT(gap, 1e-6) << method;
    EXPECT_LE(max_abs(c.at("energy_residual")), 0.1) << method;
    std::printf("%-9s against rk8: %.2g, max |energy_residual| %.2g J\n", method, gap,
                max_abs(c.at("energy_residual")));
  }
  // exp-adams at a fixed step of 8 ms (its case 1 setting, docs/accuracy.md); without one, refused
  const auto e = run_with("exp-adams", " --max-step 0.008");
  const double gap = monitored_gap(e, ref);
  EXPECT_LT(gap, 1e-6);
  EXPECT_LE(max_abs(e.at("energy_residual")), 0.1);
  std::printf("exp-adams against rk8: %.2g, max |energy_residual| %.2g J\n", gap, max_abs(e.at("energy_residual")));
  EXPECT_EQ(
      run("run " + scene("case1.yaml") + " --out " + fresh_dir("no_step").string() + " --integrator exp-adams").code,
      2);
  // its local error estimate's bound: > 0, or refused; a bound below what the run makes (at 8 ms
  // up to 1.25e-8 of delta_1_1_rate's size in 10 s) ends it, failed, with the reason
  EXPECT_EQ(run("run " + scene("case1.yaml") + " --out " + fresh_dir("bad_bound").string() +
                " --integrator exp-adams --max-step 0.008 --max-local-error 0")
                .code,
            2);
  const fs::path tight = fresh_dir("tight_bound");
  const auto stopped = run("run " + scene("case1.yaml") + " --out " + tight.string() +
                           " --t-end 10 --integrator exp-adams --max-step 0.008 --max-local-error 1e-9");
  EXPECT_EQ(stopped.code, 1) << stopped.err;
  EXPECT_NE(stopped.err.find("over max_local_error 1e-09"), std::string::npos) << stopped.err;
  EXPECT_EQ(nlohmann::ordered_json::parse(read_text(tight / "run.json"))["max_local_error"], 1e-9);
  // and on a system too large for its O(n^3) start (the 1000-unit arm, 4009 states), refused at
  // once (with the old code it spent hours in the matrix functions), nothing written
  const fs::path big_dir = fresh_dir("too_big");
  const auto big = run("run " + scene("stress/arm_1000.yaml") + " --out " + big_dir.string() +
                       " --integrator exp-adams --max-step 0.001");
  EXPECT_EQ(big.code, 1);
  EXPECT_NE(big.err.find("4009 states, over its limit of 1000"), std::string::npos) << big.err;
  EXPECT_FALSE(fs::exists(big_dir));
}

// The absolute state (r, theta, ... integrated directly) and Encke's deviations from the
// reference orbit integrate the same equations: on 20 s of case 1 they differ by 1.1e-8 (tip
// deflection), within BDF's global error at rtol 1e-10 (1e-7, above): bound 1e-6.  The
// absolute form keeps r ~ 7e6 m to its ulp, 9e-10 m, i.e. m g ulp(r) = 1e-3 J of energy per
// step, a random walk of about 0.1 J over the 14000 steps: residual 0.086 J measured (Encke
// 8.5e-4 J), bound 1 J.
TEST(Cli, AbsoluteStateAgreesWithEncke) {
  const fs::path enc = fresh_dir("encke"), abs = fresh_dir("absolute");
  ASSERT_EQ(run("run " + scene("case1.yaml") + " --out " + enc.string() + " --t-end 20").code, 0);
  const Result r = run("run " + scene("case1.yaml") + " --out " + abs.string() + " --t-end 20 --state absolute");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read_text(abs / "run.json").find("\"state\": \"absolute\""), std::string::npos);
  const auto a = read_csv(abs / "timeseries.csv"), e = read_csv(enc / "timeseries.csv");
  EXPECT_LT(monitored_gap(a, e), 1e-6);
  EXPECT_LE(max_abs(a.at("energy_residual")), 1.0);
  std::printf("absolute against Encke, 20 s: %.2g; residual %.2g J (Encke %.2g J)\n", monitored_gap(a, e),
              max_abs(a.at("energy_residual")), max_abs(e.at("energy_residual")));
}

// wp on 5 s of case 1: one row per method and tolerance, errors that fall with the tolerance
// (measured 750x and 1270x from rtol 1e-5 to 1e-8: at least 30x required) and two references
// that agree (rk8 at fixed steps h and 2h: 7.4e-14 measured, the 2h run's truncation error;
// bound 1e-10).
TEST(Cli, WorkPrecisionOnAShortRun) {
  const fs::path out = fresh_dir("wp");
  const Result r = run("wp " + scene("case1.yaml") + " --out " + out.string() +
                       " --t-end 5 --methods adams,dopri5 --rtols 1e-5,1e-8");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "wp.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("method,rtol,status,", 0), 0u) << line;
  std::map<std::string, std::vector<double>> err;   // method -> err_traj in rtol order
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) f.push_back(v);
    ASSERT_EQ(f.size(), 12u) << line;
    EXPECT_EQ(f[11], "0") << line;   // max_step: none
    EXPECT_EQ(f[2], "completed") << line;
    err[f[0]].push_back(std::stod(f[8]));
  }
  ASSERT_EQ(err.size(), 2u);
  for (const auto& [method, e] : err) {
    ASSERT_EQ(e.size(), 2u) << method;
    EXPECT_GT(e[0], 0) << method;
    EXPECT_LT(e[1], e[0] / 30) << method << ": the error does not fall with the tolerance";
  }
  const std::string json = read_text(out / "wp.json");
  const std::string key = "\"reference_gap_traj\": ";
  ASSERT_NE(json.find(key), std::string::npos) << json;
  EXPECT_LT(std::stod(json.substr(json.find(key) + key.size())), 1e-10);
  // --points: those (method, rtol) pairs only, in their order; a pair without its colon is refused
  const fs::path pts = fresh_dir("wp_points");
  // exp-adams:H: the step H (wp.csv's max_step), at the scene's rtol
  ASSERT_EQ(run("wp " + scene("case1.yaml") + " --out " + pts.string() +
                " --t-end 2 --points dopri5:1e-6,adams:1e-8,exp-adams:0.01")
                .code,
            0);
  std::ifstream pin(pts / "wp.csv");
  std::vector<std::string> rows, steps;
  for (std::string l; std::getline(pin, l);) {
    rows.push_back(l.substr(0, l.find(",completed")));
    steps.push_back(l.substr(l.rfind(',') + 1));
  }
  EXPECT_EQ(rows,
            (std::vector<std::string>{rows.at(0), "dopri5,9.9999999999999995e-07", "adams,1e-08", "exp-adams,1e-10"}));
  EXPECT_EQ(steps, (std::vector<std::string>{"max_step", "0", "0", "0.01"}));
  EXPECT_EQ(run("wp " + scene("case1.yaml") + " --out " + pts.string() + " --points adams").code, 2);
  EXPECT_EQ(run("wp " + scene("case1.yaml") + " --out " + pts.string() + " --points exp-adams:0").code, 2);   // no step
}

// I/O failures of the atomic writer: an output folder that cannot be made, and a full disk
// (timeseries.csv.partial a link to /dev/full): an error naming the file, a non-zero exit and
// no timeseries.csv or run.json under its final name.
TEST(Cli, OutputErrorsAreReportedAndLeaveNoFinishedFiles) {
  // a folder that cannot be made or written is refused before the run: exit 2 (docs/outputs.md)
  Result r = run("run " + scene("case1.yaml") + " --out /dev/null/out --t-end 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/dev/null/out"), std::string::npos) << r.err;
  const fs::path out = fresh_dir("full");
  fs::create_directories(out);
  fs::create_symlink("/dev/full", out / "timeseries.csv.partial");
  r = run("run " + scene("case1.yaml") + " --out " + out.string() + " --t-end 20");
  EXPECT_EQ(r.code, 2);   // the header's write fails: before the run
  EXPECT_NE(r.err.find("cannot write " + (out / "timeseries.csv").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(out / "run.json"));
}

// flexsim view reads a run's JSON files with the JSON library: a run.json or geometry.json that is
// not JSON is refused with the file, its line and why, exit 2, and no page (it used to be pasted
// into the page as it was: a page whose data did not parse).
TEST(Cli, ViewRefusesAFileThatIsNotJsonAndWritesNoPage) {
  const fs::path out = fresh_dir("view_not_json");
  ASSERT_EQ(run("run " + scene("case1.yaml") + " --out " + out.string() + " --t-end 50").code, 0);
  const std::string run_json = read_text(out / "run.json"), geometry = read_text(out / "geometry.json");
  const auto lines_to = [](const std::string& s, std::size_t at) {
    return 1 + std::count(s.begin(), s.begin() + at, '\n');
  };
  struct Damage {
    const char* file;
    std::string text;
    long line;
  };
  const std::size_t cut = run_json.rfind('}'), key = geometry.find("\"members\"");
  for (const Damage& d :
       {Damage{"run.json", run_json.substr(0, cut), lines_to(run_json, cut)},
        Damage{"geometry.json", geometry.substr(0, key) + geometry.substr(key + 1), lines_to(geometry, key)}}) {
    std::ofstream(out / d.file) << d.text;
    const Result r = run("view " + out.string());
    EXPECT_EQ(r.code, 2) << d.file << ": " << r.err;
    EXPECT_NE(r.err.find((out / d.file).string() + ":" + std::to_string(d.line) + ": not JSON: "), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out / "view.html")) << d.file;
    std::ofstream(out / "run.json") << run_json;
    std::ofstream(out / "geometry.json") << geometry;
  }
  EXPECT_EQ(run("view " + out.string()).code, 0);   // the undamaged folder
  EXPECT_TRUE(fs::exists(out / "view.html"));
  fs::remove_all(out);
}

// flexsim kernels: a catalogue scene needs nothing built; one beyond the catalogue with building
// off (FLEXSIM_KERNELS_ON_DEMAND=0) is an error of its modes key with the remedy, exit 2; list and
// clear on a cache folder (kernels_ondemand builds and loads real entries).
TEST(Cli, KernelsBuildListAndClear) {
  const fs::path cache = fresh_dir("kernel_cache");
  setenv("FLEXSIM_KERNEL_CACHE", cache.c_str(), 1);
  Result r = run("kernels build " + scene("case1.yaml"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("platform_s1_r0: in the catalogue"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
  const fs::path six = fresh_dir("six_modes.yaml");
  std::ofstream(six) << "environment: {type: ground, gravity: none}\nunits:\n"
                        "  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n    alpha: {initial_deg: 0, mode: locked}\n"
                        "    modes: 6\n";
  setenv("FLEXSIM_KERNELS_ON_DEMAND", "0", 1);
  r = run("kernels build " + six.string());
  unsetenv("FLEXSIM_KERNELS_ON_DEMAND");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(six.string() + ":5: units[0].modes: unit_s6_r0_fixed is not in the catalogue"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("FLEXSIM_KERNELS_ON_DEMAND=0 keeps it from being built: unset it"), std::string::npos) << r.err;
  fs::create_directories(cache / "unit_s9_r0_fixed-0123456789abcdef");   // an entry of another build
  r = run("kernels list");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(cache.string() + ": 1 entries"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unit_s9_r0_fixed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("built for another generator, header or compiler"), std::string::npos) << r.out;
  r = run("kernels clear");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("1 entries removed"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(cache / "unit_s9_r0_fixed-0123456789abcdef"));
  EXPECT_EQ(run("kernels frobnicate").code, 2);
  r = run("kernels");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("flexsim: no action (list, build SCENE or clear)"), std::string::npos) << r.err;
  unsetenv("FLEXSIM_KERNEL_CACHE");
  fs::remove_all(cache);
  fs::remove(six);
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate " + scene("case1.yaml")).code, 2);
  EXPECT_EQ(run("run " + scene("case1.yaml")).code, 2);   // no --out
  EXPECT_EQ(run("run " + scene("case1.yaml") + " --out /tmp/x --rtol -1").code, 2);
  EXPECT_EQ(run("check /nonexistent/scene.yaml").code, 2);
}

// Issue 23: a command-line error is one line: the reason, "did you mean" when an option, a command
// or an integrator name is close to one (as a scene's keys have), and where the usage is, which is
// printed only with --help.
TEST(Cli, CommandLineErrorsAreOneLineWithTheNearestName) {
  const std::string sc = scene("case1.yaml"), out = fresh_dir("usage").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run " + sc + " --out " + out + " --rtl 1e-6", "flexsim: unknown option --rtl for run (did you mean `--rtol`?)"},
      {"rnu " + sc, "flexsim: unknown command `rnu` (did you mean `run`?)"},
      {"run " + sc + " --out " + out + " --integrator bfd",
       "--integrator: unknown integrator `bfd` (did you mean `bdf`?)"},
      {"wp " + sc + " --out " + out + " --methods bdf,adasm",
       "--methods: unknown integrator `adasm` (did you mean `adams`?)"},
      {"wp " + sc + " --out " + out + " --points rk88:1e-6",
       "--points: unknown integrator `rk88` (did you mean `rk8`?)"},
      {"run " + sc + " --out " + out + " --rtol -1",
       "flexsim: --rtol must be in (0, 0.1] (flexsim run --help: the usage)"},
      {"run " + sc + " --out " + out + " --zzz",
       "flexsim: unknown option --zzz for run (flexsim run --help: the usage)"},
  };
  for (const auto& [args, says] : cases) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.find("usage"), r.err.rfind("usage")) << r.err;   // the pointer to it, not the usage
  }
  EXPECT_FALSE(fs::exists(out));
  const Result help = run("run --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage:\n  flexsim run"), std::string::npos) << help.out;
}

// Issue 23: the defaults `wp --help` states are the study's own (WorkPrecisionOptions,
// kReferenceRhoStep), read back from the help's text.
TEST(Cli, WpHelpStatesTheStudysOwnDefaults) {
  const Result r = run("wp --help");
  ASSERT_EQ(r.code, 0);
  const auto default_of = [&](const std::string& flag) {
    const std::size_t at = r.out.find("      " + flag + " "), d = r.out.find("(default: ", at);
    EXPECT_NE(at, std::string::npos) << flag;
    EXPECT_LT(d, r.out.find('\n', at)) << flag;
    const std::size_t b = d + 10;
    return r.out.substr(b, r.out.find_first_of(") ", b) - b);
  };
  const flexsim::WorkPrecisionOptions code;
  std::vector<flexsim::Method> methods;
  std::stringstream ms(default_of("--methods"));
  for (std::string m; std::getline(ms, m, ',');) {
    flexsim::Method x;
    EXPECT_TRUE(flexsim::method_from_name(m, &x)) << m;
    methods.push_back(x);
  }
  EXPECT_EQ(methods, code.methods);
  std::vector<double> rtols;
  std::stringstream rs(default_of("--rtols"));
  for (std::string x; std::getline(rs, x, ',');) {
    char* end = nullptr;
    rtols.push_back(std::strtod(x.c_str(), &end));
    EXPECT_EQ(*end, '\0') << x;
  }
  EXPECT_EQ(rtols, code.rtols);
  EXPECT_EQ(std::strtod(default_of("--ref-step").c_str(), nullptr), flexsim::kReferenceRhoStep);
}

}   // namespace

// A spatial scene: `check` says it is valid and what runs it, `accel` prints q'' at t = 0, which
// the dense long-double solve of the same scene gives independently (the peers' chain of issue 25:
// every joint actuated by its torque, nothing specified); linearize writes its linear model.
TEST(Cli, SpatialSceneChecksAccelsAndLinearizes) {
  const std::string path = scene("spatial/peers_chain_10.yaml");
  Result r = run("check " + path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(path + ": ok (spatial, 10 units, 10 coordinates: 10 integrated, 0 specified)"),
            std::string::npos)
      << r.out;
  r = run("accel " + path);
  ASSERT_EQ(r.code, 0) << r.err;
  const flexsim::Scene sc = flexsim::load_scene(path);
  const flexsim::spatial::Model m = flexsim::spatial::Model::build(sc.system);
  std::vector<double> q(m.n), qd(m.n), Q(m.n, 0.0);
  for (int i = 0; i < m.n; ++i) q[i] = m.coords[i].initial, qd[i] = m.coords[i].rate, Q[i] = m.coords[i].force;
  std::vector<long double> qdd(m.n);
  flexsim::spatial::dense_forward_dynamics(m, q.data(), qd.data(), Q.data(), nullptr, qdd.data(), nullptr);
  long double largest = 0;
  for (long double v : qdd) largest = std::max(largest, std::fabs(v));
  std::istringstream lines(r.out);
  std::string name, unit;
  double v = 0;
  int k = 0;
  while (lines >> name >> v >> unit) {
    ASSERT_LT(k, m.n);
    EXPECT_EQ(name, m.coords[k].name);
    EXPECT_EQ(unit, "rad/s^2");
    // printed to 12 digits (%.12g): 1e-11 of the largest, the recursion's round-off far below
    EXPECT_NEAR(v, static_cast<double>(qdd[k]), 1e-11 * static_cast<double>(largest)) << name;
    ++k;
  }
  EXPECT_EQ(k, m.n) << r.out;
  // linearize and modes run it on the spatial plant (modes_test checks their numbers): the ten
  // actuated joints are the inputs, their angles and rates the states
  const fs::path out = fresh_dir("spatial_linearize");
  r = run("linearize " + path + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"A.csv", "B.csv", "C.csv", "D.csv"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  const Json names = Json::parse(read_text(out / "names.json"));
  EXPECT_EQ(names["states"].size(), 20u);
  EXPECT_EQ(names["inputs"].size(), 10u);
  EXPECT_EQ(names["outputs"][0], flexsim::OutputRows(m).columns()[1]);   // the spatial rows, t left out
  r = run("modes " + path + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Json::parse(r.out)["modes"].is_array()) << r.out;
}

// flexsim wp of a spatial scene (issue 25's runs list): the free arm, its output every 5 s over 60 s,
// against rk8 at a fixed 10 ms (the default step from the spectral radius, 0.83 s, leaves the
// references 2e-3 apart across the ramps: the pair's gap, printed, says so): wp.csv and wp.json
// written, the platform's attitude monitored, and the error falling with the tolerance.
TEST(Cli, WorkPrecisionOfASpatialScene) {
  const fs::path dir = fresh_dir("spatial_wp");
  fs::create_directories(dir);
  std::string text = read_text(scene("spatial/free_arm_3.yaml"));
  const std::string dt = "output_dt: 0.1";
  ASSERT_NE(text.find(dt), std::string::npos);
  text.replace(text.find(dt), dt.size(), "output_dt: 5");
  const fs::path sc = dir / "free_arm_3.yaml";
  std::ofstream(sc) << text;
  const Result r = run("wp " + sc.string() + " --out " + (dir / "wp").string() +
                       " --t-end 60 --ref-step 0.01 --points dopri5:1e-3,dopri5:1e-6,dopri5:1e-9");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = Json::parse(read_text(dir / "wp" / "wp.json"));
  // the attitude and every unit's tip deflections (written, zero, for a rigid unit as in planar runs)
  EXPECT_EQ(j["monitored"], Json({"pitch_deg", "roll_deg", "yaw_deg", "tip_defl_1", "tip_defl_w_1", "tip_defl_2",
                                  "tip_defl_w_2", "tip_defl_3", "tip_defl_w_3"}));
  EXPECT_LT(j["reference_gap_traj"].get<double>(), 1e-10);
  const std::vector<std::string> header = csv_header(dir / "wp" / "wp.csv");
  const auto col = std::find(header.begin(), header.end(), "err_traj") - header.begin();
  std::ifstream in(dir / "wp" / "wp.csv");
  std::string line;
  std::getline(in, line);
  std::vector<double> err;   // the accuracy column, one row a tolerance
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (long c = 0; c <= col; ++c) std::getline(row, cell, ',');
    err.push_back(std::stod(cell));
  }
  ASSERT_EQ(err.size(), 3u);
  EXPECT_LT(err[1], 0.1 * err[0]);
  EXPECT_LT(err[2], 0.1 * err[1]);
  EXPECT_LT(err[2], 1e-5);
}

// flexsim modes reports what the linearization has (issue 26): a rigid platform at pitch -88 deg,
// near the along-track position, is not at an equilibrium and grows: the table lists its real
// roots with GROWING and says the state is not an equilibrium; --json has the fields.
TEST(Cli, ModesSaysGrowingRootsAndANonEquilibrium) {
  const fs::path dir = fresh_dir("modes_88");
  fs::create_directories(dir);
  const fs::path sc = dir / "tilted.yaml";
  std::ofstream(sc) << "name: tilted\nenvironment: {type: orbit}\nplatform:\n  mass: 120000\n  length: 120\n"
                       "  EI: 5.5e8\n  modes: 0\n  pitch: {initial_deg: -88, mode: free}\n";
  Result r = run("modes " + sc.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("real  GROWING  pitch               pitch libration (1.00)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the initial state is NOT an equilibrium: acceleration residual"), std::string::npos) << r.out;
  r = run("modes " + sc.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["equilibrium"], false);
  EXPECT_GT(j["equilibrium_residual"].get<double>(), 1);
  EXPECT_EQ(j["residual_coordinate"], "pitch");
  ASSERT_EQ(j["modes"].size(), 2u);
  int growing = 0;
  for (const Json& m : j["modes"]) {
    EXPECT_EQ(m["root"], "real");
    EXPECT_EQ(m["omega_rad_s"], 0.0);
    EXPECT_TRUE(m["period_s"].is_null());
    EXPECT_EQ(std::fabs(m["damping_ratio"].get<double>()), 1.0);
    EXPECT_EQ(m["label"], "pitch");
    EXPECT_EQ(m["unstable"].get<bool>(), m["real_part_1_s"].get<double>() > 0);
    growing += m["unstable"].get<bool>();
  }
  EXPECT_EQ(growing, 1);
}

// ---- spatial runs (issue 25): flexsim run of a spatial scene ----------------------------------

// The free 3-unit arm (mixed axes, a ramp, a driven torque, no dissipation) through flexsim run:
// SPATIAL.md S6's columns (those of OutputRows(spatial::Model)), H about the mass centre constant
// to 1e-10 of |H| over the whole 100 s (issue 25's bound) with the scene's dopri5 at rtol 1e-12
// (3.4e-12; bdf keeps it to 1.9e-9 only, adams to 1.3e-9: the multistep methods' global error at
// that rtol, docs/spatial.md), run.json's validity checks (none: its units and platform rigid, no limits), state.txt, and
// its geometry with three coordinates a point (SpatialRunsGeometryIsTheReferencesKinematics).
TEST(Cli, SpatialRunKeepsTheAngularMomentumOfTheFreeArm) {
  const std::string path = scene("spatial/free_arm_3.yaml");
  const fs::path out = fresh_dir("spatial_free_arm");
  const Result r = run("run " + path + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const flexsim::spatial::Model m = flexsim::spatial::Model::build(flexsim::load_scene(path).system);
  EXPECT_EQ(csv_header(out / "timeseries.csv"), flexsim::OutputRows(m).columns());
  auto cols = read_csv(out / "timeseries.csv");
  ASSERT_EQ(cols["t"].size(), 1001u);
  const std::array<const char*, 3> h = {"H_x", "H_y", "H_z"};
  double norm = 0;
  for (const char* c : h) norm += cols[c][0] * cols[c][0];
  norm = std::sqrt(norm);
  ASSERT_GT(norm, 0);
  for (const char* c : h) {
    double drift = 0;
    for (double v : cols[c]) drift = std::max(drift, std::fabs(v - cols[c][0]));
    EXPECT_LE(drift, 1e-10 * norm) << c;
  }
  EXPECT_GT(max_abs(cols["roll_deg"]), 0);   // out of the plane
  const Json j = Json::parse(read_text(out / "run.json"));
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["coordinates"], m.n);
  EXPECT_EQ(j["validity_checks"], Json::array());
  EXPECT_TRUE(fs::exists(out / "state.txt"));
  EXPECT_EQ(Json::parse(read_text(out / "geometry.json"))["dims"], 3);
  fs::remove_all(out);
}

// --from continues a spatial run: its rows to the split are the first run's text, the rest those
// of one straight run to the restart's tolerance (lifecycle_test's SplitRun: bdf, 500 rtol of
// the column's scale; energy_residual is itself an error), and a state of another system (a
// payload 1 kg heavier) is refused by its digest.
TEST(Cli, SpatialRunContinuesFromItsState) {
  const std::string path = scene("spatial/free_arm_3.yaml");
  const fs::path a = fresh_dir("spatial_half_a"), b = fresh_dir("spatial_half_b"), w = fresh_dir("spatial_whole");
  ASSERT_EQ(run("run " + path + " --out " + a.string() + " --t-end 5").code, 0);
  Result r = run("run " + path + " --from " + a.string() + " --out " + b.string() + " --t-end 10");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run("run " + path + " --out " + w.string() + " --t-end 10").code, 0);
  auto split = read_csv(b / "timeseries.csv"), whole = read_csv(w / "timeseries.csv"),
       first = read_csv(a / "timeseries.csv");
  ASSERT_EQ(split["t"].size(), whole["t"].size());
  const double bound = 500 * 1e-12;   // the scene's rtol
  for (const auto& [name, ref] : whole) {
    if (name == "energy_residual") continue;
    const double scale = std::max(max_abs(ref), 1e-300);
    for (std::size_t i = 0; i < ref.size(); ++i) {
      ASSERT_EQ(std::isnan(split[name][i]), std::isnan(ref[i])) << name << " row " << i;
      if (std::isnan(ref[i])) continue;   // energy_var_pct where E0 = 0
      if (i < first["t"].size()) {
        ASSERT_EQ(split[name][i], first[name][i]) << name << " row " << i;
      }
      EXPECT_LE(std::fabs(split[name][i] - ref[i]), bound * scale) << name << " at t = " << whole["t"][i];
    }
  }
  EXPECT_EQ(Json::parse(read_text(b / "run.json"))["resumed_from"]["folder"], a.string());
  // another system: the state's digest refuses it, nothing written
  std::string text = read_text(path);
  const std::string payload = "payload: {mass: 30,";
  ASSERT_NE(text.find(payload), std::string::npos);
  text.replace(text.find(payload), payload.size(), "payload: {mass: 31,");
  const fs::path other =
      fs::temp_directory_path() / ("flexsim_cli_spatial_other_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(other) << text;
  const fs::path c = fresh_dir("spatial_other");
  r = run("run " + other.string() + " --from " + a.string() + " --out " + c.string() + " --t-end 10");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("digest"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(c));
  for (const fs::path& d : {a, b, w, c, other}) fs::remove_all(d);
}

// --error-estimate on a spatial run: the second run on the same spatial model, lockstep over
// every row, its estimate in run.json (well below the 1 % warning at rtol 1e-12).
TEST(Cli, SpatialRunWritesItsErrorEstimate) {
  const std::string path = scene("spatial/free_arm_3.yaml");
  const fs::path out = fresh_dir("spatial_estimate");
  const Result r = run("run " + path + " --out " + out.string() + " --t-end 2 --error-estimate");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json e = Json::parse(read_text(out / "run.json"))["error_estimate"];
  ASSERT_TRUE(e.is_object()) << e.dump();
  EXPECT_EQ(e["status"], "completed");
  EXPECT_EQ(e["rows_compared"], 21);
  EXPECT_GT(e["largest_relative_difference"].get<double>(), 0);
  EXPECT_LT(e["largest_relative_difference"].get<double>(), 1e-6);
  EXPECT_NE(r.err.find("error estimate: "), std::string::npos) << r.err;
  fs::remove_all(out);
}

// ---- a spatial run's geometry (issue 25): geometry.bin with three coordinates a point ----------

namespace {

/// geometry.bin's float32 values
std::vector<float> read_floats(const fs::path& p) {
  const std::string bytes = read_text(p);
  std::vector<float> v(bytes.size() / sizeof(float));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(float));
  return v;
}

/// What the reference's mass elements (spatial/reference.cpp, in its order: the platform's line
/// mass, hub and base, then per unit its joint mass, rotor, slewing line mass, [deployable line
/// mass], [payload]) say member `name`'s point j of `points` is: the element's mass centre x, a
/// line mass's material from x - half to x + half.
Eigen::Vector3d reference_point(const flexsim::spatial::Model& m,
                                const std::vector<flexsim::spatial::reference::Mass>& e, const std::string& name, int j,
                                int points) {
  std::map<std::string, std::size_t> at;
  std::size_t i = 0;
  if (m.free_root) at["platform"] = 0, at["base"] = 2, i = 3;
  for (std::size_t u = 0; u < m.desc.units.size(); ++u, i += 3) {
    const std::string num = std::to_string(u + 1);
    at["joint_" + num] = i, at["slewing_" + num] = i + 2;   // i + 1: the rotor, at the joint
    if (m.desc.units[u].deployable) at["deployable_" + num] = i + 3, ++i;
    if (m.desc.units[u].payload) at["payload_" + num] = i + 3, ++i;
  }
  const flexsim::spatial::reference::Mass& el = e.at(at.at(name));
  const double f = points > 1 ? 2.0 * j / (points - 1) - 1 : 0;   // -1 .. 1 along a line mass
  return (el.x + f * el.half).cast<double>();
}

/// Every point of a spatial run's geometry.bin (run with --full) against the reference's
/// kinematics at the CSV's q of its row: relative to D_1, turned by -theta in lvlh; float32,
/// so to 1e-6 of the system's size; the deflections of rigid units exactly 0.  Returns the
/// number of values compared.
long expect_geometry_is_the_references(const std::string& path, const fs::path& out) {
  const flexsim::spatial::Model m = flexsim::spatial::Model::build(flexsim::load_scene(path).system);
  const Json head = Json::parse(read_text(out / "geometry.json"));
  EXPECT_EQ(head["dims"], 3);
  EXPECT_EQ(head["values_per_point"], Json({"x0", "y0", "z0", "dx", "dy", "dz"}));
  const int points = head["points"];
  EXPECT_EQ(head["frame_bytes"], 24 * points);
  const std::vector<float> g = read_floats(out / "geometry.bin");
  auto c = read_csv(out / "timeseries.csv");
  const std::size_t rows = c["t"].size();
  EXPECT_EQ(g.size(), rows * 6 * points);
  EXPECT_EQ(head["frames"], rows);
  const bool lvlh = head["frame"] == "lvlh";
  EXPECT_EQ(lvlh, m.orbit && head["frame"] != "inertial");
  long compared = 0;
  for (std::size_t r = 0; r < rows && g.size() == rows * 6 * points; r += 7) {
    std::vector<double> q(m.n), qd(m.n);
    for (int i = 0; i < m.n; ++i) q[i] = c["q_" + m.coords[i].name][r], qd[i] = c["qd_" + m.coords[i].name][r];
    const auto e = flexsim::spatial::reference::masses(m, q.data(), qd.data(), nullptr, false);
    const Eigen::Vector3d D1 = m.free_root ? Eigen::Vector3d(e[0].x.cast<double>()) : Eigen::Vector3d::Zero();
    const Eigen::Matrix3d T =
        lvlh ? Eigen::AngleAxisd(-q[1], Eigen::Vector3d::UnitZ()).toRotationMatrix() : Eigen::Matrix3d::Identity();
    double size = 0;
    std::vector<Eigen::Vector3d> want;
    for (const Json& mb : head["members"]) {
      for (int j = 0; j < mb["points"].get<int>(); ++j) {
        want.push_back(T * (reference_point(m, e, mb["name"], j, mb["points"]) - D1));
        size = std::max(size, want.back().norm());
      }
    }
    EXPECT_EQ(static_cast<int>(want.size()), points);
    for (int p = 0; p < points && p < static_cast<int>(want.size()); ++p) {
      const float* v = &g[(r * points + p) * 6];
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(v[k], want[p][k], 1e-6 * size) << path << " row " << r << " point " << p << " axis " << k;
        EXPECT_EQ(v[3 + k], 0.0f) << "a rigid unit's deflection, point " << p;
        compared += 2;
      }
    }
  }
  return compared;
}

}   // namespace

// A spatial run's geometry.bin (dims 3, geometry.json's layout) holds every member's points as the
// reference's independent long-double kinematics places its mass elements at the rows' q: the free
// arm (a telescopic unit, an oblique axis, a payload), the orbit's arm in lvlh and --frame inertial,
// the ground arm (a flexible joint).  The members are the planar model's rule.
TEST(Cli, SpatialRunsGeometryIsTheReferencesKinematics) {
  const fs::path out = fresh_dir("spatial_geometry");
  for (const auto& [name, options] : std::vector<std::pair<std::string, std::string>>{
           {"spatial/free_arm_3.yaml", "--t-end 30"},
           {"spatial/orbit_platform_arm.yaml", "--t-end 40"},
           {"spatial/orbit_platform_arm.yaml", "--t-end 40 --frame inertial"},
           {"spatial/ground_arm_gravity.yaml", "--t-end 8"}}) {
    const std::string path = scene(name);
    const Result r = run("run " + path + " --out " + out.string() + " --force --full --geometry-points 5 " + options);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_GT(expect_geometry_is_the_references(path, out), 100) << name;
  }
  const Json head = Json::parse(read_text(out / "geometry.json"));   // the ground arm's
  std::vector<std::string> names;
  for (const Json& mb : head["members"]) names.push_back(mb["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"joint_1", "slewing_1", "joint_2", "slewing_2", "payload_2"}));
  EXPECT_EQ(head["environment"], "ground");
  EXPECT_EQ(head["frame"], "inertial");
  fs::remove_all(out);
}

// A planar scene written as spatial (every axis z; in orbit roll and yaw locked) writes the planar run's
// geometry: x, y of every point to float round-off (both runs' doubles agree to far below a
// float's step at these metres: spatial_plant_test's 1e-8 of their ranges), z and every
// deflection exactly 0; in orbit in lvlh and inertial, and on the ground.
TEST(Cli, PlanarSceneAsSpatialWritesThePlanarGeometry) {
  const fs::path dir = fresh_dir("planar_as_spatial");
  fs::create_directories(dir);
  const std::string orbit =
      "name: planar_as_spatial\n"
      "environment: {type: orbit, altitude: 400e3, gravity: gradient}\n"
      "platform: {mass: 2000, length: 10, EI: 5.5e8, modes: 0, pitch: {initial_deg: 2}@}\n"
      "base: {mass: 50, s: {initial: 3, mode: locked}}\n"
      "units:\n"
      "  - joint: {mass: 20, rotor_inertia: 10}\n"
      "    slewing: {mass: 200, length: 7.5, EI: 5.5e5}\n"
      "    deployable: {mass: 100, length: 5, EI: 5.5e5}\n"
      "    modes: 0\n"
      "    payload: {mass: 30, inertia: 2}\n"
      "    alpha: {initial_deg: 10, mode: ramps, ramps: [[1, 10, 45]]}\n"
      "    length: {initial: 9, mode: ramps, ramps: [[2, 10, 2]]}\n"
      "simulation: {t_end: 15, output_dt: 0.5, integrator: bdf, rtol: 1e-10}\n";
  std::string ground = read_text(scene("spatial/slew_30s_rigid.yaml"));
  ground.erase(ground.find("model: spatial\n"), 15);
  for (const auto& [text, options] : std::vector<std::pair<std::string, std::string>>{
           {orbit, ""}, {orbit, " --frame inertial"}, {ground, " --t-end 5"}}) {
    // the spatial platform's roll and yaw locked (free, they would need a hub, which the planar model has not)
    std::string planar = text, spatial = text;
    if (const auto at = text.find('@'); at != std::string::npos) {
      planar.erase(at, 1);
      spatial.replace(at, 1, ", roll: {mode: locked}, yaw: {mode: locked}");
    }
    std::ofstream(dir / "planar.yaml") << planar;
    std::ofstream(dir / "spatial.yaml") << "model: spatial\n" << spatial;
    for (const char* kind : {"planar", "spatial"}) {
      const Result r = run("run " + (dir / (std::string(kind) + ".yaml")).string() + " --force --out " +
                           (dir / kind).string() + options);
      ASSERT_EQ(r.code, 0) << kind << ": " << r.err;
    }
    const Json hp = Json::parse(read_text(dir / "planar" / "geometry.json"));
    const Json hs = Json::parse(read_text(dir / "spatial" / "geometry.json"));
    EXPECT_EQ(hs["members"], hp["members"]);
    EXPECT_EQ(hs["frame"], hp["frame"]);
    EXPECT_EQ(hs["environment"], hp["environment"]);
    EXPECT_FALSE(hp.contains("dims"));   // the planar header as before
    const std::vector<float> p = read_floats(dir / "planar" / "geometry.bin");
    const std::vector<float> s = read_floats(dir / "spatial" / "geometry.bin");
    ASSERT_EQ(p.size() / 4, s.size() / 6);
    ASSERT_GT(p.size(), 0u);
    for (std::size_t i = 0; i < p.size() / 4; ++i) {
      for (int k = 0; k < 2; ++k) {   // a float's step at the value, the doubles' difference far below
        EXPECT_NEAR(s[6 * i + k], p[4 * i + k], std::ldexp(std::fabs(p[4 * i + k]), -23) + 1e-7) << i << options;
        EXPECT_EQ(s[6 * i + 3 + k], 0.0f) << i;
        EXPECT_EQ(p[4 * i + 2 + k], 0.0f) << i;
      }
      EXPECT_EQ(s[6 * i + 2], 0.0f) << i;   // z
      EXPECT_EQ(s[6 * i + 5], 0.0f) << i;   // dz
    }
  }
  fs::remove_all(dir);
}

namespace {

// A ground arm of two flexible fixed-length units: v and w bending in 2 + 2 modes, twist and the
// foreshortening on the first, 1 + 1 + 1 modes and a payload on the second, every modal family
// moving from its initial values, modal dampers on the first; joint 1 slews by a ramp about z,
// joint 2 is free about y.
const char* const kFlexibleArm =
    "name: flexible_arm\n"
    "model: spatial\n"
    "environment: {type: ground, gravity: uniform, g: 9.81}\n"
    "units:\n"
    "  - joint: {axis: z, mass: 5, rotor_inertia: 2}\n"
    "    slewing: {mass: 20, length: 2, EI: 1e4, EI_w: 2e4, GJ: 5e3, torsional_inertia: 0.125, stiffening: true}\n"
    "    modes: 2\n"
    "    modes_w: 2\n"
    "    torsion_modes: 1\n"
    "    deflection: {initial: [0.05, 0.01]}\n"
    "    deflection_w: {initial: [0.03, -0.01], rate: [0.1, 0]}\n"
    "    twist: {initial: [0.02], rate: [0.3]}\n"
    "    modal_damping: [2, 1]\n"
    "    modal_damping_w: [3, 1]\n"
    "    alpha: {initial_deg: -60, mode: ramps, ramps: [[0.5, 2, 45]]}\n"
    "  - joint: {axis: y, mass: 2, rotor_inertia: 0.5}\n"
    "    slewing: {mass: 10, length: 1.5, EI: 5e3, GJ: 2e3, torsional_inertia: 0.05}\n"
    "    modes: 1\n"
    "    modes_w: 1\n"
    "    torsion_modes: 1\n"
    "    payload: {mass: 4, inertia: [0.02, 0.05, 0.05]}\n"
    "    alpha: {initial_deg: 30, mode: free}\n"
    "simulation: {t_end: 3, output_dt: 0.1, integrator: dopri5, rtol: 1e-10}\n";

/// Unit u's axis at xi (SPATIAL.md S3) from the reference's own shapes and Gauss points, in the
/// unit's frame: (x - c(x), v(x), w(x)), c = 1/2 int_0^x (v'^2 + w'^2) with stiffening.
Eigen::Vector3d reference_axis(const flexsim::spatial::Model& m, int u, const std::vector<double>& q, double xi) {
  namespace ref = flexsim::spatial::reference;
  const flexsim::spatial::Flex& f = m.flex[m.unit_flex[u]];
  const long double L = m.desc.units[u].slewing.L;
  auto bend = [&](int first, int n, long double x, int order) {
    long double s = 0;
    for (int j = 0; j < n; ++j) s += ref::clamped_free(j + 1, x, order) * q[first + j];
    return s;
  };
  long double c = 0;
  if (f.stiffening) {
    const ref::Quadrature& g = ref::gauss_legendre();
    for (std::size_t r = 0; r < g.x.size(); ++r) {
      const long double sv = bend(f.eta0, f.nv, g.x[r] * xi, 1) / L, sw = bend(f.eta0 + f.nv, f.nw, g.x[r] * xi, 1) / L;
      c += g.w[r] * xi * L * (sv * sv + sw * sw) / 2;
    }
  }
  return Eigen::Vector3d(double(xi * L - c), double(bend(f.eta0, f.nv, xi, 0)),
                         double(bend(f.eta0 + f.nv, f.nw, xi, 0)));
}

/// Unit u's frame (D_k, C_k) from the reference's mass elements: its joint's element is D_k, its
/// last Gauss element D_k + C_k (xi L, v, w) (without the foreshortening, which its pair holds)
/// with the unit's modal coordinates set to (0...), (1, 0...) and (0.., 1 (w's first), 0..) gives
/// C_k's columns.  Each unit needs v and w modes.
void reference_frame(const flexsim::spatial::Model& m, int u, std::vector<double> q, std::size_t joint,
                     Eigen::Vector3d& D, Eigen::Matrix3d& C) {
  namespace ref = flexsim::spatial::reference;
  const flexsim::spatial::Flex& f = m.flex[m.unit_flex[u]];
  const std::size_t last = joint + 2 + (ref::kGaussPoints - 1) * (f.nt > 0 ? 2 : 1);   // after the joint, rotor
  const long double xi = ref::gauss_legendre().x.back(), L = m.desc.units[u].slewing.L;
  const std::vector<double> rates(m.n, 0.0);
  auto element = [&](int set) -> Eigen::Vector3d {
    for (int i = 0; i < f.size(); ++i) q[f.eta0 + i] = i == set ? 1 : 0;
    std::vector<ref::Pair> pairs;   // a stiffened unit's, unused
    const auto e = ref::masses(m, q.data(), rates.data(), nullptr, false, nullptr, &pairs);
    D = e.at(joint).x.cast<double>();
    return Eigen::Vector3d(e.at(last).x.cast<double>()) - D;
  };
  C.col(0) = element(-1) / double(xi * L);
  C.col(1) = (element(0) - C.col(0) * double(xi * L)) / double(ref::clamped_free(1, xi, 0));
  C.col(2) = (element(f.nv) - C.col(0) * double(xi * L)) / double(ref::clamped_free(1, xi, 0));
}

}   // namespace

// A flexible spatial run's SPATIAL.md S6 columns and geometry: tip_defl_k and tip_defl_w_k are
// the sums of the unit's --full modal columns (phi_j(1) = 1), twist_deg_k tau(L) by the
// reference's twist shapes; geometry.bin's payload and last slewing point are x_e, y_e, z_e
// (float32), the first unit's end joint 2's point, every slewing point of both units is the reference's kinematics of the deflected
// axis (its frames from its mass elements, its own shapes and foreshortening) to 1e-6 of the
// arm's size, and dx, dy, dz the displacement from the points with the modal coordinates zeroed.
// Its energy balances: E (with the elastic energy) - E0 - W (with the modal dampers' power) to
// 1e3 rtol of E_ref, the planar energy tests' bound.
TEST(Cli, SpatialFlexibleRunsTipColumnsAndGeometry) {
  namespace ref = flexsim::spatial::reference;
  const fs::path dir = fresh_dir("spatial_flexible");
  fs::create_directories(dir);
  std::ofstream(dir / "arm.yaml") << kFlexibleArm;
  const Result r =
      run("run " + (dir / "arm.yaml").string() + " --out " + (dir / "out").string() + " --full --geometry-points 5");
  ASSERT_EQ(r.code, 0) << r.err;
  const flexsim::spatial::Model m =
      flexsim::spatial::Model::build(flexsim::load_scene((dir / "arm.yaml").string()).system);
  auto c = read_csv(dir / "out" / "timeseries.csv");
  const std::size_t rows = c["t"].size();
  ASSERT_EQ(rows, 31u);
  const double E_ref = Json::parse(read_text(dir / "out" / "run.json"))["energy_reference_J"];
  EXPECT_LE(max_abs(c["energy_residual"]), 1e3 * 1e-10 * E_ref);   // the scene's rtol
  for (int u = 0; u < 2; ++u) {
    const flexsim::spatial::Flex& f = m.flex[m.unit_flex[u]];
    const std::string num = std::to_string(u + 1);
    for (std::size_t i = 0; i < rows; ++i) {
      double v = 0, w = 0;
      long double tau = 0;
      for (int j = 0; j < f.nv; ++j) v += c["q_" + m.coords[f.eta0 + j].name][i];
      for (int j = 0; j < f.nw; ++j) w += c["q_" + m.coords[f.eta0 + f.nv + j].name][i];
      for (int j = 0; j < f.nt; ++j)
        tau += ref::twist_shape(j + 1, 1, 0) * c["q_" + m.coords[f.eta0 + f.nv + f.nw + j].name][i];
      EXPECT_NEAR(c["tip_defl_" + num][i], v, 1e-14) << num << " row " << i;
      EXPECT_NEAR(c["tip_defl_w_" + num][i], w, 1e-14) << num << " row " << i;
      EXPECT_NEAR(c["twist_deg_" + num][i], double(tau) * 180 / kPi, 1e-12) << num << " row " << i;
    }
    EXPECT_GT(max_abs(c["tip_defl_" + num]), 0.01);
    EXPECT_GT(max_abs(c["tip_defl_w_" + num]), 0.01);
    EXPECT_GT(max_abs(c["twist_deg_" + num]), 0.5);
  }
  const Json head = Json::parse(read_text(dir / "out" / "geometry.json"));
  std::map<std::string, std::pair<int, int>> at;   // name: offset, points
  for (const Json& mb : head["members"]) at[mb["name"]] = {mb["offset"], mb["points"]};
  ASSERT_EQ(at.size(), 5u);   // joint_1, slewing_1, joint_2, slewing_2, payload_2
  const int points = head["points"];
  const std::vector<float> g = read_floats(dir / "out" / "geometry.bin");
  ASSERT_EQ(g.size(), rows * 6 * points);
  auto at_row = [&](std::size_t row, int p) { return &g[(row * points + p) * 6]; };
  auto point = [&](std::size_t row, int p, int k) { return at_row(row, p)[k] + at_row(row, p)[3 + k]; };
  const double size = 3.5;   // the arm's reach, 2 + 1.5 m
  long compared = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    const double e[3] = {c["x_e"][i], c["y_e"][i], c["z_e"][i]};
    for (int k = 0; k < 3; ++k) {   // x0, dx and their sum rounded to float
      for (int p : {at["payload_2"].first, at["slewing_2"].first + 4}) {
        const double round_off =
            std::ldexp(std::fabs(at_row(i, p)[k]) + std::fabs(at_row(i, p)[3 + k]) + std::fabs(e[k]), -23);
        EXPECT_NEAR(point(i, p, k), e[k], round_off) << "row " << i << " point " << p;
      }
      // the stiffened unit's end (its c(L) by the geometry's quadrature) is joint 2 (the kernel's tip)
      const int end = at["slewing_1"].first + 4, joint2 = at["joint_2"].first;
      const double joint_2[3] = {c["joint_x_2"][i], c["joint_y_2"][i], c["joint_z_2"][i]};
      for (int p : {joint2, end}) {
        const double round_off =
            std::ldexp(std::fabs(at_row(i, p)[k]) + std::fabs(at_row(i, p)[3 + k]) + std::fabs(joint_2[k]), -23);
        EXPECT_NEAR(point(i, p, k), joint_2[k], round_off) << "row " << i << " point " << p;
      }
    }
    if (i % 5) continue;
    std::vector<double> q(m.n), q0(m.n);   // q0: the rigid configuration, every modal coordinate 0
    for (int n = 0; n < m.n; ++n) q[n] = c["q_" + m.coords[n].name][i];
    q0 = q;
    for (const flexsim::spatial::Flex& f : m.flex)
      for (int j = 0; j < f.size(); ++j) q0[f.eta0 + j] = 0;
    std::size_t joint =
        0;   // the reference's elements: per unit its joint, rotor, 24 Gauss points and rotary ones, tip, payload
    for (int u = 0; u < 2; ++u) {
      Eigen::Vector3d D, D0;
      Eigen::Matrix3d C, C0;
      reference_frame(m, u, q, joint, D, C);
      reference_frame(m, u, q0, joint, D0, C0);
      const flexsim::spatial::Flex& f = m.flex[m.unit_flex[u]];
      const auto [offset, n] = at["slewing_" + std::to_string(u + 1)];
      for (int p = 0; p < n; ++p) {
        const double xi = double(p) / (n - 1);
        const Eigen::Vector3d want = D + C * reference_axis(m, u, q, xi),
                              rigid = D0 + C0 * reference_axis(m, u, q0, xi);
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(point(i, offset + p, k), want[k], 1e-6 * size)
              << "unit " << u + 1 << " row " << i << " point " << p;
          EXPECT_NEAR(g[(i * points + offset + p) * 6 + 3 + k], want[k] - rigid[k], 1e-6 * size) << "unit " << u + 1;
          compared += 2;
        }
      }
      joint += 2 + ref::kGaussPoints * (f.nt > 0 ? 2 : 1) + 1 + (m.desc.units[u].payload ? 1 : 0);
    }
  }
  EXPECT_EQ(compared, 7 * 2 * 5 * 6);
  fs::remove_all(dir);
}

// A planar flexible scene written as spatial (one fixed-length unit of two modes on the ground,
// about z, slewed by a ramp from a bent start): the planar run's tip_defl_1 to 1e-8 of its range
// (each run's integration error at rtol 1e-12), tip_defl_w_1 and twist_deg_1 exactly 0, and the
// planar geometry: x, y and dx, dy of every point to a float's step (+1e-7 m, the existing
// planar-as-spatial bound), z and dz exactly 0.
TEST(Cli, PlanarFlexibleSceneAsSpatialWritesThePlanarTipAndGeometry) {
  const fs::path dir = fresh_dir("planar_flexible_as_spatial");
  fs::create_directories(dir);
  const std::string scene_text =
      "name: planar_flexible_as_spatial\n"
      "environment: {type: ground, gravity: none}\n"
      "units:\n"
      "  - joint: {mass: 5, rotor_inertia: 2}\n"
      "    slewing: {mass: 20, length: 3, EI: 2e4}\n"
      "    modes: 2\n"
      "    deflection: {initial: [0.05, 0.005]}\n"
      "    payload: {mass: 2}\n"
      "    alpha: {initial_deg: 0, mode: ramps, ramps: [[0.5, 2, 60]]}\n"
      "simulation: {t_end: 4, output_dt: 0.05, integrator: dopri5, rtol: 1e-12}\n";
  std::ofstream(dir / "planar.yaml") << scene_text;
  std::ofstream(dir / "spatial.yaml") << "model: spatial\n" << scene_text;
  for (const char* kind : {"planar", "spatial"}) {
    const Result r = run("run " + (dir / (std::string(kind) + ".yaml")).string() + " --out " + (dir / kind).string() +
                         " --geometry-points 9");
    ASSERT_EQ(r.code, 0) << kind << ": " << r.err;
  }
  auto p = read_csv(dir / "planar" / "timeseries.csv"), s = read_csv(dir / "spatial" / "timeseries.csv");
  ASSERT_EQ(p["t"].size(), s["t"].size());
  const std::vector<double>& tip = p["tip_defl_1"];
  const double range = *std::max_element(tip.begin(), tip.end()) - *std::min_element(tip.begin(), tip.end());
  EXPECT_GT(range, 0.05);
  for (std::size_t i = 0; i < tip.size(); ++i) {
    EXPECT_NEAR(s["tip_defl_1"][i], tip[i], 1e-8 * range) << "row " << i;
    EXPECT_EQ(s["tip_defl_w_1"][i], 0) << "row " << i;
    EXPECT_EQ(s["twist_deg_1"][i], 0) << "row " << i;
  }
  const Json hp = Json::parse(read_text(dir / "planar" / "geometry.json"));
  const Json hs = Json::parse(read_text(dir / "spatial" / "geometry.json"));
  EXPECT_EQ(hs["members"], hp["members"]);
  const std::vector<float> gp = read_floats(dir / "planar" / "geometry.bin");
  const std::vector<float> gs = read_floats(dir / "spatial" / "geometry.bin");
  ASSERT_EQ(gp.size() / 4, gs.size() / 6);
  ASSERT_GT(gp.size(), 0u);
  float deflection = 0;
  for (std::size_t i = 0; i < gp.size() / 4; ++i) {
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(gs[6 * i + k], gp[4 * i + k], std::ldexp(std::fabs(gp[4 * i + k]), -23) + 1e-7) << i;
      EXPECT_NEAR(gs[6 * i + 3 + k], gp[4 * i + 2 + k], std::ldexp(std::fabs(gp[4 * i + 2 + k]), -23) + 1e-7) << i;
      deflection = std::max(deflection, std::fabs(gp[4 * i + 2 + k]));
    }
    EXPECT_EQ(gs[6 * i + 2], 0.0f) << i;   // z
    EXPECT_EQ(gs[6 * i + 5], 0.0f) << i;   // dz
  }
  EXPECT_GT(deflection, 0.01f);
  fs::remove_all(dir);
}

// --geometry-points on a spatial run as on a planar one: 0 writes none, a count it cannot take
// is refused by the option (exit 2, nothing written), a scene's output.geometry_points is its
// default; flexsim view writes the 3D page of the run (tests/viewer3d_test.py draws it in a browser).
TEST(Cli, SpatialRunsGeometryPointsAndTheViewersPage) {
  const std::string path = scene("spatial/ground_arm_gravity.yaml");
  const fs::path out = fresh_dir("spatial_geometry_points");
  for (const char* bad : {"1", "-2", "2.5", "1001"}) {
    const Result r = run("run " + path + " --out " + out.string() + " --geometry-points " + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find("--geometry-points must be 0 (none) or an integer in 2..1000"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
  Result r = run("run " + path + " --out " + out.string() + " --t-end 1 --geometry-points 0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "geometry.bin"));
  EXPECT_FALSE(fs::exists(out / "geometry.json"));
  r = run("run " + path + " --out " + out.string() + " --t-end 1 --force");   // the scene's default, 16
  ASSERT_EQ(r.code, 0) << r.err;
  const Json head = Json::parse(read_text(out / "geometry.json"));
  EXPECT_EQ(head["beam_points"], flexsim::OutputSettings{}.geometry_points);
  EXPECT_EQ(fs::file_size(out / "geometry.bin"),
            head["frames"].get<std::size_t>() * head["frame_bytes"].get<std::size_t>());
  r = run("view " + out.string());   // the 3D page (tests/viewer3d_test.py draws it in a browser)
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read_text(out / "view.html").find("\"dims\": 3"), std::string::npos);
  fs::remove_all(out);
}

// linearize --closed-loop: the plant with the scene's controller acting (docs/control.md), a
// model other than the open loop's; modes --closed-loop its roots; refused without a control
// section (exit 2, nothing written).  A run with control.vibration writes vibration.json, K one
// row an input, and run.json's control.vibration.
TEST(Cli, ClosedLoopLinearModelAndVibrationDesign) {
  const std::string rigid = kSrc + "/tests/scenes/vibration/fig8_rigid.yaml";
  const fs::path open = fresh_dir("lin_open"), closed = fresh_dir("lin_closed");
  ASSERT_EQ(run("linearize " + rigid + " --out " + open.string()).code, 0);
  Result r = run("linearize " + rigid + " --closed-loop --out " + closed.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(read_text(open / "A.csv"), read_text(closed / "A.csv"));
  const Json on = Json::parse(read_text(open / "names.json")), cn = Json::parse(read_text(closed / "names.json"));
  EXPECT_EQ(on["states"], cn["states"]);   // the same states about the same point, f0 the controller's
  EXPECT_EQ(on["x0"], cn["x0"]);
  EXPECT_NE(on["f0"], cn["f0"]);
  r = run("modes " + rigid + " --closed-loop");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("-0.26253"), std::string::npos) << r.out;   // -omega, omega = 5.8335 / 22.22 s
  const fs::path none = fresh_dir("lin_none");
  r = run("linearize " + scene("case1.yaml") + " --closed-loop --out " + none.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--closed-loop needs a scene with a control section"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(none));
  const fs::path out = fresh_dir("vibration");
  r = run("run " + kSrc + "/tests/scenes/vibration/fig8_after.yaml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const Json v = Json::parse(read_text(out / "vibration.json"));
  EXPECT_EQ(v["K"].size(), 3u);   // pitch, alpha_1, length_1
  EXPECT_EQ(v["K"][0].size(), v["states"].size());
  const Json run_json = Json::parse(read_text(out / "run.json"));
  EXPECT_EQ(run_json["control"]["vibration"]["lightly_damped_elastic_modes"], v["lightly_damped_elastic_modes"]);
  for (const fs::path& d : {open, closed, out}) fs::remove_all(d);
}

// The summary's "-> DIR (files)" lists what the folder holds, no more and no less (run_folder_files,
// the folder rule's list): vibration.json with control.vibration (the line left it out), no
// geometry files with --geometry-points 0.
TEST(Cli, TheSummaryListsTheFilesTheRunWrote) {
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"vibration", "/tests/scenes/vibration/fig8_after.yaml --t-end 0.2"},
      {"no_geometry", "/scenes/cantilever.yaml --t-end 0.2 --geometry-points 0"}};
  for (const auto& [name, args] : runs) {
    const fs::path out = fresh_dir("summary_" + name);
    const Result r = run("run " + kSrc + args + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string head = "-> " + out.string() + " (";
    const std::size_t at = r.err.find(head);
    ASSERT_NE(at, std::string::npos) << r.err;
    const std::size_t from = at + head.size();
    std::set<std::string> listed, held;
    std::stringstream items(r.err.substr(from, r.err.find(')', from) - from));
    for (std::string f; std::getline(items, f, ',');) listed.insert(f.substr(f.find_first_not_of(' ')));
    for (const auto& e : fs::directory_iterator(out)) held.insert(e.path().filename().string());
    EXPECT_EQ(listed, held) << r.err;
    EXPECT_EQ(held.count("vibration.json"), name == "vibration" ? 1u : 0u);
    EXPECT_EQ(held.count("geometry.bin"), name == "vibration" ? 1u : 0u);
    fs::remove_all(out);
  }
}

// A controller with both a shaper on `auto` and the LQR: the scene's check, `linearize
// --closed-loop` and the run build it alike (close_loop resolves auto as the run does; it used to
// build the controller from the unresolved shaper, refused "auto: not resolved").
TEST(Cli, AnAutoShaperBesideTheLqrIsBuiltByEveryPath) {
  const fs::path dir = fresh_dir("shaped_lqr");
  fs::create_directories(dir);
  const fs::path sc = dir / "slew.yaml";
  std::string text = read_text(kSrc + "/tests/scenes/shaping/slew.yaml");
  text.replace(text.find("  settling_time: 0.1\n"), 20,
               "  settling_time: 0.1\n  shaping: {type: zvd, mode: auto}\n  vibration: {type: lqr}\n");
  std::ofstream(sc) << text;
  Result r = run("check " + sc.string());
  EXPECT_EQ(r.code, 0) << r.err;
  r = run("linearize " + sc.string() + " --closed-loop --out " + (dir / "lin").string());
  EXPECT_EQ(r.code, 0) << r.err;
  r = run("run " + sc.string() + " --out " + (dir / "run").string() + " --t-end 0.5");
  EXPECT_EQ(r.code, 0) << r.err;
  fs::remove_all(dir);
}

// ---- a run folder whose files disagree (spfix) ---------------------------------------------------

// geometry.json's layout is checked against its dims: a header saying dims 3 over a planar frame's
// frame_bytes (16 a point), a spatial header without its dims (24 a point), a frame_bytes of
// another point count, members whose points are not the frame's: refused with the file, the
// key's line, the key and why, exit 2, no page (the page used to decode the frames as garbage).
TEST(Cli, ViewRefusesAGeometryHeaderThatDisagreesWithItsFrames) {
  const fs::path planar = fresh_dir("view_layout_planar"), spatial = fresh_dir("view_layout_spatial");
  ASSERT_EQ(run("run " + scene("case1.yaml") + " --out " + planar.string() + " --t-end 2").code, 0);
  ASSERT_EQ(run("run " + scene("spatial/ground_arm_gravity.yaml") + " --out " + spatial.string() + " --t-end 1").code,
            0);
  struct Damage {
    fs::path dir;
    const char* key;
    std::function<void(Json&)> edit;
  };
  const std::vector<Damage> damages = {
      {planar, "frame_bytes", [](Json& h) { h["dims"] = 3; }},
      {spatial, "frame_bytes",
       [](Json& h) {
         h.erase("dims");
         h.erase("values_per_point");
       }},
      {spatial, "frame_bytes", [](Json& h) { h["frame_bytes"] = 16 * h["points"].get<int>(); }},
      {spatial, "frame_bytes", [](Json& h) { h["points"] = h["points"].get<int>() + 1; }},
      {planar, "values_per_point", [](Json& h) { h["values_per_point"] = Json{"x0", "y0", "z0", "dx", "dy", "dz"}; }},
      {planar, "members", [](Json& h) { h["members"][0]["points"] = h["members"][0]["points"].get<int>() + 1; }},
  };
  for (const Damage& d : damages) {
    const std::string good = read_text(d.dir / "geometry.json");
    Json head = Json::parse(good);
    d.edit(head);
    const std::string bad = head.dump(2);
    std::ofstream(d.dir / "geometry.json") << bad;
    const long line = 1 + std::count(bad.begin(), bad.begin() + bad.find("\"" + std::string(d.key) + "\""), '\n');
    const Result r = run("view " + d.dir.string());
    EXPECT_EQ(r.code, 2) << d.key << ": " << r.err;
    const std::string want = (d.dir / "geometry.json").string() + ":" + std::to_string(line) + ": " + d.key + ": ";
    EXPECT_NE(r.err.find(want), std::string::npos) << want << "\n" << r.err;
    EXPECT_FALSE(fs::exists(d.dir / "view.html")) << r.err;
    std::ofstream(d.dir / "geometry.json") << good;
  }
  for (const fs::path& d : {planar, spatial}) {   // the undamaged folders
    EXPECT_EQ(run("view " + d.string()).code, 0);
    EXPECT_TRUE(fs::exists(d / "view.html"));
    fs::remove_all(d);
  }
}

// ---- flexsim view --follow: a reload reads the new frames, memory of the page's size (spfix) ----

namespace {

// A killed run's folder of `frames` frames of `points` points (planar), written without a run:
// run.json says running, the header counts none yet (its last checkpoint), the frames and rows
// in the .partial files, frame k's floats and row k's values made from k.
void synthetic_partial_run(const fs::path& d, long from, long frames, long points) {
  fs::create_directories(d);
  std::ofstream(d / "run.json") << R"({"status": "running", "scene_name": "synthetic", "integrator": "rk8"})";
  const Json head = {{"format", "flexsim-geometry 1"},
                     {"scene_name", "synthetic"},
                     {"values_per_point", {"x0", "y0", "dx", "dy"}},
                     {"points", points},
                     {"frame_bytes", 16 * points},
                     {"members", {{{"name", "u"}, {"offset", 0}, {"points", points}}}},
                     {"frames", 0},
                     {"times", Json::array()}};
  std::ofstream(d / "geometry.json") << head.dump(2);
  std::ofstream bin(d / "geometry.bin.partial", from == 0 ? std::ios::binary : std::ios::binary | std::ios::app);
  std::ofstream csv(d / "timeseries.csv.partial", from == 0 ? std::ios::out : std::ios::app);
  if (from == 0) csv << "t,k\n";
  for (long k = from; k < frames; ++k) {
    const std::vector<float> frame(static_cast<std::size_t>(4 * points), static_cast<float>(k));
    bin.write(reinterpret_cast<const char*>(frame.data()), static_cast<std::streamsize>(frame.size() * sizeof(float)));
    csv << 0.5 * k << "," << k << "\n";
  }
}

}   // namespace

// A reload of a partial run reads only what came after the last: read_run_files from the
// previous read's next gives the new frames and rows alone, and next is where the files end.
TEST(Cli, FollowersReloadReadsOnlyTheNewFrames) {
  const fs::path d = fresh_dir("follow_reads_new");
  synthetic_partial_run(d, 0, 10, 3);
  const flexsim::RunFiles a = flexsim::read_run_files(d.string(), flexsim::ReadFrom{});
  EXPECT_EQ(a.first, 0);
  EXPECT_EQ(a.frames, 10);
  EXPECT_EQ(a.next.frame, 10);
  EXPECT_EQ(a.next.csv_bytes, static_cast<long>(fs::file_size(d / "timeseries.csv.partial")));
  synthetic_partial_run(d, 10, 14, 3);
  const flexsim::RunFiles b = flexsim::read_run_files(d.string(), a.next);
  EXPECT_EQ(b.first, 10);
  EXPECT_EQ(b.frames, 14);
  ASSERT_EQ(b.rows.size(), 4u);
  EXPECT_EQ(b.rows[0], (std::vector<double>{5, 10}));
  EXPECT_EQ(b.geometry_bin.size(), 4u * 48);   // the 4 new frames, read alone
  EXPECT_EQ(b.next.csv_bytes, static_cast<long>(fs::file_size(d / "timeseries.csv.partial")));
  // files shorter than read before (the folder's run started again): read whole
  synthetic_partial_run(d, 0, 5, 3);
  const flexsim::RunFiles c = flexsim::read_run_files(d.string(), b.next);
  EXPECT_EQ(c.first, 0);
  EXPECT_EQ(c.frames, 5);
  fs::remove_all(d);
}

namespace {

/// `flexsim ARGS`'s exit code and its peak resident size (kB, wait4's)
std::pair<int, long> run_measured(
    const std::vector<std::string>& args, const std::function<void()>& meanwhile = [] {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(kBin.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    execv(kBin.c_str(), argv.data());
    _exit(127);
  }
  meanwhile();
  int status = 0;
  rusage use{};
  wait4(pid, &status, 0, &use);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, use.ru_maxrss};
}

/// The text of `"KEY": "..."` in a page
std::string field_of(const std::string& page, const std::string& key) {
  const std::size_t at = page.find("\"" + key + "\": \"") + key.size() + 5;
  return page.substr(at, page.find('"', at) - at);
}

}   // namespace

// A follower keeps the kept frames once, as the page's base64, and drops what it read: its peak
// resident size grows by less than 2.5 pages over a follow of 2 frames (the kept frames' base64,
// the page's text being written, half a page for the frames read), on a killed run of 24 MB of frames it follows over two reloads.
// (It used to hold the frames read, their copy, their base64, the page data twice, its text and
// the last page's data: over 5 pages.)  Its page's frames are those flexsim view writes.
TEST(Cli, FollowersMemoryIsOfThePagesSize) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer keeps freed blocks in its quarantine (256 MB by default) and adds shadow
  // memory: a resident size there is not the program's working set (267 MB over 32 MB pages)
  GTEST_SKIP() << "peak resident size is not the follower's own under AddressSanitizer";
#endif
  const fs::path d = fresh_dir("follow_memory");
  const fs::path live = d.string() + ".live.html", once = d.string() + ".once.html";
  synthetic_partial_run(d, 0, 2, 1000);   // the process's own size: a follow of 2 frames
  const long base_kb = run_measured({"view", "--follow", d.string(), "--out", live.string()}).second;
  synthetic_partial_run(d, 0, 1500, 1000);   // 1500 frames of 16 kB
  const auto [code, peak_kb] = run_measured({"view", "--follow", d.string(), "--out", live.string()});
  EXPECT_EQ(code, 1);   // its end: the run was killed (docs/outputs.md)
  ASSERT_EQ(run("view " + d.string() + " --out " + once.string()).code, 0);
  const std::string followed = read_text(live), page = read_text(once);
  EXPECT_NE(followed.find("following ended: run.json says running, but no process writes the run"), std::string::npos);
  EXPECT_EQ(field_of(followed, "geometry_b64"), field_of(page, "geometry_b64"));
  EXPECT_EQ(field_of(followed, "csv_b64"), field_of(page, "csv_b64"));
  const double page_mb = static_cast<double>(page.size()) / 1e6, grew_mb = (peak_kb - base_kb) * 1024 / 1e6;
  EXPECT_LT(grew_mb, 2.5 * page_mb) << "page " << page_mb << " MB";
  std::printf("follow of a %.1f MB page: peak resident %.1f MB over the process's %.1f MB\n", page_mb, grew_mb,
              base_kb * 1024 / 1e6);
  fs::remove_all(d);
  fs::remove(live), fs::remove(once);
}

// A followed run that grows between two reloads: the second reads the new frames alone and adds
// them to the kept ones; the page's frames and rows are then those of flexsim view's whole read,
// with --every 7 (kept frames 0, 7, 14, 21 and the last, 22; the first page's last was 9).
TEST(Cli, AFollowedPagesNewFramesAreThoseOfAWholeRead) {
  const fs::path d = fresh_dir("follow_grows");
  const fs::path live = d.string() + ".live.html", once = d.string() + ".once.html";
  synthetic_partial_run(d, 0, 10, 5);
  const int code = run_measured({"view", "--follow", d.string(), "--every", "7", "--out", live.string()}, [&] {
                     for (int i = 0; i < 100 && !fs::exists(live); ++i) usleep(20000);
                     synthetic_partial_run(d, 10, 23, 5);   // within the first poll's interval (2 s)
                   }).first;
  EXPECT_EQ(code, 1);   // killed: no process writes it
  ASSERT_EQ(run("view " + d.string() + " --every 7 --out " + once.string()).code, 0);
  const std::string followed = read_text(live), page = read_text(once);
  EXPECT_NE(page.find("\"rows\": 5"), std::string::npos);
  EXPECT_EQ(field_of(followed, "geometry_b64"), field_of(page, "geometry_b64"));
  EXPECT_EQ(field_of(followed, "csv_b64"), field_of(page, "csv_b64"));
  fs::remove_all(d);
  fs::remove(live), fs::remove(once);
}

// ---- free_arm_flexible past its end time: the stiffened model's limit, said (spfix) -----------

// scenes/spatial/free_arm_flexible.yaml run on to 113 s: the constant torque on joint 2 has spun
// the arm up and unit 3's stiffened M(eta) turns indefinite at t = 112.338 s (every integrator
// there; with unit 3's stiffening off it completes 200 s, docs/spatial.md). The failure names the
// stiffened units, the limit's section and what to do, rather than only "no inertia about the axis".
TEST(Cli, AStiffenedSpatialRunPastItsModelsReachSaysWhatToDo) {
  const fs::path out = fresh_dir("free_arm_past_end");
  const Result r = run("run " + scene("spatial/free_arm_flexible.yaml") + " --out " + out.string() +
                       " --t-end 113 --integrator adams");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("integrator failed at t = 112.3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a stiffened member (unit 1, unit 2, unit 3) deflected beyond the reach of its second-order "
                       "foreshortening"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("docs/spatial.md, \"A limit\"; no integrator passes it: run that member with stiffening: false"),
            std::string::npos)
      << r.err;
  fs::remove_all(out);
}

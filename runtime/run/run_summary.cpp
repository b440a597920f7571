#include "flexsim/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flexsim/json.hpp"

#include "flexsim/output_rows.hpp"

namespace flexsim {

namespace {

int index_of(const std::vector<std::string>& columns, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

void update(RunSummary::Peak& p, double t, double x) {
  if (std::isnan(p.t) || std::fabs(x) > p.value) p.value = std::fabs(x), p.t = t;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}   // namespace

RunSummary::RunSummary(const std::vector<std::string>& columns, const std::vector<std::string>& controlled,
                       const std::vector<std::string>& control_columns)
    : from_t_(NAN) {
  for (int k = 1;; ++k) {
    const int i = index_of(columns, "tip_defl_" + std::to_string(k));
    if (i < 0) break;
    tips_.push_back(Peak{"unit_" + std::to_string(k), i, 0, NAN});
  }
  const std::size_t n = controlled.size();
  for (std::size_t j = 0; j < n && 2 * n <= control_columns.size(); ++j) {
    const int u = index_of(columns, control_columns[j]), e = index_of(columns, control_columns[n + j]);
    if (u >= 0) control_.push_back(Peak{control_columns[j], u, 0, NAN});
    if (e >= 0) tracking_.push_back(Tracking{controlled[j], control_columns[n + j], e, NAN, 0, NAN, 0});
  }
}

double RunSummary::Tracking::settling_time() const { return inside_rows >= 2 ? inside_since : NAN; }

void RunSummary::at_row(const std::vector<double>& row) {
  const double t = row[0];
  if (std::isnan(from_t_)) from_t_ = t;
  for (Peak& p : tips_) update(p, t, row[p.column]);
  for (Peak& p : control_) update(p, t, row[p.column]);
  for (Tracking& k : tracking_) {
    const double e = std::fabs(row[k.index]);
    k.final_error = row[k.index];
    k.peak_error = std::max(k.peak_error, e);   // a new peak is outside its band (0.02 < 1)
    if (e <= k.band()) {
      if (k.inside_rows++ == 0) k.inside_since = t;
    } else {
      k.inside_rows = 0;
      k.inside_since = NAN;
    }
  }
}

Json RunSummary::json() const {
  const auto peaks = [](const std::vector<Peak>& ps, const char* unit_key) {
    Json o = Json::object();
    for (const Peak& p : ps) o[p.name] = Json{{unit_key, p.value}, {"t", p.t}};
    return o;
  };
  Json tracking = Json::object();
  for (const Tracking& k : tracking_) {
    tracking[k.coordinate] = {{"column", k.column},           {"unit", column_unit(k.column)},
                              {"final_error", k.final_error}, {"peak_error", k.peak_error},
                              {"settling_band", k.band()},    {"settling_time_s", k.settling_time()}};
  }
  Json control = Json::object();
  for (const Peak& p : control_) control[p.name] = {{"value", p.value}, {"unit", column_unit(p.name)}, {"t", p.t}};
  return {{"from_t", from_t_},
          {"peak_tip_deflection", peaks(tips_, "value_m")},
          {"tracking", tracking},
          {"peak_control", control}};
}

std::string RunSummary::line() const {
  std::vector<std::string> groups;
  const auto group = [&groups](const std::string& head, const std::vector<std::string>& items) {
    if (items.empty()) return;
    std::string g = head;
    for (std::size_t i = 0; i < items.size(); ++i) g += (i ? "; " : " ") + items[i];
    groups.push_back(g);
  };
  std::vector<std::string> tips, tracking, control;
  for (const Peak& p : tips_) tips.push_back(p.name + " " + num(p.value) + " m (t = " + num(p.t) + " s)");
  for (const Tracking& k : tracking_) {
    const double ts = k.settling_time();
    tracking.push_back(k.coordinate + " final error " + num(k.final_error) + " " + column_unit(k.column) + ", " +
                       (std::isnan(ts) ? "not settled" : "settled from t = " + num(ts) + " s") + " (peak error " +
                       num(k.peak_error) + ")");
  }
  for (const Peak& p : control_) {
    control.push_back(p.name + " " + num(p.value) + " " + column_unit(p.name) + " (t = " + num(p.t) + " s)");
  }
  group("peak tip deflection:", tips);
  group("tracking (settling band " + num(100 * kSettlingBand) + " % of the peak error):", tracking);
  group("peak |control|:", control);
  std::string s;
  for (std::size_t i = 0; i < groups.size(); ++i) s += (i ? "\n  " : "") + groups[i];
  return s;
}

}   // namespace flexsim

#include "view.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "flexsim/files.hpp"

namespace flexsim::cli {

extern const char* const kViewTemplate;   // viewer/view.html (view_template.cpp, viewer/embed.cmake)

namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p, const std::string& remedy) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw ViewError(p.string() + ": cannot read (" + std::strerror(errno) + ")" + remedy);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the value of "key": in a JSON text written by flexsim (a number or a string), or "" if absent
std::string json_value(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const std::size_t at = text.find(k);
  if (at == std::string::npos) return "";
  std::size_t b = at + k.size();
  if (text[b] == '"') return text.substr(b + 1, text.find('"', b + 1) - b - 1);
  const std::size_t e = text.find_first_of(",\n}", b);
  return text.substr(b, e - b);
}

std::string base64(const char* data, std::size_t n) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t v = (std::uint32_t(static_cast<unsigned char>(data[i])) << 16) |
                            (i + 1 < n ? std::uint32_t(static_cast<unsigned char>(data[i + 1])) << 8 : 0) |
                            (i + 2 < n ? std::uint32_t(static_cast<unsigned char>(data[i + 2])) : 0);
    out += a[v >> 18 & 63];
    out += a[v >> 12 & 63];
    out += i + 1 < n ? a[v >> 6 & 63] : '=';
    out += i + 2 < n ? a[v & 63] : '=';
  }
  return out;
}

// JSON text inside <script>: "</" would end the element
std::string script_safe(std::string s) {
  for (std::size_t at = 0; (at = s.find("</", at)) != std::string::npos; at += 3) s.replace(at, 2, "<\\/");
  return s;
}

}  // namespace

std::string write_view(const std::string& dir, int every) {
  const fs::path d(dir);
  if (every < 1) throw ViewError("--every must be >= 1");
  const std::string no_geometry = ": the run wrote no geometry (run it again with --geometry-points K >= 2)";
  const std::string head = read_file(d / "geometry.json", no_geometry);
  const std::string bin = read_file(d / "geometry.bin", no_geometry);
  const std::string csv_text = read_file(d / "timeseries.csv", "");
  const std::string run = read_file(d / "run.json", "");
  const long frames = std::atol(json_value(head, "frames").c_str());
  const long frame_bytes = std::atol(json_value(head, "frame_bytes").c_str());
  const std::string gpath = (d / "geometry.bin").string(), hpath = (d / "geometry.json").string();
  if (json_value(head, "format") != "flexsim-geometry 1" || frame_bytes <= 0) {
    throw ViewError(hpath + ": not a flexsim geometry header (format \"flexsim-geometry 1\")");
  }
  if (static_cast<long>(bin.size()) != frames * frame_bytes) {
    throw ViewError(gpath + ": " + std::to_string(bin.size()) + " bytes, its header " + hpath + " says " +
                    std::to_string(frames) + " frames of " + std::to_string(frame_bytes));
  }
  const std::string stale = ": the geometry is not of the run beside it (run it again, or with --force into a clean folder)";
  // one run's files: the same scene, the same system (state.txt's digest), the CSV's rows at the geometry's times
  if (json_value(head, "scene_name") != json_value(run, "scene_name")) {
    throw ViewError(hpath + ": scene " + json_value(head, "scene_name") + ", run.json's " + json_value(run, "scene_name") + stale);
  }
  std::error_code ec;
  if (fs::exists(d / "state.txt", ec)) {
    const std::string state = read_file(d / "state.txt", "");
    const std::size_t at = state.find("\nsystem_digest ");
    const std::string digest = at == std::string::npos ? "" : state.substr(at + 15, 16);
    if (digest != json_value(head, "system_digest")) {
      throw ViewError(hpath + ": system digest " + json_value(head, "system_digest") + ", state.txt's " + digest + stale);
    }
  }
  // the CSV, column-major float64
  std::istringstream cs(csv_text);
  std::string header, line;
  std::getline(cs, header);
  std::vector<std::string> columns;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) columns.push_back(c);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(cs, line)) {
    if (line.empty()) continue;
    std::vector<double> r;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) {
      char* end = nullptr;
      r.push_back(std::strtod(v.c_str(), &end));
      if (v.empty() || *end != '\0') throw ViewError((d / "timeseries.csv").string() + ": not a number: '" + v + "'");
    }
    if (r.size() != columns.size()) throw ViewError((d / "timeseries.csv").string() + ": a row of " + std::to_string(r.size()) + " values, " + std::to_string(columns.size()) + " columns");
    rows.push_back(std::move(r));
  }
  const std::string cpath = (d / "timeseries.csv").string();
  if (static_cast<long>(rows.size()) != frames) {
    throw ViewError(hpath + ": " + std::to_string(frames) + " frames, " + cpath + " " + std::to_string(rows.size()) + " rows" + stale);
  }
  {
    const std::size_t at = head.find("\"times\": [");
    std::istringstream ts(at == std::string::npos ? "" : head.substr(at + 10));
    for (long k = 0; k < frames; ++k) {
      double t = NAN;
      char sep = 0;
      ts >> t >> sep;
      if (!(std::fabs(t - rows[k][0]) <= 1e-9 * std::max(1.0, std::fabs(t)))) {
        throw ViewError(hpath + ": frame " + std::to_string(k) + " at t = " + json_number(t) + " s, row " + std::to_string(k) + " of " + cpath + " at " + json_number(rows[k][0]) + " s" + stale);
      }
    }
  }
  // every `every`-th frame and row, and the last
  std::vector<long> keep;
  for (long k = 0; k < frames; k += every) keep.push_back(k);
  if (frames > 0 && keep.back() != frames - 1) keep.push_back(frames - 1);
  std::string g;
  g.reserve(keep.size() * frame_bytes);
  for (long k : keep) g.append(bin, static_cast<std::size_t>(k * frame_bytes), static_cast<std::size_t>(frame_bytes));
  std::vector<double> c(columns.size() * keep.size());
  for (std::size_t j = 0; j < columns.size(); ++j) {
    for (std::size_t r = 0; r < keep.size(); ++r) c[j * keep.size() + r] = rows[keep[r]][j];
  }
  // the header with the kept frames and their times
  std::string h = head;
  {
    const std::size_t fa = h.find("\"frames\": ");
    h.erase(fa);
    h += "\"frames\": " + std::to_string(keep.size()) + ",\n  \"every\": " + std::to_string(every) + ",\n  \"times\": [";
    for (std::size_t r = 0; r < keep.size(); ++r) h += (r ? ", " : "") + json_number(rows[keep[r]][0]);
    h += "]\n}";
  }
  std::string cols_json = "[";
  for (std::size_t j = 0; j < columns.size(); ++j) cols_json += (j ? ", " : "") + json_string(columns[j]);
  cols_json += "]";
  const std::string data = "{\"geometry\": " + h + ",\n\"run\": " + run + ",\n\"csv\": {\"columns\": " + cols_json +
                           ", \"rows\": " + std::to_string(keep.size()) + "},\n\"geometry_b64\": \"" +
                           base64(g.data(), g.size()) + "\",\n\"csv_b64\": \"" +
                           base64(reinterpret_cast<const char*>(c.data()), c.size() * sizeof(double)) + "\"}";
  std::string page = kViewTemplate;
  const std::string mark = "__FLEXSIM_DATA__";
  const std::size_t at = page.find(mark);
  page.replace(at, mark.size(), script_safe(data));
  const std::string out = (d / "view.html").string();
  write_file_atomic(out, page);
  return out;
}

}  // namespace flexsim::cli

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
#include "flexsim/run.hpp"

namespace flexsim::cli {

extern const char* const kViewTemplate;   // viewer/view.html (view_template.cpp, viewer/embed.cmake)

namespace {

namespace fs = std::filesystem;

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

View write_view(const std::string& dir, int every, const std::string& out) {
  if (every < 1) throw ViewError("--every must be >= 1");
  RunFiles f;
  try {
    f = read_run_files(dir, true);
  } catch (const FolderError& e) {
    throw ViewError(e.what());
  }
  const std::string& head = f.geometry_json;
  const std::string& bin = f.geometry_bin;
  const std::string& run = f.run_json;
  const std::vector<std::string>& columns = f.columns;
  const std::vector<std::vector<double>>& rows = f.rows;
  const long frames = f.frames, frame_bytes = f.frame_bytes;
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
  const std::string data = "{\"geometry\": " + h + ",\n\"run\": " + run + ",\n\"partial\": " + (f.partial ? "true" : "false") +
                           ",\n\"fixed_step\": " + (f.fixed_step ? "true" : "false") +
                           ",\n\"csv\": {\"columns\": " + cols_json +
                           ", \"rows\": " + std::to_string(keep.size()) + "},\n\"geometry_b64\": \"" +
                           base64(g.data(), g.size()) + "\",\n\"csv_b64\": \"" +
                           base64(reinterpret_cast<const char*>(c.data()), c.size() * sizeof(double)) + "\"}";
  std::string page = kViewTemplate;
  const std::string mark = "__FLEXSIM_DATA__";
  const std::size_t at = page.find(mark);
  page.replace(at, mark.size(), script_safe(data));
  View v;
  if (!out.empty()) {
    v.path = out;
  } else if (f.partial) {   // beside the folder: DIR.view.html
    const fs::path d = fs::absolute(dir).lexically_normal();
    const fs::path folder = d.has_filename() ? d : d.parent_path();
    v.path = (folder.parent_path() / (folder.filename().string() + ".view.html")).string();
  } else {
    v.path = (fs::path(dir) / "view.html").string();
  }
  try {
    write_file_atomic(v.path, page);
  } catch (const std::runtime_error& e) {
    throw ViewError(e.what());
  }
  v.partial = f.partial;
  v.frames = static_cast<long>(keep.size());
  v.t_last = rows[keep.back()][0];
  v.t_end = f.t_end;
  return v;
}

}  // namespace flexsim::cli

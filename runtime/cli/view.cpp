#include "view.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "flexsim/files.hpp"
#include "flexsim/json.hpp"
#include "flexsim/run_files.hpp"

namespace flexsim::cli {

extern const char* const kViewTemplate;   // viewer/view.html (view_template.cpp, viewer/embed.cmake)

namespace {

namespace fs = std::filesystem;

/// Base64 of a byte stream given in pieces: every whole 3 bytes encoded as they come, the
/// rest (< 3) carried to the next piece or to end()
struct Base64 {
  std::string out, carry;
  void put(const char* data, std::size_t n) {
    static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    carry.append(data, n);
    const std::size_t whole = carry.size() / 3 * 3;
    for (std::size_t i = 0; i < whole; i += 3) {
      const std::uint32_t v = std::uint32_t(static_cast<unsigned char>(carry[i])) << 16 |
                              std::uint32_t(static_cast<unsigned char>(carry[i + 1])) << 8 |
                              std::uint32_t(static_cast<unsigned char>(carry[i + 2]));
      for (int shift : {18, 12, 6, 0}) out += a[v >> shift & 63];
    }
    carry.erase(0, whole);
  }
  /// The whole encoding, the rest padded with '='
  std::string end() && {
    const std::size_t n = carry.size();
    if (n > 0) {
      carry.append(3 - n, '\0');
      put("", 0);
      out.replace(out.size() - (3 - n), 3 - n, 3 - n, '=');
    }
    return std::move(out);
  }
};

// JSON text inside <script>: "</" would end the element
std::string script_safe(std::string s) {
  for (std::size_t at = 0; (at = s.find("</", at)) != std::string::npos; at += 3) s.replace(at, 2, "<\\/");
  return s;
}

// a page of flexsim view (the template's or lead_page()'s): the one that may be replaced
const char* const kGenerator = "<meta name=\"generator\" content=\"flexsim view\">";

RunFiles read_run(const std::string& dir) {
  try {
    return read_run_files(dir, true);
  } catch (const FolderError& e) {
    throw ViewError(e.what());
  }
}

void write_page(const std::string& path, const std::string& text) {
  try {
    write_file_atomic(path, text);
  } catch (const std::runtime_error& e) {
    throw ViewError(e.what());
  }
}

/// A run's kept frames and rows, every `every`-th and the last, gathered as they are read (a
/// follower adds each reload's new ones): the kept frames' base64 so far and each column's values
struct Kept {
  explicit Kept(int every_) : every(every_) {}
  int every;
  long frames = 0;   // the frames read, kept or not
  long regular = 0;   // the kept frames k = 0, every, 2 every, ...
  Base64 geometry;   // their bytes' base64 (the last < 3 bytes carried)
  std::vector<std::vector<double>> columns;   // column j's values at them
  std::string last_frame;   // the newest frame and row (kept too, if not regular)
  std::vector<double> last_row;

  /// f's frames f.first .. f.frames - 1, the ones after those added before (f.first 0: anew)
  void add(const RunFiles& f) {
    if (f.first == 0 || f.first != frames) *this = Kept(every);
    columns.resize(f.columns.size());
    // the base64's room for the new kept frames: exactly, or by half again (a follower's
    // reloads), not by doubling, nor a frame at a time (a page's size copied per frame)
    const long kept_new = (f.frames + every - 1) / every - (frames + every - 1) / every;
    const std::size_t need = geometry.out.size() + (kept_new * f.frame_bytes + 2) / 3 * 4;
    if (need > geometry.out.capacity())
      geometry.out.reserve(f.first == 0 ? need : std::max(need, geometry.out.capacity() * 3 / 2));
    for (long k = f.first; k < f.frames; ++k) {
      const char* frame = f.geometry_bin.data() + (k - f.first) * f.frame_bytes;
      const std::vector<double>& row = f.rows[k - f.first];
      if (k % every == 0) {
        geometry.put(frame, static_cast<std::size_t>(f.frame_bytes));
        for (std::size_t j = 0; j < columns.size(); ++j) columns[j].push_back(row[j]);
        ++regular;
      }
      if (k == f.frames - 1) last_frame.assign(frame, static_cast<std::size_t>(f.frame_bytes)), last_row = row;
    }
    frames = f.frames;
  }
  bool last_extra() const { return frames > 0 && (frames - 1) % every != 0; }
  long count() const { return regular + (last_extra() ? 1 : 0); }
};

/// The page's data (the JSON in the template) but its "follow" field and its two base64 fields
/// (page_text() adds them from the Kept), and what it holds.
struct Page {
  Json data;
  View view;
};

/// DIR/NAME's text (read by read_run_files) as JSON; not JSON: "DIR/NAME:LINE: not JSON: why".
Json parsed(const std::string& dir, const char* name, const std::string& text) {
  try {
    return parse_json_text(text, (fs::path(dir) / name).string());
  } catch (const std::runtime_error& e) {
    throw ViewError(e.what());
  }
}

Page page_data(const std::string& dir, const RunFiles& f, const Kept& kept) {
  // the header with the kept frames and their times
  Json geometry = parsed(dir, "geometry.json", f.geometry_json);
  geometry.erase("times");
  geometry["frames"] = kept.count();
  geometry["every"] = kept.every;
  std::vector<double> times =
      kept.columns.empty() ? std::vector<double>{} : kept.columns[0];   // t is the CSV's first column
  if (kept.last_extra()) times.push_back(kept.last_row[0]);
  geometry["times"] = times;
  // the columns and their units (column_unit(), the one rule), for the plots' axes
  std::vector<std::string> units;
  for (const std::string& col : f.columns) units.push_back(column_unit(col));
  Page p;
  p.data = {{"geometry", geometry},
            {"run", parsed(dir, "run.json", f.run_json)},
            {"partial", f.partial},
            {"fixed_step", f.fixed_step},
            {"csv", {{"columns", f.columns}, {"units", units}, {"rows", kept.count()}}}};
  p.view.partial = f.partial;
  p.view.frames = kept.count();
  p.view.t_last = kept.last_row[0];
  p.view.t_end = f.t_end;
  p.view.status = f.status;
  return p;
}

/// The template with the data and the kept frames' and rows' base64 (the rows column-major,
/// csv[c * nrows + r]); `follow`: null (a page no one rewrites) or follow_json().  The page is
/// the one copy of the frames made here.
std::string page_text(const Page& p, const Kept& kept, const Json& follow) {
  Json data = p.data;
  data["geometry_b64"] = "@G@";   // spliced in below: the frames not copied into a Json
  data["csv_b64"] = "@C@";
  data["follow"] = follow;
  // indent 0: a value a line, as long as one line with ", " between values, and greppable
  const std::string json = script_safe(json_text(data, 0));
  Base64 rest;   // the carried bytes and the last frame, if not regular
  rest.carry = kept.geometry.carry;
  if (kept.last_extra()) rest.put(kept.last_frame.data(), kept.last_frame.size());
  Base64 csv;
  for (const std::vector<double>& c : kept.columns) {
    csv.put(reinterpret_cast<const char*>(c.data()), c.size() * sizeof(double));
    if (kept.last_extra())
      csv.put(reinterpret_cast<const char*>(&kept.last_row[&c - &kept.columns[0]]), sizeof(double));
  }
  const std::string tail = std::move(rest).end(), csv_b64 = std::move(csv).end();
  const std::string page = kViewTemplate, mark = "__FLEXSIM_DATA__";
  const std::size_t at = page.find(mark), g = json.find("\"@G@\""), c = json.find("\"@C@\"");
  std::string text;
  text.reserve(page.size() + json.size() + kept.geometry.out.size() + tail.size() + csv_b64.size());
  text.append(page, 0, at);
  // the two fields in the order json_text() writes them
  const std::size_t first = std::min(g, c), second = std::max(g, c);
  const auto field = [&](std::size_t where) {
    text += '"';
    if (where == g)
      text += kept.geometry.out, text += tail;
    else
      text += csv_b64;
    text += '"';
  };
  text.append(json, 0, first);
  field(first);
  text.append(json, first + 5, second - first - 5);
  field(second);
  text.append(json, second + 5, std::string::npos);
  text.append(page, at + mark.size(), std::string::npos);
  return text;
}

/// The page's "follow": it reloads itself every interval_s (reload()s are its own) unless
/// `ended` says why following ended; `written` (Unix s) lets it see a follower that stopped
/// without a word.
Json follow_json(double interval, const std::string& ended) {
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  return {{"interval_s", interval}, {"written", now}, {"ended", ended.empty() ? Json() : Json(ended)}};
}

fs::path folder_of(const std::string& dir) {
  const fs::path d = fs::absolute(dir).lexically_normal();
  return d.has_filename() ? d : d.parent_path();
}

std::string beside(const std::string& dir) {   // DIR.view.html
  const fs::path folder = folder_of(dir);
  return (folder.parent_path() / (folder.filename().string() + ".view.html")).string();
}

bool written_by_flexsim_view(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string start(2048, '\0');
  in.read(&start[0], static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  return start.find(kGenerator) != std::string::npos;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

/// DIR.view.html once the run has ended: a page leading to DIR/view.html (keeping the address's
/// #state), a relative address, so that it holds wherever the two are moved together.
std::string lead_page(const std::string& dir, const std::string& status) {
  const std::string name = folder_of(dir).filename().string();
  std::string url;
  for (const unsigned char ch : name + "/view.html") {
    if (std::isalnum(ch) || std::strchr("-._~/", ch)) {
      url += static_cast<char>(ch);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", ch);
      url += buf;
    }
  }
  return std::string(
             "<!DOCTYPE html>\n<!-- flexsim view: the page of a run while it ran, beside its folder; the run has "
             "ended,\n"
             "     and this page leads to the folder's own view.html (docs/outputs.md). -->\n"
             "<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n") +
         kGenerator + "\n<title>flexsim view: " + html_escape(name) + " has ended</title>\n<script>location.replace(" +
         script_safe(json_text(url, -1)) + " + location.hash);</script>\n</head>\n<body><p>The run in " +
         html_escape(name) + " has ended (" + html_escape(status) + "): its page is <a href=\"" + html_escape(url) +
         "\">" + html_escape(name) + "/view.html</a>.</p></body>\n</html>\n";
}

/// A finished run's page to `out` or DIR/view.html; DIR.view.html, if flexsim view wrote it, leads there.
View write_final(const std::string& dir, const RunFiles& f, int every, const std::string& out) {
  Kept kept{every};
  kept.add(f);
  const Page p = page_data(dir, f, kept);
  View v = p.view;
  v.path = out.empty() ? (fs::path(dir) / "view.html").string() : out;
  write_page(v.path, page_text(p, kept, nullptr));
  const std::string live = beside(dir);
  std::error_code ec;
  if (out.empty() && fs::exists(live, ec) && written_by_flexsim_view(live)) {
    write_page(live, lead_page(dir, f.status));
    v.led_here = live;
  }
  return v;
}

bool sleep_unless_stopped(double seconds, const volatile std::sig_atomic_t& stop) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!stop && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return !stop;
}

}   // namespace

View write_view(const std::string& dir, int every, const std::string& out) {
  if (every < 1) throw ViewError("--every must be >= 1");
  const RunFiles f = read_run(dir);
  if (!f.partial) return write_final(dir, f, every, out);
  Kept kept{every};
  kept.add(f);
  const Page p = page_data(dir, f, kept);
  View v = p.view;
  v.path = out.empty() ? beside(dir) : out;   // beside the folder: DIR.view.html
  write_page(v.path, page_text(p, kept, nullptr));
  return v;
}

Followed follow_view(const std::string& dir, int every, const std::string& out, const volatile std::sig_atomic_t& stop,
                     const std::function<void(const View&, double)>& on_first_page) {
  if (every < 1) throw ViewError("--every must be >= 1");
  Followed r;
  r.live = out.empty() ? beside(dir) : out;
  std::error_code ec;
  // a run that has just started: its folder is there, its run.json not yet (it loads the scene and builds the model)
  const auto start = std::chrono::steady_clock::now();
  while (fs::is_directory(dir, ec) && !fs::exists(fs::path(dir) / "run.json", ec) && !run_being_written(dir) &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(30) && sleep_unless_stopped(0.2, stop)) {
  }
  Page last;   // the last live page's data (last.view.path empty: none yet)
  Kept kept{every};   // its frames and rows: a reload reads and encodes only the new ones
  ReadFrom from;   // how far the files have been read
  double interval = 2;
  int unwritten = 0;   // polls in a row finding a "running" run that no process writes
  std::chrono::steady_clock::time_point failing_since{};   // reads failing since (none: the epoch)
  const auto end_live = [&](const std::string& why) {   // the live page says why following ended
    if (!last.view.path.empty()) write_page(r.live, page_text(last, kept, follow_json(interval, why)));
  };
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();   // reading and writing a page: the interval's measure
    RunFiles f;
    std::string failure;
    try {
      f = read_run_files(dir, from);
    } catch (const FolderError& e) {
      failure = e.what();
    }
    if (failure.empty() && !f.partial) {   // the run has ended: its page, and DIR.view.html leads there
      r.page = write_final(dir, f, every, out);
      r.end = Followed::End::Ended;
      return r;
    }
    const bool written = run_being_written(dir);
    // a read that fails while the run is written: its first frame not yet there, for at most 30 s
    if (failure.empty())
      failing_since = {};
    else if (failing_since == std::chrono::steady_clock::time_point{})
      failing_since = std::chrono::steady_clock::now();
    if (!failure.empty() && (!written || std::chrono::steady_clock::now() - failing_since > std::chrono::seconds(30))) {
      end_live("following ended: " + failure);
      throw ViewError(failure);
    }
    if (failure.empty()) {
      kept.add(f);
      from = f.next;
      std::string().swap(f.geometry_bin), f.rows = {};   // kept holds what the page needs of them
      Page p = page_data(dir, f, kept);
      p.view.path = r.live;
      write_page(r.live, page_text(p, kept, follow_json(interval, "")));
      const bool first = last.view.path.empty();
      last = std::move(p);
      r.page = last.view;
      if (first && on_first_page) on_first_page(last.view, interval);
      interval = std::max(2.0, 5 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    unwritten = written ? 0 : unwritten + 1;
    if (unwritten >= 2 && !last.view.path.empty()) {
      end_live(
          "following ended: run.json says running, but no process writes the run: it was killed "
          "(continue it with flexsim run SCENE --from " +
          dir + ")");
      r.end = Followed::End::Killed;
      return r;
    }
    if (!sleep_unless_stopped(interval, stop)) {
      end_live(std::string("following stopped by ") + (stop == SIGTERM ? "SIGTERM" : "SIGINT") +
               ": the frames as they were then (flexsim view --follow " + dir + " to follow again)");
      r.end = Followed::End::Stopped;
      return r;
    }
  }
}

}   // namespace flexsim::cli

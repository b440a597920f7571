#include "flexsim/kernel_provider.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <type_traits>

extern char** environ;

namespace flexsim::kernels {
namespace fs = std::filesystem;

namespace {

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// FNV-1a, 64 bits: the folder name of a key and the checksum of an object.  A collision of names
// costs a rebuild, not a wrong kernel: the manifest holds the whole key and is compared in full.
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The generator's inputs as generate.py's fingerprint() walks them: every .py and .jinja under
/// codegen/ (no __pycache__), in sorted order, each its relative path and bytes.
std::string codegen_hash(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_directory() && it->path().filename() == "__pycache__") it.disable_recursion_pending();
    const std::string ext = it->path().extension().string();
    if (it->is_regular_file() && (ext == ".py" || ext == ".jinja")) files.push_back(it->path());
  }
  if (files.empty())
    throw KernelError("no code generator in " + dir.string() +
                      " (set FLEXSIM_CODEGEN_DIR to the source tree's codegen/)");
  std::sort(files.begin(), files.end());
  std::uint64_t h = fnv1a("codegen");
  for (const fs::path& f : files) h = fnv1a(fs::relative(f, dir).string() + '\0' + read_file(f) + '\0', h);
  return hex(h);
}

/// argv run with stdout (and stderr unless `keep_stderr`) into `log`; its exit status, or -1 with
/// `why` when it could not be started.
int run(const std::vector<std::string>& args, const std::string& log, bool keep_stderr, std::string* why,
        char* const* envp = environ) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (!keep_stderr) posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid;
  const int err = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), envp);
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0) {
    *why = std::strerror(err);
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The compiler's identity for the key: its path and the first line of its `--version`, which is
/// kept in the cache under the installed binary's path, size and time (a new compiler is another
/// binary), so that a load from the cache does not start the compiler.
std::string compiler_identity(const KernelPaths& p) {
  std::error_code ec;
  const fs::path binary = fs::canonical(p.cxx, ec);
  std::string stamp = binary.string() + " " + std::to_string(fs::file_size(binary, ec)) + " " +
                      std::to_string(fs::last_write_time(binary, ec).time_since_epoch().count());
  const fs::path known = fs::path(p.cache) / "compilers" / hex(fnv1a(stamp));
  std::string version = read_file(known);
  if (version.empty()) {
    const fs::path tmp = fs::temp_directory_path() / ("flexsim-cxx-" + std::to_string(getpid()));
    std::string why;
    const int rc = run({p.cxx, "--version"}, tmp.string(), false, &why);
    version = read_file(tmp);
    fs::remove(tmp, ec);
    if (rc != 0) {
      throw KernelError("no C++ compiler at '" + p.cxx + "' (" + (rc < 0 ? why : "--version failed") +
                        "): install g++, or set FLEXSIM_CXX to a C++17 compiler");
    }
    version = version.substr(0, version.find('\n'));
    fs::create_directories(known.parent_path(), ec);
    if (!ec) std::ofstream(known) << version;   // best effort: an unwritable cache is reported where it is written
  }
  return p.cxx + " " + version;
}

/// Everything an entry's bytes depend on: the generator's inputs, the kernels' header (the
/// tables' layout), the compiler, its flags and the Python that runs the generator.  One line a
/// fact; the manifest repeats it, and an entry is valid only if it matches in full.
std::string key_material(const KernelPaths& p) {
  std::string flags;
  for (const std::string& f : p.flags) flags += " " + f;
  return "codegen " + codegen_hash(p.codegen) + "\nheader " +
         hex(fnv1a(read_file(fs::path(p.include) / "flexsim" / "kernels.hpp"))) + "\ncompiler " + compiler_identity(p) +
         "\nflags" + flags + "\npython " + p.python + "\n";
}

const char* kObject = "kernels.so";
const char* kManifest = "manifest.txt";

/// Whether the generator's tools are the files they were at the entry's build: tools.txt (written
/// by generate.py --set) holds each one's path, size and time in ns.  A SymPy upgrade is a rebuild.
bool tools_unchanged(const fs::path& entry) {
  std::istringstream tools(read_file(entry / "tools.txt"));
  int n = 0;
  for (std::string path; tools >> path; ++n) {
    long long size = -1, ns = -1;
    tools >> size >> ns;
    struct stat st;
    if (stat(path.c_str(), &st) != 0 || st.st_size != size ||
        st.st_mtim.tv_sec * 1000000000LL + st.st_mtim.tv_nsec != ns) {
      return false;
    }
  }
  return n > 0;
}

/// Why the entry is not valid for `key` ("" if it is): missing, another key or tools, a damaged object.
std::string entry_problem(const fs::path& entry, const std::string& key) {
  const std::string manifest = read_file(entry / kManifest);
  if (manifest.empty()) return "no manifest";
  if (manifest.compare(0, key.size(), key) != 0) return "built for another generator, header or compiler";
  if (!tools_unchanged(entry)) return "SymPy, mpmath or Jinja2 changed since it was built";
  const std::string object = read_file(entry / kObject);
  if (manifest.substr(key.size()) != "object " + hex(fnv1a(object)) + "\n")
    return "its object's checksum does not match";
  return "";
}

using TablesFn = void (*)(gen::Span<gen::BodyKernel>*, gen::Span<gen::AttachKernel>*,
                          gen::Span<gen::StiffeningKernel>*);

/// dlopen of a valid entry's object; false with `why` when it does not load.
bool open_object(const fs::path& entry, KernelTables* t, std::string* why) {
  void* h = dlopen((entry / kObject).c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    *why = dlerror();
    return false;
  }
  auto fn = reinterpret_cast<TablesFn>(dlsym(h, "flexsim_kernel_tables"));
  if (!fn) {
    *why = "no flexsim_kernel_tables in it";
    dlclose(h);
    return false;
  }
  fn(&t->bodies, &t->attachments, &t->stiffening);   // never closed: the model keeps its pointers
  return true;
}

/// "12.3 s" since t0, for a progress line (without touching std::cerr's format, which is the process's).
std::string seconds_since(std::chrono::steady_clock::time_point t0) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return buf;
}

/// generate.py --set `name` and the compiler into `tmp`, then the manifest: a complete entry.
void build_entry(const std::string& name, const KernelPaths& p, const std::string& key, const fs::path& tmp) {
  const std::string log = (tmp / "build.log").string();
  std::string why;
  std::vector<char*> env = {const_cast<char*>("PYTHONHASHSEED=0")};   // the same bytes every time (make generate's)
  for (char** e = environ; *e; ++e) env.push_back(*e);
  env.push_back(nullptr);
  const int gen_rc =
      run({p.python, (fs::path(p.codegen) / "generate.py").string(), "--set", name, "--out", tmp.string()}, log, true,
          &why, env.data());
  if (gen_rc != 0) {
    throw KernelError("the kernel generator failed for " + name + " (" +
                      (gen_rc < 0 ? p.python + ": " + why : "see " + log) +
                      "): it needs /usr/bin/python3 with SymPy and Jinja2 (FLEXSIM_PYTHON)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> cc = {p.cxx, "-std=c++17"};
  cc.insert(cc.end(), p.flags.begin(), p.flags.end());
  for (const char* f : {"-fPIC", "-fvisibility=hidden", "-shared", "-w"}) cc.push_back(f);
  cc.insert(cc.end(), {"-I", tmp.string(), "-I", p.include, "-o", (tmp / kObject).string(),
                       (tmp / (name + ".cpp")).string(), (tmp / "ondemand.cpp").string()});
  const int cc_rc = run(cc, log, false, &why);
  if (cc_rc != 0) {
    throw KernelError("compiling the kernels of " + name + " failed (" +
                      (cc_rc < 0 ? p.cxx + ": " + why : "see " + log) +
                      "): install g++, or set FLEXSIM_CXX to a C++17 compiler");
  }
  std::ofstream(tmp / kManifest) << key << "object " << hex(fnv1a(read_file(tmp / kObject))) << "\n";
  std::cerr << "flexsim kernels: " << name << ": compilation " << seconds_since(t0) << "\n";
}

/// An exclusive lock on the entry's lock file, held until the returned descriptor is closed.
int lock_entry(const fs::path& cache, const std::string& stem, const std::string& name) {
  std::error_code ec;
  fs::create_directories(cache, ec);
  const int fd = open((cache / (stem + ".lock")).c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  if (ec || fd < 0) {
    throw KernelError("cannot write the kernel cache " + cache.string() + " (" +
                      (ec ? ec.message() : std::string(std::strerror(errno))) +
                      "): set FLEXSIM_KERNEL_CACHE to a writable folder");
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    std::cerr << "flexsim kernels: " << name << ": waiting for another process building it\n";
    flock(fd, LOCK_EX);
  }
  return fd;
}

/// The entry of `name` under the lock: built into a temporary folder and renamed into place,
/// unless another process did so while this one waited.  Then loaded.
KernelTables build_and_open(const std::string& name, const KernelPaths& p, const std::string& key,
                            const fs::path& entry, const std::string& problem) {
  const int fd = lock_entry(entry.parent_path(), entry.filename().string(), name);
  try {
    KernelTables t;
    std::string why;
    if (entry_problem(entry, key).empty() && open_object(entry, &t, &why)) {
      close(fd);
      return t;
    }
    std::cerr << "flexsim kernels: " << name << ": building it into " << entry.string()
              << (problem == "no manifest" ? "" : " (the entry there: " + problem + ")") << "\n";
    const fs::path tmp = entry.string() + ".tmp." + std::to_string(getpid());
    std::error_code ec;
    fs::remove_all(tmp, ec);
    if (!fs::create_directories(tmp, ec)) {
      throw KernelError("cannot write the kernel cache " + entry.parent_path().string() + " (" + ec.message() +
                        "): set FLEXSIM_KERNEL_CACHE to a writable folder");
    }
    const auto t0 = std::chrono::steady_clock::now();
    build_entry(name, p, key, tmp);
    fs::remove_all(entry, ec);
    fs::rename(tmp, entry);
    if (!open_object(entry, &t, &why)) throw KernelError("the kernels of " + name + " built but do not load: " + why);
    std::cerr << "flexsim kernels: " << name << ": ready in " << seconds_since(t0) << "\n";
    close(fd);
    return t;
  } catch (...) {
    close(fd);
    throw;
  }
}

/// Entries of the runtime's buffers: a body no larger than kMaxBodyDofs.
void check_capacity(gen::BodyKind kind, int s, int r, bool tele, bool flex) {
  const int n = body_dofs(kind, s, r, tele, flex);
  if (n > gen::kMaxBodyDofs) {
    throw KernelError(std::to_string(n) + " coordinates in one body (" + std::to_string(s) + " transverse, " +
                      std::to_string(r) + " longitudinal modes) are more than the runtime's buffers hold (" +
                      std::to_string(gen::kMaxBodyDofs) +
                      ", the catalogue's largest body): use fewer, or add them "
                      "to the catalogue with `make generate MODES=0-" +
                      std::to_string(std::max(s, gen::kMaxModes)) + " LONG=0-" +
                      std::to_string(std::max(r, gen::kMaxLongitudinalModes)) + "` then `make`");
  }
}

template <class K>
const K* match(gen::Span<K> table, gen::BodyKind kind, int s, int r, bool tele, bool flex) {
  for (const K& k : table) {
    const gen::BodyKind kk = [&] {
      if constexpr (std::is_same_v<K, gen::AttachKernel>)
        return k.parent_kind;
      else
        return k.kind;
    }();
    if (kk == kind && k.s == s && k.r == r &&
        (kind == gen::BodyKind::Platform || (k.telescopic == tele && k.flex_joint == flex))) {
      return &k;
    }
  }
  return nullptr;
}

const KernelTables& on_demand(gen::BodyKind kind, int s, int r, bool tele, bool flex) {
  check_capacity(kind, s, r, tele, flex);
  const std::string name = shape_set_name(kind, s, r, tele);
  if (env_or("FLEXSIM_KERNELS_ON_DEMAND", "1") == "0") {
    throw KernelError(name + " is not in the catalogue (" + std::to_string(gen::kMaxModes) + " transverse, " +
                      std::to_string(gen::kMaxLongitudinalModes) +
                      " longitudinal modes at most) and "
                      "FLEXSIM_KERNELS_ON_DEMAND=0 keeps it from being built: unset it");
  }
  return load_shape_set(name);
}

}   // namespace

namespace {

/// The prefix of the installed tree this code runs from (PREFIX/bin/flexsim, or the Python
/// module under PREFIX/lib/.../flexsim/), found by the object that holds this function: the
/// nearest folder one to five levels above its folder with share/flexsim/codegen/ and
/// include/flexsim/kernels.hpp, which the install lays out (cmake/install.cmake).  Empty in the
/// build tree, whose kernels come from the source tree.  An installed flexsim so builds with the
/// generator and the kernels' header it was installed with, wherever the tree was moved, never
/// with a source tree that may have changed since.
fs::path installed_prefix() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&installed_prefix), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  fs::path dir = fs::canonical(info.dli_fname, ec).parent_path();
  if (ec) return {};
  for (int up = 1; up <= 5 && dir != dir.root_path(); ++up) {
    dir = dir.parent_path();
    if (fs::is_directory(dir / "share/flexsim/codegen", ec) &&
        fs::is_regular_file(dir / "include/flexsim/kernels.hpp", ec)) {
      return dir;
    }
  }
  return {};
}

}   // namespace

KernelPaths kernel_paths() {
  KernelPaths p;
  const fs::path prefix = installed_prefix();
  p.codegen = env_or("FLEXSIM_CODEGEN_DIR",
                     prefix.empty() ? FLEXSIM_KERNEL_CODEGEN_DIR : (prefix / "share/flexsim/codegen").string());
  p.include =
      env_or("FLEXSIM_KERNEL_INCLUDE", prefix.empty() ? FLEXSIM_KERNEL_INCLUDE_DIR : (prefix / "include").string());
  p.python = env_or("FLEXSIM_PYTHON", "/usr/bin/python3");
  p.cxx = env_or("FLEXSIM_CXX", FLEXSIM_KERNEL_CXX);
  const std::string home = env_or("HOME", fs::temp_directory_path().string());
  p.cache = env_or("FLEXSIM_KERNEL_CACHE", env_or("XDG_CACHE_HOME", home + "/.cache") + "/flexsim/kernels");
  std::istringstream flags(FLEXSIM_KERNEL_FLAGS);
  for (std::string f; flags >> f;) p.flags.push_back(f);
  return p;
}

std::string shape_set_name(gen::BodyKind kind, int s, int r, bool telescopic) {
  const std::string sr = "_s" + std::to_string(s) + "_r" + std::to_string(r);
  if (kind == gen::BodyKind::Platform) return "platform" + sr;
  return "unit" + sr + (telescopic ? "_tele" : "_fixed");
}

int body_dofs(gen::BodyKind kind, int s, int r, bool telescopic, bool flex_joint) {
  // q~ = (D_x, D_y, [eta], psi, delta_1..s, eps_1..r, [l])
  if (kind == gen::BodyKind::Platform) return 3 + s + r;
  return 3 + (flex_joint ? 1 : 0) + s + r + (telescopic ? 1 : 0);
}

const KernelTables& load_shape_set(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, KernelTables> loaded;
  std::lock_guard<std::mutex> hold(mutex);
  if (auto it = loaded.find(name); it != loaded.end()) return it->second;
  const KernelPaths p = kernel_paths();
  const std::string key = key_material(p);
  const fs::path entry = fs::path(p.cache) / (name + "-" + hex(fnv1a(key)));
  KernelTables t;
  std::string why;
  const std::string problem = entry_problem(entry, key);
  if (!(problem.empty() && open_object(entry, &t, &why))) {
    t = build_and_open(name, p, key, entry, problem.empty() ? "its object does not load: " + why : problem);
  }
  return loaded[name] = t;
}

const gen::BodyKernel* find_body(gen::BodyKind kind, int s, int r, bool tele, bool flex) {
  if (const gen::BodyKernel* k = gen::find_body_kernel(kind, s, r, tele, flex)) return k;
  return match(on_demand(kind, s, r, tele, flex).bodies, kind, s, r, tele, flex);
}

const gen::AttachKernel* find_attach(gen::BodyKind kind, int s, int r, bool tele, bool flex) {
  if (const gen::AttachKernel* k = gen::find_attach_kernel(kind, s, r, tele, flex)) return k;
  return match(on_demand(kind, s, r, tele, flex).attachments, kind, s, r, tele, flex);
}

const gen::StiffeningKernel* find_stiffening(gen::BodyKind kind, int s, int r, bool tele, bool flex) {
  if (gen::find_body_kernel(kind, s, r, tele, flex)) return gen::find_stiffening_kernel(kind, s, r, tele, flex);
  return match(on_demand(kind, s, r, tele, flex).stiffening, kind, s, r, tele, flex);
}

std::vector<CacheEntry> cache_entries() {
  const KernelPaths p = kernel_paths();
  const std::string key = key_material(p);
  std::vector<CacheEntry> out;
  std::error_code ec;
  for (fs::directory_iterator it(p.cache, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string folder = it->path().filename().string();
    if (!it->is_directory() || folder.find(".tmp.") != std::string::npos || folder == "compilers") continue;
    CacheEntry e;
    e.folder = it->path().string();
    e.set = folder.substr(0, folder.rfind('-'));
    e.problem = folder == e.set + "-" + hex(fnv1a(key)) ? entry_problem(it->path(), key)
                                                        : "built for another generator, header or compiler";
    e.valid = e.problem.empty();
    for (const fs::directory_entry& f : fs::recursive_directory_iterator(it->path(), ec)) {
      if (f.is_regular_file()) e.bytes += static_cast<long long>(f.file_size());
    }
    out.push_back(e);
  }
  std::sort(out.begin(), out.end(), [](const CacheEntry& a, const CacheEntry& b) { return a.folder < b.folder; });
  return out;
}

int clear_cache() {
  const fs::path cache = kernel_paths().cache;
  int n = 0;
  std::error_code ec;
  std::vector<fs::path> doomed;
  for (fs::directory_iterator it(cache, ec), end; !ec && it != end; it.increment(ec)) doomed.push_back(it->path());
  for (const fs::path& f : doomed) {
    const std::string name = f.filename().string();
    if (fs::is_directory(f) && name.find(".tmp.") == std::string::npos && name != "compilers") ++n;
    fs::remove_all(f, ec);
    if (ec) throw KernelError("cannot clear the kernel cache " + cache.string() + " (" + ec.message() + ")");
  }
  return n;
}

}   // namespace flexsim::kernels

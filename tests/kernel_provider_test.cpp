// Kernels built on demand (runtime/dynamics/kernel_provider.cpp), in a fresh cache folder made for
// this run: the shape set FLEXSIM_ONDEMAND_SET is built once before the tests (its time printed as
// a BENCHMARK line; kernels_test.cpp, compiled into this binary too, checks its kernels against the
// long-double reference as it checks the catalogue's); then a fresh process loads it from the
// cache, two processes build another shape set at once, a damaged entry is rebuilt, and an
// unwritable cache, a missing compiler and a body beyond the runtime's buffers say what to do.
// A child process is this binary with --child SET: it loads SET and prints the milliseconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "flexsim/kernel_provider.hpp"
#include "flexsim/kernels.hpp"

namespace gen = flexsim::generated;
namespace kernels = flexsim::kernels;
namespace fs = std::filesystem;

namespace {

fs::path g_cache;   // the run's fresh cache folder

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Child {
  std::string output;   // stdout and stderr
  int status = -1;
};

/// This binary with --child `set` under the shell assignments `env` (e.g. "FLEXSIM_KERNEL_CACHE=..."),
/// started in the background when `wait` is false (then finish_child reads it).
std::string child_command(const std::string& set, const std::string& env, const std::string& out) {
  return "env " + env + " " + fs::read_symlink("/proc/self/exe").string() + " --child " + set + " > " + out +
         " 2>&1; echo $? >> " + out;
}

Child read_child(const std::string& out) {
  std::ifstream in(out);
  Child c;
  for (std::string line; std::getline(in, line);) c.output += line + "\n";
  const std::size_t last = c.output.rfind('\n', c.output.size() - 2);
  c.status = std::atoi(c.output.c_str() + (last == std::string::npos ? 0 : last + 1));
  return c;
}

Child run_child(const std::string& set, const std::string& env, const std::string& tag) {
  const std::string out = (g_cache / (tag + ".out")).string();
  EXPECT_EQ(std::system(child_command(set, env, out).c_str()), 0);
  return read_child(out);
}

std::string cache_env(const fs::path& cache) { return "FLEXSIM_KERNEL_CACHE=" + cache.string(); }

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A small shape set for the tests of the cache's mechanics (seconds to build).
const char* kSmall = "platform_s1_r0";

// The best of three fresh processes: the load's own cost, not the shared machine's scheduling.
TEST(KernelProvider, AFreshProcessLoadsTheBuiltKernelsFromTheCacheIn50ms) {
  double ms = 1e9;
  for (int i = 0; i < 3; ++i) {
    const Child c = run_child(FLEXSIM_ONDEMAND_SET, cache_env(g_cache), "load");
    ASSERT_EQ(c.status, 0) << c.output;
    EXPECT_EQ(count(c.output, "building"), 0) << c.output;
    ms = std::min(ms, std::atof(c.output.c_str()));
  }
  std::printf("BENCHMARK kernels_ondemand_cache_load_ms %.1f (best of 3; target < 50)\n", ms);
  EXPECT_LT(ms, 50.0);
}

TEST(KernelProvider, NamesAndSizesAreTheCatalogues) {
  for (const gen::BodyKernel& k : gen::body_kernels()) {
    const std::string set = kernels::shape_set_name(k.kind, k.s, k.r, k.telescopic);
    EXPECT_EQ(std::string(k.name).rfind(set, 0), 0u) << k.name;
    EXPECT_EQ(kernels::body_dofs(k.kind, k.s, k.r, k.telescopic, k.flex_joint), k.n) << k.name;
  }
}

TEST(KernelProvider, TwoProcessesBuildingTheSameKernelsBothSucceed) {
  const fs::path cache = g_cache / "concurrent";
  const std::string a = (g_cache / "a.out").string(), b = (g_cache / "b.out").string();
  const std::string both = "(" + child_command(kSmall, cache_env(cache), a) + ") & (" +
                           child_command(kSmall, cache_env(cache), b) + ") & wait";
  ASSERT_EQ(std::system(both.c_str()), 0);
  const Child ca = read_child(a), cb = read_child(b);
  EXPECT_EQ(ca.status, 0) << ca.output;
  EXPECT_EQ(cb.status, 0) << cb.output;
  EXPECT_EQ(count(ca.output + cb.output, "building it into"), 1) << ca.output << cb.output;   // one built
  EXPECT_EQ(kernels::load_shape_set(kSmall).bodies.size, 1u);
}

TEST(KernelProvider, ADamagedEntryIsRebuiltNotLoaded) {
  const fs::path cache = g_cache / "damaged";
  ASSERT_EQ(run_child(kSmall, cache_env(cache), "first").status, 0);
  fs::path object;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(cache)) {
    if (e.path().filename() == "kernels.so") object = e.path();
  }
  ASSERT_FALSE(object.empty());
  fs::resize_file(object, fs::file_size(object) / 2);   // a build cut short, a disk error
  const Child c = run_child(kSmall, cache_env(cache), "rebuilt");
  EXPECT_EQ(c.status, 0) << c.output;
  EXPECT_EQ(count(c.output, "checksum does not match"), 1) << c.output;
  const Child again = run_child(kSmall, cache_env(cache), "again");
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(count(again.output, "building"), 0) << again.output;
  // an upgrade of a tool of the generator (SymPy's file another time than at the build): rebuilt
  const fs::path tools = object.parent_path() / "tools.txt";
  std::ifstream in(tools);
  std::string path;
  long long size = 0, ns = 0;
  in >> path >> size >> ns;
  std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::ofstream(tools) << path << " " << size << " " << ns + 1 << rest;
  const Child upgraded = run_child(kSmall, cache_env(cache), "upgraded");
  EXPECT_EQ(upgraded.status, 0) << upgraded.output;
  EXPECT_EQ(count(upgraded.output, "SymPy, mpmath or Jinja2 changed since it was built"), 1) << upgraded.output;
}

// A change of the generator (one byte of codegen/) is another key: the old entry is not loaded.
TEST(KernelProvider, AChangedGeneratorIsAnotherEntry) {
  const fs::path cache = g_cache / "changed", codegen = g_cache / "codegen";
  ASSERT_EQ(run_child(kSmall, cache_env(cache), "before").status, 0);
  fs::copy(kernels::kernel_paths().codegen, codegen, fs::copy_options::recursive);
  std::ofstream(codegen / "shapes.py", std::ios::app) << "# changed\n";
  const Child c = run_child(kSmall, cache_env(cache) + " FLEXSIM_CODEGEN_DIR=" + codegen.string(), "after");
  EXPECT_EQ(c.status, 0) << c.output;
  EXPECT_EQ(count(c.output, "building it into"), 1) << c.output;
  int entries = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(cache)) {
    if (e.is_directory() && e.path().filename().string().rfind(kSmall, 0) == 0) ++entries;
  }
  EXPECT_EQ(entries, 2);
}

TEST(KernelProvider, AnUnwritableCacheSaysWhatToDo) {
  // under a regular file: no folder can be made there, whoever runs the test
  const Child c = run_child(kSmall, "FLEXSIM_KERNEL_CACHE=/etc/passwd/kernels", "unwritable");
  EXPECT_NE(c.status, 0);
  EXPECT_NE(c.output.find("cannot write the kernel cache /etc/passwd/kernels"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("set FLEXSIM_KERNEL_CACHE to a writable folder"), std::string::npos) << c.output;
}

TEST(KernelProvider, AMissingCompilerSaysWhatToDo) {
  const Child c = run_child(kSmall, cache_env(g_cache / "nocompiler") + " FLEXSIM_CXX=/nonexistent/c++", "nocxx");
  EXPECT_NE(c.status, 0);
  EXPECT_NE(c.output.find("no C++ compiler at '/nonexistent/c++'"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("set FLEXSIM_CXX"), std::string::npos) << c.output;
}

TEST(KernelProvider, ABodyBeyondTheRuntimesBuffersIsRefusedBeforeBuilding) {
  const int s = gen::kMaxBodyDofs;   // q~ = 3 + s > kMaxBodyDofs
  try {
    kernels::find_body(gen::BodyKind::Unit, s, 0, false, false);
    FAIL() << "no error";
  } catch (const kernels::KernelError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the runtime's buffers hold (" + std::to_string(gen::kMaxBodyDofs)),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(g_cache / (kernels::shape_set_name(gen::BodyKind::Unit, s, 0, false) + ".lock")));
}

TEST(KernelProvider, OnDemandOffRefusesWithTheRemedy) {
  setenv("FLEXSIM_KERNELS_ON_DEMAND", "0", 1);
  try {
    kernels::find_body(gen::BodyKind::Platform, gen::kMaxModes + 1, 0, false, false);
    ADD_FAILURE() << "no error";
  } catch (const kernels::KernelError& e) {
    EXPECT_NE(std::string(e.what()).find("FLEXSIM_KERNELS_ON_DEMAND=0 keeps it from being built"), std::string::npos)
        << e.what();
  }
  unsetenv("FLEXSIM_KERNELS_ON_DEMAND");
}

}   // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--child") {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      kernels::load_shape_set(argv[2]);
      std::printf("%.2f ms\n", ms_since(t0));
      return 0;
    } catch (const kernels::KernelError& e) {
      std::printf("KernelError: %s\n", e.what());
      return 3;
    }
  }
  char tmpl[] = "/tmp/flexsim-kernels-test-XXXXXX";
  g_cache = mkdtemp(tmpl);
  setenv("FLEXSIM_KERNEL_CACHE", g_cache.c_str(), 1);
  const auto t0 = std::chrono::steady_clock::now();
  kernels::load_shape_set(FLEXSIM_ONDEMAND_SET);   // the one build the tests share
  std::printf("BENCHMARK kernels_ondemand_first_build_s %.1f (%s; target <= 60)\n", ms_since(t0) / 1000,
              FLEXSIM_ONDEMAND_SET);
  ::testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  fs::remove_all(g_cache);
  return rc;
}

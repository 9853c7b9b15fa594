#include "dem/isa.hpp"

#include <atomic>
#include <cstdlib>
#include <stdexcept>

namespace augur::isa {

namespace {

Path detect() {
#if defined(AUGUR_NATIVE_BUILD) || !defined(__x86_64__)
  return Path::baseline;
#else
  __builtin_cpu_init();
#if defined(__clang__) && __clang_major__ < 16
  // clang 14 (the fuzz preset) knows no level names: the features that make them
  // (those it can test; F16C, MOVBE and LZCNT come with AVX2 + BMI2 on every such CPU)
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                  __builtin_cpu_supports("bmi2");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
#else
  const bool v3 = __builtin_cpu_supports("x86-64-v3"), v4 = __builtin_cpu_supports("x86-64-v4");
#endif
  if (v4) return Path::avx512;
  if (v3) return Path::avx2;
  return Path::baseline;
#endif
}

void check_supported(Path p) {
  if (static_cast<int>(p) > static_cast<int>(best()))
    throw std::invalid_argument(std::string("instruction-set path '") + name(p) + "' is not supported by this CPU (best: " +
                                name(best()) + ")");
}

// the path new simulations take; -1 until first asked
std::atomic<int> g_active{-1};

}  // namespace

const char* name(Path p) {
  switch (p) {
    case Path::avx512: return "avx512";
    case Path::avx2: return "avx2";
    case Path::baseline: break;
  }
  return "baseline";
}

bool native_build() {
#ifdef AUGUR_NATIVE_BUILD
  return true;
#else
  return false;
#endif
}

Path best() {
  static const Path p = detect();
  return p;
}

Path parse(const std::string& s) {
  for (Path p : {Path::baseline, Path::avx2, Path::avx512})
    if (s == name(p)) return p;
  throw std::invalid_argument("instruction-set path '" + s + "' is not known; choose one of: baseline, avx2, avx512");
}

Path active() {
  int a = g_active.load(std::memory_order_relaxed);
  if (a < 0) {
    Path p = best();
    if (const char* env = std::getenv("AUGUR_ISA"); env && *env) {
      try {
        p = parse(env);
        check_supported(p);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("AUGUR_ISA: ") + e.what());
      }
    }
    a = static_cast<int>(p);
    g_active.store(a, std::memory_order_relaxed);
  }
  return static_cast<Path>(a);
}

void set_active(Path p) {
  check_supported(p);
  g_active.store(static_cast<int>(p), std::memory_order_relaxed);
}

std::string describe() {
  if (native_build()) return "native (built with -march=native for the build machine; one path)";
  return std::string(name(active())) + " (best on this CPU: " + name(best()) +
         "; kernels built for avx512 = x86-64-v4, avx2 = x86-64-v3, baseline = x86-64)";
}

}  // namespace augur::isa

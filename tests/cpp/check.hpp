// The C++ tests' one harness: TEST_CASE("name") { ... } registers a case,
// CHECK, CHECK_EQ and CHECK_NEAR record a failure with its line and go on,
// TEST_MAIN() runs every case in file order and exits 1 when any failed or none
// is registered.
// It needs neither exceptions nor RTTI, so the controller's tests compile
// under the firmware's flags (CHECK_THROWS_WITH is for the host's tests).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace evite::test {

/// A registered case: its name and its function.
struct Case {
  const char* name;
  void (*fn)();
};

/// The most cases one test executable holds.
inline constexpr int kMaxCases = 64;

inline Case* cases() {
  static Case c[kMaxCases];
  return c;
}
inline int& case_count() {
  static int n = 0;
  return n;
}
inline int& failures() {
  static int f = 0;
  return f;
}

/// Registers a case at static initialisation (more than kMaxCases fail the run).
struct Register {
  Register(const char* name, void (*fn)()) {
    if (case_count() < kMaxCases) cases()[case_count()] = {name, fn};
    ++case_count();
  }
};

inline void fail(const char* file, int line, const char* what) {
  std::printf("  %s:%d: %s\n", file, line, what);
  ++failures();
}

/// Runs every case; 0 when every check passed, 1 otherwise (one line per case, then a summary). A file that
/// registers no case fails: it checked nothing.
inline int run_all() {
  if (case_count() == 0) {
    std::printf("no case registered: a test file that runs no case checks nothing\n");
    return 1;
  }
  if (case_count() > kMaxCases) {
    std::printf("%d cases, more than the harness holds (%d)\n", case_count(), kMaxCases);
    return 1;
  }
  int failed_cases = 0;
  for (int k = 0; k < case_count(); ++k) {
    const int before = failures();
    cases()[k].fn();
    const bool ok = failures() == before;
    failed_cases += ok ? 0 : 1;
    std::printf("%s %s\n", ok ? "PASS" : "FAIL", cases()[k].name);
  }
  std::printf("%d passed, %d failed\n", case_count() - failed_cases, failed_cases);
  return failed_cases == 0 ? 0 : 1;
}

}  // namespace evite::test

#define EVITE_CAT2(a, b) a##b
#define EVITE_CAT(a, b) EVITE_CAT2(a, b)
#define TEST_CASE(name)                                                                                     \
  static void EVITE_CAT(test_fn_, __LINE__)();                                                              \
  static ::evite::test::Register EVITE_CAT(test_reg_, __LINE__)(name, EVITE_CAT(test_fn_, __LINE__));     \
  static void EVITE_CAT(test_fn_, __LINE__)()

#define CHECK(cond) ((cond) ? (void)0 : ::evite::test::fail(__FILE__, __LINE__, "CHECK(" #cond ") failed"))

#define CHECK_EQ(a, b)                                                                                      \
  do {                                                                                                      \
    if (!((a) == (b))) {                                                                                    \
      char evite_buf_[256];                                                                                 \
      std::snprintf(evite_buf_, sizeof evite_buf_, "CHECK_EQ(%s, %s) failed: %.17g vs %.17g", #a, #b,       \
                    (double)(a), (double)(b));                                                              \
      ::evite::test::fail(__FILE__, __LINE__, evite_buf_);                                                  \
    }                                                                                                       \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                                                               \
  do {                                                                                                      \
    const double evite_a_ = (a), evite_b_ = (b);                                                            \
    if (!(std::fabs(evite_a_ - evite_b_) <= (tol))) {                                                       \
      char evite_buf_[256];                                                                                 \
      std::snprintf(evite_buf_, sizeof evite_buf_, "CHECK_NEAR(%s, %s, %s) failed: %.17g vs %.17g", #a, #b, \
                    #tol, evite_a_, evite_b_);                                                              \
      ::evite::test::fail(__FILE__, __LINE__, evite_buf_);                                                  \
    }                                                                                                       \
  } while (0)

#define CHECK_THROWS_WITH(expr, fragment)                                                                   \
  do {                                                                                                      \
    bool evite_thrown_ = false;                                                                             \
    try {                                                                                                   \
      expr;                                                                                                 \
    } catch (const std::exception& e) {                                                                     \
      evite_thrown_ = true;                                                                                 \
      if (std::string(e.what()).find(fragment) == std::string::npos) {                                      \
        const std::string evite_msg_ = std::string("message '") + e.what() + "' lacks '" + (fragment) + "'"; \
        ::evite::test::fail(__FILE__, __LINE__, evite_msg_.c_str());                                        \
      }                                                                                                     \
    }                                                                                                       \
    if (!evite_thrown_) ::evite::test::fail(__FILE__, __LINE__, #expr " did not throw");                    \
  } while (0)

#define TEST_MAIN() \
  int main() { return ::evite::test::run_all(); }

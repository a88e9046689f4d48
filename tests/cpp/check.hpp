// A minimal test harness: CHECK records failures, main() returns their count.
#pragma once

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace evite::test {

struct Case {
  const char* name;
  std::function<void()> fn;
};
inline std::vector<Case>& cases() {
  static std::vector<Case> c;
  return c;
}
inline int& failures() {
  static int f = 0;
  return f;
}
struct Register {
  Register(const char* name, std::function<void()> fn) { cases().push_back({name, std::move(fn)}); }
};

inline int run_all() {
  int failed_cases = 0;
  for (const Case& c : cases()) {
    const int before = failures();
    c.fn();
    const bool ok = failures() == before;
    failed_cases += ok ? 0 : 1;
    std::printf("%s %s\n", ok ? "PASS" : "FAIL", c.name);
  }
  std::printf("%d passed, %d failed\n", int(cases().size()) - failed_cases, failed_cases);
  return failed_cases == 0 ? 0 : 1;
}

}  // namespace evite::test

#define EVITE_CAT2(a, b) a##b
#define EVITE_CAT(a, b) EVITE_CAT2(a, b)
#define TEST_CASE(name)                                                              \
  static void EVITE_CAT(test_fn_, __LINE__)();                                       \
  static ::evite::test::Register EVITE_CAT(test_reg_, __LINE__)(name, EVITE_CAT(test_fn_, __LINE__)); \
  static void EVITE_CAT(test_fn_, __LINE__)()

#define CHECK(cond)                                                                  \
  do {                                                                               \
    if (!(cond)) {                                                                   \
      std::printf("  %s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #cond);         \
      ++::evite::test::failures();                                                   \
    }                                                                                \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                                        \
  do {                                                                               \
    const double evite_a_ = (a), evite_b_ = (b);                                     \
    if (!(std::fabs(evite_a_ - evite_b_) <= (tol))) {                                \
      std::printf("  %s:%d: CHECK_NEAR(%s, %s, %s) failed: %.9g vs %.9g\n", __FILE__, __LINE__, #a, #b, #tol, \
                  evite_a_, evite_b_);                                               \
      ++::evite::test::failures();                                                   \
    }                                                                                \
  } while (0)

#define CHECK_THROWS_WITH(expr, fragment)                                            \
  do {                                                                               \
    bool evite_thrown_ = false;                                                      \
    try {                                                                            \
      expr;                                                                          \
    } catch (const std::exception& e) {                                              \
      evite_thrown_ = true;                                                          \
      if (std::string(e.what()).find(fragment) == std::string::npos) {               \
        std::printf("  %s:%d: message '%s' lacks '%s'\n", __FILE__, __LINE__, e.what(), fragment); \
        ++::evite::test::failures();                                                 \
      }                                                                              \
    }                                                                                \
    if (!evite_thrown_) {                                                            \
      std::printf("  %s:%d: %s did not throw\n", __FILE__, __LINE__, #expr);         \
      ++::evite::test::failures();                                                   \
    }                                                                                \
  } while (0)

#define TEST_MAIN() \
  int main() { return ::evite::test::run_all(); }

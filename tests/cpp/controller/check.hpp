// A minimal check harness for the controller tests: CHECK records a
// failure with its line and goes on; a test's main returns report().
#pragma once

#include <cmath>
#include <cstdio>

namespace evite_test {

inline int& failures() {
  static int n = 0;
  return n;
}

inline void fail(const char* file, int line, const char* what) {
  std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, what);
  ++failures();
}

/// 0 when every check passed, 1 otherwise (printed summary).
inline int report(const char* name) {
  if (failures() == 0) {
    std::printf("%s: all checks passed\n", name);
    return 0;
  }
  std::fprintf(stderr, "%s: %d check(s) failed\n", name, failures());
  return 1;
}

}  // namespace evite_test

#define CHECK(cond) ((cond) ? (void)0 : ::evite_test::fail(__FILE__, __LINE__, #cond))
#define CHECK_EQ(a, b)                                                                          \
  do {                                                                                          \
    if (!((a) == (b))) {                                                                        \
      char buf_[256];                                                                           \
      std::snprintf(buf_, sizeof buf_, "%s == %s (%.17g vs %.17g)", #a, #b, (double)(a), (double)(b)); \
      ::evite_test::fail(__FILE__, __LINE__, buf_);                                             \
    }                                                                                           \
  } while (0)
#define CHECK_NEAR(a, b, tol)                                                                   \
  do {                                                                                          \
    if (!(std::fabs((double)(a) - (double)(b)) <= (tol))) {                                     \
      char buf_[256];                                                                           \
      std::snprintf(buf_, sizeof buf_, "|%s - %s| <= %g (%.17g vs %.17g)", #a, #b, (double)(tol), \
                    (double)(a), (double)(b));                                                  \
      ::evite_test::fail(__FILE__, __LINE__, buf_);                                             \
    }                                                                                           \
  } while (0)

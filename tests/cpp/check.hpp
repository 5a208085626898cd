#pragma once
// A minimal test harness for tblad's ctest executables: TEST(name) registers a case, the CHECK
// macros record failures with file:line and the values, main() prints "N passed, N failed".
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace tbladtest {
struct Case {
  const char* name;
  std::function<void()> fn;
};
inline std::vector<Case>& registry() {
  static std::vector<Case> r;
  return r;
}
inline int& failures() {
  static int f = 0;
  return f;
}
struct Register {
  Register(const char* n, std::function<void()> f) { registry().push_back({n, std::move(f)}); }
};
inline bool near(double a, double b, double tol) { return std::fabs(a - b) <= tol; }
}  // namespace tbladtest

#define TBLAD_CAT2(a, b) a##b
#define TBLAD_CAT(a, b) TBLAD_CAT2(a, b)
#define TEST(name)                                                                  \
  static void name();                                                               \
  static tbladtest::Register TBLAD_CAT(reg_, name)(#name, name);                    \
  static void name()

#define CHECK(cond)                                                                 \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::printf("  FAILED %s:%d: %s\n", __FILE__, __LINE__, #cond);               \
      ++tbladtest::failures();                                                      \
    }                                                                               \
  } while (0)

// |a - b| <= tol, printing both values on failure.
#define CHECK_NEAR(a, b, tol)                                                       \
  do {                                                                              \
    const double va_ = (a), vb_ = (b), vt_ = (tol);                                 \
    if (!tbladtest::near(va_, vb_, vt_)) {                                          \
      std::printf("  FAILED %s:%d: |%s - %s| = %.6g > %.6g (%.10g vs %.10g)\n",     \
                  __FILE__, __LINE__, #a, #b, std::fabs(va_ - vb_), vt_, va_, vb_); \
      ++tbladtest::failures();                                                      \
    }                                                                               \
  } while (0)

// |a - b| <= rel * |b|
#define CHECK_REL(a, b, rel) CHECK_NEAR(a, b, (rel) * std::fabs(b))

#define CHECK_THROWS(expr, type)                                                    \
  do {                                                                              \
    bool thrown_ = false;                                                           \
    try {                                                                           \
      expr;                                                                         \
    } catch (const type&) {                                                         \
      thrown_ = true;                                                               \
    } catch (...) {                                                                 \
    }                                                                               \
    if (!thrown_) {                                                                 \
      std::printf("  FAILED %s:%d: %s did not throw %s\n", __FILE__, __LINE__,      \
                  #expr, #type);                                                    \
      ++tbladtest::failures();                                                      \
    }                                                                               \
  } while (0)

int main() {
  int passed = 0, failed = 0;
  for (const auto& c : tbladtest::registry()) {
    const int before = tbladtest::failures();
    std::printf("[ RUN  ] %s\n", c.name);
    try {
      c.fn();
    } catch (const std::exception& e) {
      std::printf("  FAILED: uncaught exception: %s\n", e.what());
      ++tbladtest::failures();
    }
    if (tbladtest::failures() == before) {
      ++passed;
      std::printf("[  OK  ] %s\n", c.name);
    } else {
      ++failed;
      std::printf("[ FAIL ] %s\n", c.name);
    }
  }
  std::printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}

// base/check.h — CHECK and DCHECK for internal invariants: conditions that only a bug in Radiance itself can break.
//
// Bad input and a missing environment are not invariants: those return an Error (base/result.h) with the exit status
// the user is promised. A failed CHECK is a defect, so it says where, prints what was expected and aborts; it never
// dresses itself up as "bad input". DCHECK is the same in debug builds and compiles to nothing (its condition
// unevaluated) when NDEBUG is set, for checks on hot paths.
#pragma once
#include <cstdio>
#include <cstdlib>

namespace rad::detail {
[[noreturn]] inline void checkFailed(const char* file, int line, const char* condition, const char* why) {
  std::fprintf(stderr, "radiance: internal error at %s:%d: CHECK(%s) failed%s%s\n(this is a bug in Radiance; please "
               "report it with the command line that led here)\n", file, line, condition, why[0] ? ": " : "", why);
  std::fflush(stderr);
  std::abort();
}
}  // namespace rad::detail

// CHECK(condition) or CHECK(condition, "why it must hold")
#define RADIANCE_CHECK_IMPL(condition, why)                                            \
  do {                                                                                 \
    if (!(condition)) ::rad::detail::checkFailed(__FILE__, __LINE__, #condition, why); \
  } while (false)
#define CHECK(...) RADIANCE_CHECK_SELECT(__VA_ARGS__, RADIANCE_CHECK2, RADIANCE_CHECK1, unused)(__VA_ARGS__)
#define RADIANCE_CHECK_SELECT(a, b, name, ...) name
#define RADIANCE_CHECK1(condition) RADIANCE_CHECK_IMPL(condition, "")
#define RADIANCE_CHECK2(condition, why) RADIANCE_CHECK_IMPL(condition, why)

#ifdef NDEBUG
#define DCHECK(...) \
  do {              \
  } while (false)
#else
#define DCHECK(...) CHECK(__VA_ARGS__)
#endif

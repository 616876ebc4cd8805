#pragma once
// Test sizes by build kind. The AddressSanitizer + UndefinedBehaviorSanitizer build runs the same
// tests ~10x slower; heavy tests run fewer or smaller cases there (the same code paths, so memory
// errors and undefined behaviour are still found), and the full sizes in the Release pass.
// tests/CMakeLists.txt defines TEBENCH_SANITIZER_BUILD for the test programs of that build.

namespace tebench::testing {

#ifdef TEBENCH_SANITIZER_BUILD
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif

// `release` in the Release pass, `sanitizer` in the sanitizer build.
template <typename T>
constexpr T bySize(T release, T sanitizer) {
  return kSanitizerBuild ? sanitizer : release;
}

}  // namespace tebench::testing

// First statement of an accuracy study (convergence orders, agreement between methods at tight
// tolerances, many random instances of one method): its code paths are run by smaller tests and by
// the random regression, so the sanitizer build skips it and the Release pass runs it.
#define TEBENCH_RELEASE_PASS_ONLY()                                                          \
  if (::tebench::testing::kSanitizerBuild)                                                   \
  GTEST_SKIP() << "accuracy study: run in the Release pass only (tests/testing/test_size.h)"

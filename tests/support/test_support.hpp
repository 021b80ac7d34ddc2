// Helpers shared by the tests: where the real meshes are, and how a test reports
// that it skipped (part of) its checks.
#pragma once

#include <string>

namespace lrc::test {

// ../shared/meshes (or $LRC_MESHES); empty string when the folder is absent.
std::string shared_meshes_dir();
// Full path of a shared mesh, or empty when absent: then the running test case is
// recorded as skipped (skip()) and the caller must not assert on that mesh.
std::string shared_mesh(const std::string& file_name);

// Records the running test case as (partly) skipped, with a MESSAGE giving why.
// doctest 2.4 has no run-time skip: test_main.cpp prints, after doctest's summary,
// "lrc_tests: N test cases skipped ..." with their names, so a run without the
// shared meshes does not read as if those tests had passed.
void skip(const std::string& why);
// How many distinct test cases called skip() so far, and their names, one a line.
int skipped_count();
std::string skipped_names();

// Whether this build runs under AddressSanitizer (gcc or clang): its quarantine
// keeps freed memory resident and its shadow needs more address space than a
// ulimit -v, so memory checks skip there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

}  // namespace lrc::test

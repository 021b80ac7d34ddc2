// The doctest main of lrc_tests, plus the skip report: after doctest's summary it
// prints how many test cases skipped (part of) their checks (lrc::test::skip(),
// e.g. shared meshes absent) and which, so a skip never reads as a pass.
#define DOCTEST_CONFIG_IMPLEMENT
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>

namespace lrc::test {
void set_current_test_case(const std::string& name);
}

namespace {

// Tells test_support.cpp which test case is running, so skip() can name it.
struct CurrentCase : doctest::IReporter {
  explicit CurrentCase(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats&) override {}
  void test_case_start(const doctest::TestCaseData& t) override {
    lrc::test::set_current_test_case(t.m_name);
  }
  void test_case_reenter(const doctest::TestCaseData&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};

}  // namespace

DOCTEST_REGISTER_LISTENER("lrc_current_case", 1, CurrentCase);

int main(int argc, char** argv) {
  doctest::Context context(argc, argv);
  const int result = context.run();
  if (context.shouldExit()) return result;
  const int skipped = lrc::test::skipped_count();
  std::printf("%s", lrc::test::skipped_names().c_str());
  std::printf(
      "%s: %d test case%s skipped all or part of their checks at run time (see their \"skipped:\" "
      "messages)\n",
      argc > 0 ? std::strrchr(argv[0], '/') ? std::strrchr(argv[0], '/') + 1 : argv[0] : "tests", skipped,
      skipped == 1 ? "" : "s");
  return result;
}

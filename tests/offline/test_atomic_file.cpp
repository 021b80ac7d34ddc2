// The one atomic writer every tool uses (tools/atomic_file.hpp): unique
// temporaries, nothing left behind on failure or on SIGTERM, a refused check keeps
// the old file, and concurrent lrc-pose runs with the same -o leave one complete output.
#include "atomic_file.hpp"

#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "offline_files.hpp"

#include "support/cli_run.hpp"

#include <doctest/doctest.h>

#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

using lrc::test::quote;
using lrc::test::TempDir;
const std::string kBake = LRC_BINARY_DIR "/offline/lrc-bake";
const std::string kPose = LRC_BINARY_DIR "/runtime/lrc-pose";

// dir/bar.lrc: make_bar(segments, rings) baked by lrc-bake with one ROI "bend" and its handle "tip".
void bake_bar(const TempDir& dir, int segments, int rings) {
  REQUIRE(lrc::test::file_exists(kBake));
  const lrc::offline::Mesh bar = lrc::offline::make_bar(segments, rings, 0.1, 1.0);
  lrc::tools::write_obj_file(dir / "bar.obj", bar.positions, bar.faces);
  lrc::test::write_file(
      dir / "spec.json",
      R"({"rois": [{"name": "bend", "region": {"sphere": {"center": [0, 0, 1], "radius": 0.6}},
      "handles": [{"name": "tip", "select": {"sphere": {"center": [0, 0, 1], "radius": 0.15}}}]}]})");
  const auto baked = lrc::test::run_tool(kBake, dir,
                                         quote(dir / "bar.obj") + " --spec " + quote(dir / "spec.json") +
                                             " -o " + quote(dir / "bar.lrc") + " --quiet");
  REQUIRE_MESSAGE(baked.code == 0, baked.err);
}

}  // namespace

TEST_CASE("atomic file: writes the bytes, leaves no temporary, honours the umask") {
  TempDir dir;
  const std::string path = dir / "out.bin";
  CHECK(lrc::tools::write_file_atomically(path, "hello", 5).empty());
  CHECK(lrc::test::read_file(path) == "hello");
  CHECK(lrc::tools::write_file_atomically(path, "second", 6).empty());
  CHECK(lrc::test::read_file(path) == "second");
  CHECK(dir.files() == std::vector<std::string>{"out.bin"});
  struct stat st;
  REQUIRE(::stat(path.c_str(), &st) == 0);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  CHECK((st.st_mode & 0777) == (0666 & ~mask));  // not mkstemp's 0600
}

TEST_CASE("atomic file: a failed check or a missing folder keeps the old file and leaves nothing") {
  TempDir dir;
  const std::string path = dir / "out.bin";
  lrc::test::write_file(path, "old");
  std::string seen;
  const std::string problem = lrc::tools::write_file_atomically(path, "new", 3, [&](const std::string& temp) {
    seen = lrc::test::read_file(temp);  // the check sees the complete, flushed temporary
    return std::string("refused by the check");
  });
  CHECK(seen == "new");
  CHECK(problem.find("refused by the check") != std::string::npos);
  CHECK(lrc::test::read_file(path) == "old");
  CHECK(dir.files() == std::vector<std::string>{"out.bin"});
  CHECK(lrc::tools::write_file_atomically(dir / "missing/out.bin", "x", 1).find("missing") !=
        std::string::npos);
  CHECK(dir.files() == std::vector<std::string>{"out.bin"});
}

TEST_CASE("atomic file: SIGTERM while the temporary exists removes it (issue 10 item 8)") {
  TempDir dir;
  const std::string path = dir / "big.lrc";
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::signal(SIGTERM, SIG_DFL);  // a plain tool process: not doctest's crash reporter
    lrc::tools::AtomicFile out(path);
    if (!out.file() || std::fputs("partial", out.file()) < 0 || std::fflush(out.file()) != 0) ::_exit(3);
    ::raise(SIGTERM);  // as if killed mid-write
    ::_exit(4);        // not reached: the handler re-raises with the default disposition
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);
  CHECK(dir.files().empty());  // neither big.lrc nor big.lrc.tmp-*
  // Outside a write the program's own disposition is back (the handler is installed only while a temporary
  // exists).
  struct sigaction now;
  REQUIRE(::sigaction(SIGINT, nullptr, &now) == 0);
  void (*const before)(int) = now.sa_handler;
  { lrc::tools::AtomicFile probe(dir / "probe"); }
  REQUIRE(::sigaction(SIGINT, nullptr, &now) == 0);
  CHECK(reinterpret_cast<uintptr_t>(now.sa_handler) == reinterpret_cast<uintptr_t>(before));
}

TEST_CASE(
    "atomic file: concurrent lrc-pose runs with the same -o leave one complete output (issue 10 item 6)") {
  REQUIRE(lrc::test::file_exists(kPose));
  TempDir dir;
  bake_bar(dir, 32, 200);  // ~6,400 vertices: each write takes long enough that a fixed OUT.tmp name
                           // is corrupt in ~40% of trials
  // Each writer poses differently, so the final file must equal exactly one writer's output.
  constexpr int kWriters = 12;
  auto args = [&](int k, const std::string& out) {
    return quote(dir / "bar.lrc") + " --handle bend/tip --translate " + std::to_string(0.01 * k) +
           ",0,0 -o " + quote(out);
  };
  std::set<std::string> expected;
  for (int k = 0; k < kWriters; ++k) {
    const auto r = lrc::test::run_tool(kPose, dir, args(k, dir / ("single" + std::to_string(k) + ".obj")));
    REQUIRE_MESSAGE(r.code == 0, r.err);
    expected.insert(lrc::test::read_file(dir / ("single" + std::to_string(k) + ".obj")));
  }
  REQUIRE(expected.size() == size_t(kWriters));
  for (int trial = 0; trial < 10; ++trial) {
    std::string script = "fail=0; ";
    for (int k = 0; k < kWriters; ++k)
      script += quote(kPose) + " " + args(k, dir / "shared.obj") + " & p=\"$p $!\"; ";
    script += "for j in $p; do wait $j || fail=1; done; exit $fail";
    const auto r = lrc::test::run_tool("sh", dir, "-c " + quote(script));
    CHECK_MESSAGE(r.code == 0, r.err);
    CHECK_MESSAGE(expected.count(lrc::test::read_file(dir / "shared.obj")) == 1,
                  "trial " << trial << ": the output is no writer's complete output");
    for (const std::string& f : dir.files())
      CHECK_MESSAGE(f.find(".tmp") == std::string::npos, "left behind: " << f);
  }
}

TEST_CASE("lrc-pose: -o naming the asset or a --def file is refused (issue 10 item 8)") {
  TempDir dir;
  bake_bar(dir, 8, 12);
  lrc::test::write_file(dir / "m.def", "1 0 0 0\n0 1 0 0\n0 0 1 0.1\n0 0 0 1\n");
  const std::string asset = lrc::test::read_file(dir / "bar.lrc"), def = lrc::test::read_file(dir / "m.def");
  const auto same_asset =
      lrc::test::run_tool(kPose, dir, quote(dir / "bar.lrc") + " -o " + quote(dir.path + "/./bar.lrc"));
  CHECK(same_asset.code == 1);
  CHECK(same_asset.err.find("is the input") != std::string::npos);
  const auto same_def = lrc::test::run_tool(kPose, dir,
                                            quote(dir / "bar.lrc") + " --handle bend/tip --def " +
                                                quote(dir / "m.def") + " -o " + quote(dir / "m.def"));
  CHECK(same_def.code == 1);
  CHECK(same_def.err.find("is the input") != std::string::npos);
  CHECK(lrc::test::read_file(dir / "bar.lrc") == asset);
  CHECK(lrc::test::read_file(dir / "m.def") == def);
}

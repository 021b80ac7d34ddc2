// Running the project's command-line tools from tests: a scratch folder removed at
// the end, and one run of a tool with its exit code, stdout and stderr.
#pragma once

#include <string>
#include <vector>

namespace lrc::test {

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& bytes);
bool file_exists(const std::string& path);

// A fresh folder under /tmp (created with mkdtemp), removed with its files at the end.
struct TempDir {
  std::string path;
  explicit TempDir(const std::string& prefix = "lrc-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return path + "/" + name; }
  std::vector<std::string> files() const;  // plain names, without dot files, sorted
};

struct ToolRun {
  int code = -1;  // exit status; 128 + signal when killed
  std::string out, err;
};

// Runs `tool` (a path) with `args` (passed to the shell as written: quote paths
// with quote()), capturing stdout and stderr in files of `scratch`, which are then removed.
ToolRun run_tool(const std::string& tool, const TempDir& scratch, const std::string& args);
std::string quote(const std::string& s);

}  // namespace lrc::test

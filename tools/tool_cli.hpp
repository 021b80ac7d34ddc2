// What every lrc command-line tool says the same way: `--version` (the runtime's
// release version and the asset format version it reads), the lower-case
// extension of an output path, and `--flag=value` read as `--flag value`.
// Header-only; the tools link lrc::runtime.
#pragma once

#include "lrc/lrc.hpp"

#include <cctype>
#include <cstdio>
#include <string>
#include <vector>

namespace lrc::tools {

// "lrc-bake 0.1.0 (asset format 1)\n": what `TOOL --version` prints to stdout.
inline std::string version_line(const std::string& tool) {
  return tool + " " + lrc::version_string() + " (asset format " + std::to_string(lrc::kFormatVersion) + ")\n";
}

// "obj" for "out/Mesh.OBJ"; empty when the file name has no extension.
inline std::string lower_extension(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// `s` as a JSON string literal (quotes, backslashes and control characters escaped).
inline std::string json_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
      out += esc;
    } else
      out += c;
  }
  return out + "\"";
}

// The command line with every `--flag=value` split into `--flag` and `value` (at the
// first '='), so each tool's loop, which reads a flag's value from the next argument,
// takes both spellings, as GNU tools do. Only arguments that start with "--" and have
// a name before the '=' are split; "-o=x", "--=x", positional paths and values are
// passed through. A flag that takes no value, given one ("--quiet=1"), leaves the
// value as an argument of its own, which the tool refuses as unexpected.
//   int main(int argc, char** argv) {
//     lrc::tools::SplitFlagValues split(argc, argv);
//     argc = split.argc(), argv = split.argv();
class SplitFlagValues {
 public:
  SplitFlagValues(int argc, char** argv) {
    for (int i = 0; i < argc; ++i) {
      const std::string a = argv[i];
      const size_t eq = a.find('=');
      if (i > 0 && a.size() > 2 && a.compare(0, 2, "--") == 0 && eq != std::string::npos && eq > 2) {
        words_.push_back(a.substr(0, eq));
        words_.push_back(a.substr(eq + 1));
      } else {
        words_.push_back(a);
      }
    }
    for (std::string& w : words_) pointers_.push_back(&w[0]);
    pointers_.push_back(nullptr);  // argv[argc] is null, as main's is
  }
  SplitFlagValues(const SplitFlagValues&) = delete;
  SplitFlagValues& operator=(const SplitFlagValues&) = delete;
  int argc() const { return int(words_.size()); }
  char** argv() { return pointers_.data(); }

 private:
  std::vector<std::string> words_;
  std::vector<char*> pointers_;
};

}  // namespace lrc::tools

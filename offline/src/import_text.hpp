// Private helpers for the text formats (OBJ, OFF, PLY header and ASCII body):
// line-by-line reading that knows its line number and byte offset.
#pragma once

#include <string_view>
#include <vector>

namespace lrc::offline::detail {

inline std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}

  // The next line without its "\n" / "\r\n"; false at the end of the text.
  bool next(std::string_view& line) {
    if (offset_ >= text_.size()) return false;
    size_t end = text_.find('\n', offset_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(offset_, end - offset_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    offset_ = end + 1;
    ++line_number_;
    return true;
  }

  // The next line with content once '#' comments are removed, split into tokens.
  bool next_tokens(std::vector<std::string_view>& tokens) {
    std::string_view line;
    while (next(line)) {
      const size_t hash = line.find('#');
      tokens = split_whitespace(hash == std::string_view::npos ? line : line.substr(0, hash));
      if (!tokens.empty()) return true;
    }
    return false;
  }

  size_t line_number() const { return line_number_; }  // of the line last returned
  size_t offset() const { return offset_ < text_.size() ? offset_ : text_.size(); }  // just past it

 private:
  std::string_view text_;
  size_t offset_ = 0;
  size_t line_number_ = 0;
};

}  // namespace lrc::offline::detail

// A bracket-depth scan of JSON text, run before any parser sees it: nlohmann's and
// tinygltf's conversion, copy, compare and destroy are recursive, so a document
// nested tens of thousands deep overflows the stack inside them.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace lrc::offline::detail {

// The byte offset of the first '[' or '{' (outside strings) that opens level
// `limit + 1`, or std::string_view::npos when the text nests at most `limit` deep.
// Linear in the text; unbalanced or invalid JSON is left to the parser.
inline size_t json_nesting_overflow(std::string_view text, size_t limit) {
  size_t depth = 0;
  bool in_string = false, escaped = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::string_view::npos;
}

inline std::string json_nesting_message(size_t limit, size_t at) {
  return "JSON nested deeper than " + std::to_string(limit) + " levels (at byte " + std::to_string(at) + ")";
}

}  // namespace lrc::offline::detail

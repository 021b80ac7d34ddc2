// Atomic file replacement for every lrc tool (lrc-pose, lrc-bake, lrc-morph,
// lrc-make-samples, the demo). Not part of the installed runtime: the static
// library lrc_tool_support (tools/), which the runtime/ and offline/ tools and the demo link.
//
// Contract: the destination either keeps its old content or gets the complete new
// content, never a mix, even with several processes writing the same path at once
// (each writes its own temporary, created like mkstemp in the destination's folder,
// and the last rename wins) or when a writer dies. The temporary is fsync'ed before
// the rename, removed on every failure, and removed when the process gets SIGINT or
// SIGTERM while it exists (the handler, installed only while some AtomicFile is
// alive, unlinks it, then re-raises the signal with the previous disposition).
// No exceptions: errors come back as a message.
#pragma once

#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>

namespace lrc::tools {

class AtomicFile {
 public:
  // Creates "<path>.tmp-XXXXXX" (unique, mode 0666 & ~umask) next to `path`; on failure file() is null
  // and error() says why.
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // removes the temporary unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* file() const { return file_; }
  const std::string& temp_path() const { return temp_; }
  const std::string& error() const { return error_; }

  // Flushes, fsyncs and closes the temporary, runs `check` on it (a non-empty return
  // is an error that keeps the destination untouched), then renames it over the
  // destination. Returns "" on success, else a message naming the destination; the
  // temporary is gone either way.
  std::string commit(const std::function<std::string(const std::string& temp_path)>& check = {});

 private:
  void discard();
  std::string path_, temp_, error_;
  std::FILE* file_ = nullptr;
  int slot_ = -1;          // the signal-cleanup slot holding temp_, or -1
  bool handlers_ = false;  // this file holds a reference on the SIGINT/SIGTERM handler
};

// One call: `size` bytes of `data` to `path` through an AtomicFile. Returns "" or the error.
std::string write_file_atomically(const std::string& path, const void* data, size_t size,
                                  const std::function<std::string(const std::string& temp_path)>& check = {});

// True when `a` and `b` name the same existing file (same device and inode, so
// "x", "./x" and a symbolic link to x all match). False when either does not exist.
bool same_file(const std::string& a, const std::string& b);

}  // namespace lrc::tools

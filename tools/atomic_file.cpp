#include "atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include <fcntl.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

namespace lrc::tools {
namespace {

// Temporaries that a SIGINT / SIGTERM must remove. The handler reads only these
// static buffers and lock-free atomics, and calls only unlink, sigaction and raise
// (all async-signal-safe).
constexpr int kSlots = 8;
constexpr size_t kPathCapacity = 4096;
char g_paths[kSlots][kPathCapacity];
std::atomic<int> g_used[kSlots];                   // 0 free, 1 being filled, 2 holds a path
struct sigaction g_previous_int, g_previous_term;  // restored by the handler before it re-raises
std::mutex g_handlers_mutex;
int g_handler_users = 0;  // AtomicFiles alive: the handler is installed while this is > 0

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (int k = 0; k < kSlots; ++k)
    if (g_used[k].load() == 2) ::unlink(g_paths[k]);
  ::sigaction(sig, sig == SIGINT ? &g_previous_int : &g_previous_term, nullptr);
  ::raise(sig);
}

// Installed while a temporary exists and restored after, so handlers installed by
// the program in between (a test framework's, say) are chained, not lost.
void retain_handlers() {
  std::lock_guard<std::mutex> lock(g_handlers_mutex);
  if (g_handler_users++ > 0) return;
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = remove_temporaries_and_reraise;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, &g_previous_int);
  ::sigaction(SIGTERM, &action, &g_previous_term);
}

void release_handlers() {
  std::lock_guard<std::mutex> lock(g_handlers_mutex);
  if (--g_handler_users > 0) return;
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
}

// A slot holding `path`, or -1 when all are taken (the file is then not removed on a signal).
int claim_slot(const std::string& path) {
  if (path.size() >= kPathCapacity) return -1;
  for (int k = 0; k < kSlots; ++k) {
    int expected = 0;
    if (g_used[k].compare_exchange_strong(expected, 1)) {
      std::memcpy(g_paths[k], path.c_str(), path.size() + 1);
      g_used[k].store(2);
      return k;
    }
  }
  return -1;
}

void release_slot(int slot) {
  if (slot >= 0) g_used[slot].store(0);
}

std::string folder_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  if (path_.empty() || path_.back() == '/') {
    error_ = "\"" + path_ + "\" is not a file name";
    return;
  }
  std::string pattern =
      path_ + ".tmp-XXXXXX";  // in the destination's folder, so the rename stays on one file system
  // SIGINT and SIGTERM wait while the file is created and registered, so that no
  // moment has a temporary the handler does not know.
  sigset_t block, previous;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  ::pthread_sigmask(SIG_BLOCK, &block, &previous);
  retain_handlers();
  handlers_ = true;
  const int fd = ::mkstemp(&pattern[0]);
  const int saved_errno = errno;
  if (fd >= 0) {
    temp_ = pattern;
    slot_ = claim_slot(temp_);
  }
  ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (fd < 0) {
    error_ = path_ + ": cannot create temporary file in " + folder_of(path_) + " (" +
             std::strerror(saved_errno) + ")";
    return;
  }
  // mkstemp makes the file 0600; give the result the mode a plain fopen would have.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  (void)::fchmod(fd, 0666 & ~mask);
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    ::close(fd);
    error_ = path_ + ": cannot open " + temp_;
    discard();
  }
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  release_slot(slot_);
  slot_ = -1;
  if (handlers_) release_handlers();
  handlers_ = false;
}

std::string AtomicFile::commit(const std::function<std::string(const std::string&)>& check) {
  if (!file_) return error_.empty() ? path_ + ": already committed" : error_;
  const bool flushed = std::fflush(file_) == 0 && !std::ferror(file_) && ::fsync(::fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  std::string problem;
  if (!flushed || !closed)
    problem = path_ + ": write failed (" + std::strerror(errno) + "); nothing was written";
  if (problem.empty() && check) {
    const std::string refused = check(temp_);
    if (!refused.empty()) problem = path_ + ": " + refused + "; nothing was written";
  }
  if (problem.empty() && std::rename(temp_.c_str(), path_.c_str()) != 0)
    problem = path_ + ": cannot rename " + temp_ + " into place (" + std::strerror(errno) +
              "); nothing was written";
  if (problem.empty()) {
    temp_.clear();  // renamed: nothing left to remove
    const int dir = ::open(folder_of(path_).c_str(), O_RDONLY);
    if (dir >= 0) {
      (void)::fsync(dir);  // make the rename durable; best effort
      ::close(dir);
    }
  }
  discard();
  return problem;
}

std::string write_file_atomically(const std::string& path, const void* data, size_t size,
                                  const std::function<std::string(const std::string&)>& check) {
  AtomicFile out(path);
  if (!out.file()) return out.error();
  if (size && std::fwrite(data, 1, size, out.file()) != size)
    return path + ": write failed (" + std::strerror(errno) + "); nothing was written";
  return out.commit(check);
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace lrc::tools

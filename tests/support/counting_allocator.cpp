// Replaced global operator new/delete for lrc_tests (see counting_allocator.hpp).
// A program may replace these only once, so this is the single definition.
#include "support/counting_allocator.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

namespace {

// Plain thread_local PODs: no dynamic initialization, safe inside operator new.
thread_local bool t_enabled = false;
thread_local uint64_t t_allocations = 0, t_deallocations = 0, t_bytes = 0;

void* allocate(size_t size, size_t alignment, bool nothrow) {
  if (size == 0) size = 1;
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else if (posix_memalign(&p, alignment, size) != 0) {
    p = nullptr;
  }
  if (t_enabled) ++t_allocations, t_bytes += size;
  if (!p && !nothrow) throw std::bad_alloc();
  return p;
}

void release(void* p) {
  if (!p) return;
  if (t_enabled) ++t_deallocations;
  std::free(p);
}

}  // namespace

void* operator new(size_t n) { return allocate(n, 0, false); }
void* operator new[](size_t n) { return allocate(n, 0, false); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return allocate(n, 0, true); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return allocate(n, 0, true); }
void* operator new(size_t n, std::align_val_t a) { return allocate(n, size_t(a), false); }
void* operator new[](size_t n, std::align_val_t a) { return allocate(n, size_t(a), false); }
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, size_t(a), true);
}
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, size_t(a), true);
}

void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete(void* p, size_t) noexcept { release(p); }
void operator delete[](void* p, size_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { release(p); }

namespace lrc::test {

CountingScope::CountingScope() : start_(thread_allocation_totals()), was_enabled_(t_enabled) {
  t_enabled = true;
}
CountingScope::~CountingScope() { t_enabled = was_enabled_; }

AllocationCounts CountingScope::counts() const {
  const AllocationCounts now = thread_allocation_totals();
  return {now.allocations - start_.allocations, now.deallocations - start_.deallocations,
          now.bytes - start_.bytes};
}

AllocationCounts thread_allocation_totals() { return {t_allocations, t_deallocations, t_bytes}; }

size_t resident_kib() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  size_t kib = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, "VmRSS:", 6) == 0) kib = size_t(std::strtoull(line + 6, nullptr, 10));
  std::fclose(f);
  return kib;
}

}  // namespace lrc::test

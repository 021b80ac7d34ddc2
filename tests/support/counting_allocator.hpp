// Counts global operator new/delete calls of the calling thread while a
// CountingScope is alive. The replaced operators (every variant: plain, array,
// nothrow, aligned, sized) live in counting_allocator.cpp, defined exactly once
// for the whole lrc_tests binary. Outside a scope they only forward to malloc/free.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lrc::test {

struct AllocationCounts {
  uint64_t allocations = 0;    // operator new (any variant) calls
  uint64_t deallocations = 0;  // operator delete (any variant) calls with a non-null pointer
  uint64_t bytes = 0;          // bytes requested by the counted allocations
};

// Counting is per thread and nests: the innermost scope's counts() are its own.
class CountingScope {
 public:
  CountingScope();
  ~CountingScope();
  CountingScope(const CountingScope&) = delete;
  CountingScope& operator=(const CountingScope&) = delete;
  AllocationCounts counts() const;

 private:
  AllocationCounts start_;
  bool was_enabled_;
};

// Totals of this thread over every scope so far (monotonic).
AllocationCounts thread_allocation_totals();

// Resident set size of this process in KiB (VmRSS of /proc/self/status), 0 if unknown.
size_t resident_kib();

}  // namespace lrc::test

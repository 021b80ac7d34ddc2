// load_asset(): one allocation holding the Asset, a copy of the file and the
// derived tables; parse_asset() checks the copy (asset_checks.cpp) before the
// derived tables are built from it (derived_tables.cpp).
#include "asset_checks.hpp"
#include "asset_impl.hpp"
#include "derived_tables.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>

namespace lrc {

namespace {

// Every block is 64-aligned (the contract caps `alignment` at 64), so the
// deallocation, which is not told the alignment, always matches the allocation.
constexpr size_t kDefaultAlignment = 64;
void* default_allocate(size_t size, size_t alignment, void*) {
  return ::operator new(size, std::align_val_t(alignment > kDefaultAlignment ? alignment : kDefaultAlignment),
                        std::nothrow);
}
void default_deallocate(void* p, void*) { ::operator delete(p, std::align_val_t(kDefaultAlignment)); }

Allocator resolve(const Allocator* a) {
  if (a && a->allocate && a->deallocate) return *a;
  Allocator d;
  d.allocate = default_allocate;
  d.deallocate = default_deallocate;
  return d;
}

// Larger inputs are refused before any allocation: 1 TiB, or on 32-bit targets
// SIZE_MAX / 64 (64 MiB), since the one allocation reserves up to about 57 times the
// file (derived_tables.hpp) for tables sized from its counts, and that sum must not wrap in size_t.
constexpr uint64_t kMaxAssetBytes = std::min<uint64_t>(uint64_t(1) << 40, SIZE_MAX / 64);

constexpr size_t align_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

}  // namespace

Status load_asset(const void* data, size_t size, Asset** out, const Allocator* allocator) {
  if (!out) return Status::invalid_argument;
  *out = nullptr;
  if (!data || size == 0) return Status::invalid_argument;
  if (size > kMaxAssetBytes) return Status::bad_header;
  const Allocator alloc = resolve(allocator);

  // One allocation: [Asset | file bytes | derived tables], each part from a 64-byte
  // boundary, the tables sized from the file's own (not yet checked) counts.
  format::Header peek{};
  if (size >= sizeof peek) std::memcpy(&peek, data, sizeof peek);
  const format::Counts peeked = peek_counts(static_cast<const uint8_t*>(data), size, peek);
  const DerivedLayout layout = plan_derived_tables(peeked, peek.scalar_size, size);
  const size_t head = align_up(sizeof(Asset), 64);
  const size_t file_part = align_up(size, 64);
  void* block = alloc.allocate(head + file_part + layout.total, 64, alloc.user);
  if (!block) return Status::out_of_memory;
  uint8_t* base = static_cast<uint8_t*>(block);
  uint8_t* bytes = base + head;
  std::memcpy(bytes, data, size);

  Asset* a = new (base) Asset();
  a->allocator = alloc;
  a->allocation = block;
  Status st = parse_asset(bytes, size, *a, alloc);
  if (st == Status::ok) st = build_derived_tables(*a, bytes + file_part, layout, size, alloc);
  if (st != Status::ok) {  // nothing was published: give the one block back
    a->~Asset();
    alloc.deallocate(block, alloc.user);
    return st;
  }
  const detail::SolveKernels kernels = detail::solve_kernels_for_cpu();  // one CPUID check per load
  a->solve4 = kernels.single;
  a->solve4_many = kernels.many;
  a->rhs_compact4 = kernels.rhs_compact;
  *out = a;
  return Status::ok;
}

Status load_asset_file(const char* path, Asset** out, const Allocator* allocator) {
  if (!out) return Status::invalid_argument;
  *out = nullptr;
  if (!path) return Status::invalid_argument;
  std::FILE* f = std::fopen(path, "rb");
  if (!f) return Status::io_error;
  // fopen succeeds on a directory on POSIX, and its "length" from ftell is
  // LONG_MAX: read one byte first (a directory fails with EISDIR), and never
  // allocate for a length load_asset() would refuse anyway.
  Status st = Status::io_error;
  const int first = std::fgetc(f);
  if (first == EOF) {
    st = std::ferror(f) ? Status::io_error : Status::truncated;  // unreadable, or an empty file
  } else if (std::fseek(f, 0, SEEK_END) == 0) {
    const long length = std::ftell(f);
    if (length > 0 && uint64_t(length) > kMaxAssetBytes) st = Status::bad_header;
    if (length > 0 && uint64_t(length) <= kMaxAssetBytes && std::fseek(f, 0, SEEK_SET) == 0) {
      const Allocator alloc = resolve(allocator);
      void* buffer = alloc.allocate(size_t(length), 64, alloc.user);
      if (!buffer) {
        st = Status::out_of_memory;
      } else {
        if (std::fread(buffer, 1, size_t(length), f) == size_t(length))
          st = load_asset(buffer, size_t(length), out, &alloc);
        alloc.deallocate(buffer, alloc.user);
      }
    }
  }
  std::fclose(f);
  return st;
}

void destroy_asset(Asset* asset) {
  if (!asset) return;
  const Allocator alloc = asset->allocator;
  void* block = asset->allocation;
  asset->~Asset();
  alloc.deallocate(block, alloc.user);
}

}  // namespace lrc

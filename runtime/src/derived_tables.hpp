// The tables load_asset() derives from the checked file, memory only (no format
// change), in the asset's one allocation after the file copy: one list
// (derived_tables.cpp, kDerivedTables) that is walked to size the allocation from
// the file's counts, to place each table, and to fill and bind it. A new table is
// an Asset member (asset_impl.hpp) and one entry of that list.
#pragma once

#include "lrc/format.hpp"
#include "lrc/lrc.hpp"

#include <cstddef>
#include <cstdint>

namespace lrc {

struct Asset;

// The entries of kDerivedTables: float rest positions (double assets), rest edges,
// supernode partition, guard edges, linear edge sums, finish order.
constexpr uint32_t kDerivedTableCount = 6;

// Where each derived table lies, in bytes from the start of the tables (each from
// a 64-byte boundary, so the first must be too), and how many bytes it has.
struct DerivedLayout {
  size_t offset[kDerivedTableCount];
  size_t bytes[kDerivedTableCount];
  size_t total;
};

// The layout for `counts` as peeked from a file of `file_size` bytes whose header
// names `scalar_size`, before anything is checked: a table whose counts no file of
// that size can hold (or whose scalar size the loader refuses) gets no bytes, so a
// corrupt count never makes a huge allocation. At most about 56 times the file.
DerivedLayout plan_derived_tables(const format::Counts& counts, uint32_t scalar_size, size_t file_size);

// After parse_asset() accepted `a`: checks that its counts need no more than
// `reserved` gave each table (Status::bad_section_table otherwise, which the peeked
// and parsed counts being the same rules out), then in list order fills each table
// at `tables + reserved.offset[t]` and points `a` at it. Status::out_of_memory when
// a fill's scratch allocation from `alloc` fails (finish order's sorts: 16 *
// max(vertex_count, dirty_face_count) + 4 * vertex_count bytes, given back before
// returning).
Status build_derived_tables(Asset& a, uint8_t* tables, const DerivedLayout& reserved, size_t file_size,
                            const Allocator& alloc);

}  // namespace lrc

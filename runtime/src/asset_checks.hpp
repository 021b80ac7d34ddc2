// The loader's checks (asset_checks.cpp): what load_asset() runs on its copy of
// the file before anything reads it.
#pragma once

#include "lrc/format.hpp"
#include "lrc/lrc.hpp"

#include <cstddef>
#include <cstdint>

namespace lrc {

struct Asset;

// Checks `bytes[0, size)` (the 64-aligned copy of the file) in full and points the
// fields of `a` at its sections. The first failing check's Status is returned; on
// ok every table may be trusted. Takes its scratch from `alloc` and gives it back
// before returning: the factor probes' and dirty marks' (max(24 * (largest
// free_count + 1), vertex_count + 64) bytes) and, with normal groups, the group
// check's (4 bytes a group).
Status parse_asset(const uint8_t* bytes, size_t size, Asset& a, const Allocator& alloc);

// The COUNTS section that the (unchecked) file names, as it stands there, with the
// header `h` copied from its first bytes; all zero when it names none readable.
// For sizing before parse_asset(), which checks everything afterwards.
format::Counts peek_counts(const uint8_t* data, size_t size, const format::Header& h);

}  // namespace lrc

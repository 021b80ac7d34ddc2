// The .lrc asset format, version 1 (docs/format.md is the prose version).
//
// Byte-order rule: every field is little-endian; the header's byte_order field
// holds kByteOrderMark as written by the baker, so a reader of the other byte order
// sees it swapped and rejects the file (Status::bad_byte_order).
//
// Layout: a 64-byte Header, a section table (section_count SectionEntry records),
// then the sections, each at an offset that is a multiple of its alignment (64).
// The checksum (CRC-32, IEEE polynomial) covers every byte after the header.
// Sections hold flat arrays only; their sizes follow exactly from the counts in
// the COUNTS section, and the loader checks every size, offset, index and the
// Cholesky factor's structure before anything uses them.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lrc::format {

constexpr char kMagic[8] = {'L', 'R', 'C', 'A', 'S', 'S', 'E', 'T'};
constexpr uint32_t kVersion = 1;
constexpr uint32_t kByteOrderMark = 0x01020304u;
constexpr uint32_t kSectionAlignment = 64;
constexpr uint32_t kNameCapacity = 48;  // bytes, NUL-terminated within
constexpr uint32_t kNoHandle = 0xFFFFFFFFu;  // constraint source of a fixed vertex

struct Header {
  char magic[8];
  uint32_t version;
  uint32_t byte_order;
  uint32_t header_size;    // sizeof(Header)
  uint32_t section_count;
  uint64_t file_size;
  uint32_t scalar_size;    // 4: float, 8: double (factor values, weights, rest positions, pivots)
  uint32_t index_size;     // 4
  uint32_t flags;          // 0
  uint32_t checksum;       // CRC-32 of bytes [sizeof(Header), file_size)
  uint64_t settings_fingerprint;  // FNV-1a of the bake settings (see settings_fingerprint())
  uint8_t reserved[8];     // zero
};
static_assert(sizeof(Header) == 64, "header layout");

struct SectionEntry {
  uint32_t tag;        // one of the SectionTag values
  uint32_t alignment;  // kSectionAlignment
  uint64_t offset;     // from the start of the file
  uint64_t size;       // bytes
};
static_assert(sizeof(SectionEntry) == 24, "section entry layout");

constexpr uint32_t fourcc(char a, char b, char c, char d) {
  return uint32_t(uint8_t(a)) | uint32_t(uint8_t(b)) << 8 | uint32_t(uint8_t(c)) << 16 | uint32_t(uint8_t(d)) << 24;
}

// Every section is required exactly once; the order in the file is free.
enum SectionTag : uint32_t {
  kCounts = fourcc('C', 'N', 'T', 'S'),          // Counts
  kRestPositions = fourcc('R', 'P', 'O', 'S'),   // scalar[3 * vertex_count], welded rest positions
  kRenderMap = fourcc('R', 'M', 'A', 'P'),       // u32[render_vertex_count]: render vertex -> welded vertex
  kRenderFaces = fourcc('R', 'F', 'C', 'E'),     // u32[3 * face_count]: render-vertex indices, CCW
  kRois = fourcc('R', 'O', 'I', 'S'),            // RoiRecord[roi_count]
  kHandles = fourcc('H', 'N', 'D', 'L'),         // HandleRecord[handle_count]
  kHandleVertices = fourcc('H', 'V', 'T', 'X'),  // u32[handle_vertex_total]: welded indices, per handle
  kRegionMap = fourcc('R', 'V', 'M', 'P'),       // u32[region_vertex_total]: ROI-local -> welded vertex
  kConstraintSource = fourcc('C', 'S', 'R', 'C'),// u32[region_vertex_total - free_total]: kNoHandle or handle index
  kAdjacencyBegin = fourcc('A', 'D', 'J', 'P'),  // u32[free_total + roi_count]: per ROI, free_count + 1 offsets
  kAdjacency = fourcc('A', 'D', 'J', 'I'),       // u32[adjacency_total]: ROI-local neighbour indices
  kFactorColumns = fourcc('F', 'C', 'O', 'L'),   // u32[free_total + roi_count]: per ROI, free_count + 1 column starts
  kFactorRows = fourcc('F', 'R', 'O', 'W'),      // u32[factor_nonzeros]: row indices (ROI-local free index)
  kFactorValues = fourcc('F', 'V', 'A', 'L'),    // scalar[factor_nonzeros]
  kWeights = fourcc('W', 'G', 'H', 'T'),         // scalar[weight_total]: per ROI, free_count x handle_count, row-major
  // Normals are recomputed per frame only where vertices can move:
  kRestNormals = fourcc('R', 'N', 'R', 'M'),     // float[3 * vertex_count]: unit area-weighted rest normals
  kDirtyFaces = fourcc('D', 'F', 'C', 'E'),      // u32[dirty_face_count]: faces with a free or handle corner, increasing
  kDirtyVertices = fourcc('D', 'V', 'T', 'X'),   // u32[dirty_vertex_count]: the corners of those faces, increasing
  kDirtyStatic = fourcc('D', 'S', 'U', 'M'),     // float[3 * dirty_vertex_count]: per dirty vertex, the (unnormalized)
                                                 // normal sum of its faces that never move
};
constexpr uint32_t kSectionCount = 19;

struct Counts {
  uint32_t vertex_count;         // welded vertices
  uint32_t render_vertex_count;
  uint32_t face_count;
  uint32_t roi_count;
  uint32_t handle_count;
  uint32_t handle_vertex_total;
  uint32_t region_vertex_total;  // sum over ROIs of RoiRecord::vertex_count
  uint32_t free_total;           // sum over ROIs of RoiRecord::free_count
  uint64_t adjacency_total;
  uint64_t factor_nonzeros;
  uint64_t weight_total;         // sum over ROIs of free_count * handle_count
  uint32_t dirty_face_count;     // faces touching a vertex that can move
  uint32_t dirty_vertex_count;   // vertices of those faces
};
static_assert(sizeof(Counts) == 64, "counts layout");

// One region of interest. Its ROI-local vertices are [0, free_count) — the
// unknowns, already in the factor's elimination order (the fill-reducing
// permutation is folded into the region map) — then the constrained vertices
// [free_count, vertex_count): the fixed boundary and the handle vertices.
// All *_begin fields index the shared arrays of the matching sections.
struct RoiRecord {
  char name[kNameCapacity];
  uint32_t vertex_count;
  uint32_t free_count;
  uint32_t region_begin;      // into kRegionMap (vertex_count entries)
  uint32_t constraint_begin;  // into kConstraintSource (vertex_count - free_count entries)
  uint32_t handle_begin;      // into kHandles
  uint32_t handle_count;
  uint32_t free_begin;        // sum of free_count of earlier ROIs (kAdjacencyBegin/kFactorColumns start at free_begin + roi index)
  uint32_t reserved0;
  uint64_t adjacency_begin;   // into kAdjacency (kAdjacencyBegin values are relative to it)
  uint64_t factor_begin;      // into kFactorRows/kFactorValues (kFactorColumns values are relative to it)
  uint64_t weight_begin;      // into kWeights
  uint64_t reserved1;
};
static_assert(sizeof(RoiRecord) == 112, "ROI record layout");

struct HandleRecord {
  char name[kNameCapacity];
  uint32_t roi;
  uint32_t vertex_begin;  // into kHandleVertices
  uint32_t vertex_count;
  uint32_t reserved;
  double pivot[3];        // always double, whatever the scalar size
  uint64_t reserved1;
};
static_assert(sizeof(HandleRecord) == 96, "handle record layout");

// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `size` bytes, continuing `crc`.
uint32_t crc32(const void* data, size_t size, uint32_t crc = 0);

// Fingerprint of the bake settings the runtime must agree with: format version,
// scalar size and index size (FNV-1a 64 over those three u32 values).
uint64_t settings_fingerprint(uint32_t scalar_size, uint32_t index_size);

}  // namespace lrc::format

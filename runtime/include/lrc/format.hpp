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

#include "lrc/lrc.hpp"

#include <cstddef>
#include <cstdint>

namespace lrc::format {

constexpr char kMagic[8] = {'L', 'R', 'C', 'A', 'S', 'S', 'E', 'T'};
constexpr uint32_t kVersion =
    lrc::kFormatVersion;  // one number: the runtime reads what this header describes
constexpr uint32_t kByteOrderMark = 0x01020304u;
constexpr uint32_t kSectionAlignment = 64;
constexpr uint32_t kNameCapacity = 48;       // bytes, NUL-terminated within
constexpr uint32_t kNoHandle = 0xFFFFFFFFu;  // constraint source of a fixed vertex

struct Header {
  char magic[8];
  uint32_t version;
  uint32_t byte_order;
  uint32_t header_size;  // sizeof(Header)
  uint32_t section_count;
  uint64_t file_size;
  uint32_t scalar_size;           // 4: float, 8: double (factor values, weights, rest positions, pivots)
  uint32_t index_size;            // 4
  uint32_t flags;                 // 0
  uint32_t checksum;              // CRC-32 of bytes [sizeof(Header), file_size)
  uint64_t settings_fingerprint;  // FNV-1a of the bake settings (see settings_fingerprint())
  uint8_t reserved[8];            // zero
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
  return uint32_t(uint8_t(a)) | uint32_t(uint8_t(b)) << 8 | uint32_t(uint8_t(c)) << 16 |
         uint32_t(uint8_t(d)) << 24;
}

// A required section appears exactly once; an optional one (Presence::optional in
// kSections) at most once, and only when the bake has its feature (never empty).
// The order in the file is free (the baker writes them in kSections order below).
enum SectionTag : uint32_t {
  kCounts = fourcc('C', 'N', 'T', 'S'),          // Counts
  kRestPositions = fourcc('R', 'P', 'O', 'S'),   // scalar[3 * vertex_count], welded rest positions
  kRenderMap = fourcc('R', 'M', 'A', 'P'),       // u32[render_vertex_count]: render vertex -> welded vertex
  kRenderFaces = fourcc('R', 'F', 'C', 'E'),     // u32[3 * face_count]: render-vertex indices, CCW
  kRois = fourcc('R', 'O', 'I', 'S'),            // RoiRecord[roi_count]
  kHandles = fourcc('H', 'N', 'D', 'L'),         // HandleRecord[handle_count]
  kHandleVertices = fourcc('H', 'V', 'T', 'X'),  // u32[handle_vertex_total]: welded indices, per handle
  kRegionMap = fourcc('R', 'V', 'M', 'P'),       // u32[region_vertex_total]: ROI-local -> welded vertex
  kConstraintSource =
      fourcc('C', 'S', 'R', 'C'),  // u32[region_vertex_total - free_total]: kNoHandle or handle index
  kAdjacencyBegin =
      fourcc('A', 'D', 'J', 'P'),           // u32[free_total + roi_count]: per ROI, free_count + 1 offsets
  kAdjacency = fourcc('A', 'D', 'J', 'I'),  // u32[adjacency_total]: ROI-local neighbour indices
  kFactorColumns =
      fourcc('F', 'C', 'O', 'L'),  // u32[free_total + roi_count]: per ROI, free_count + 1 column starts
  kFactorRows = fourcc('F', 'R', 'O', 'W'),    // u32[factor_nonzeros]: row indices (ROI-local free index)
  kFactorValues = fourcc('F', 'V', 'A', 'L'),  // scalar[factor_nonzeros]
  kWeights =
      fourcc('W', 'G', 'H', 'T'),  // scalar[weight_total]: per ROI, free_count x handle_count, row-major
  // Normals are recomputed per frame only where vertices can move:
  kRestNormals = fourcc('R', 'N', 'R', 'M'),  // float[3 * vertex_count]: unit area-weighted rest normals
  kDirtyFaces =
      fourcc('D', 'F', 'C', 'E'),  // u32[dirty_face_count]: faces with a free or handle corner, increasing
  kDirtyVertices =
      fourcc('D', 'V', 'T', 'X'),  // u32[dirty_vertex_count]: the corners of those faces, increasing
  kDirtyStatic = fourcc('D', 'S', 'U', 'M'),  // float[3 * dirty_vertex_count]: per dirty vertex, the
                                              // (unnormalized) normal sum of its faces that never move
  // Optional: present only in bakes with Laplacian edge weights (lrc-bake --weights cotangent).
  kEdgeWeights =
      fourcc('E', 'W', 'G', 'T'),  // scalar[adjacency_total]: per ADJI entry i -> j, w_ij (symmetric, > 0);
                                   // absent: every w_ij = 1 (the paper's uniform Laplacian)
  kConstrainedFans =
      fourcc('C', 'F', 'A', 'N'),  // scalar[6 * constrained]: per constrained vertex c (CSRC order), the
                                   // rest covariance of its edges to non-free vertices, sum w_cj e_cj e_cj^T
                                   // (xx xy xz yy yz zz); only with EWGT (the refinement fits c's rotation)
  // Optional: the skeleton of a skinned asset (docs/format.md "Skeleton").
  kSkeleton = fourcc('S', 'K', 'E', 'L'),     // SkeletonHeader, then JointRecord[joint_count]
  kSkinWeights = fourcc('S', 'K', 'I', 'N'),  // u32[vertex_count + 1] begins, u32[influence_total] joints,
                                              // f32[influence_total] weights (needs SKEL)
  kAnimations =
      fourcc('A', 'N', 'I',
             'M'),  // AnimationHeader, ClipRecord[], ChannelRecord[], f64 times[], f64 values[] (needs SKEL)
  kBindPose =
      fourcc('B', 'I', 'N', 'D'),  // float[3 * vertex_count] bind positions, then float[3 * vertex_count]
                                   // unit bind normals (the skin's POSITION space, for exact LBS; needs SKIN)
  // Render attributes (optional, per render vertex; docs/format.md):
  kRenderUvs = fourcc('R', 'U', 'V', 'S'),     // float[2 * render_vertex_count * sets]: UV sets, set-major
  kNormalGroups = fourcc('N', 'G', 'R', 'P'),  // NormalGroupsHeader, then the group tables (declared size)
  kRestTangents = fourcc('R', 'T', 'A', 'N'),  // float[4 * render_vertex_count]: unit xyz, w = +-1 handedness
  // Optional: what the bake read (lrc-bake writes it): InputsHeader, then InputRecord[input_count].
  kInputs = fourcc('I', 'N', 'P', 'T'),
  // Optional: per welded vertex, how much of each joint's twist about its bone the
  // vertex takes after the solve (docs/format.md "Twist"; needs SKEL and SKIN):
  // TwistHeader, then the tables it describes.
  kTwist = fourcc('T', 'W', 'S', 'T'),
  // Optional: float[3 * render_vertex_count], the authored unit normals in RPOS's
  // space, or exactly (0, 0, 0) where the input had none (docs/format.md).
  kAuthoredNormals = fourcc('A', 'N', 'R', 'M'),
};

// Bounds on EWGT that the loader enforces (the baker's clamps keep well inside):
// every weight finite and in (0, kMaxEdgeWeight], and per ROI the largest at most
// kMaxEdgeWeightSpread times the smallest (bounds the Laplacian's conditioning).
constexpr double kMaxEdgeWeight = 1e6;
constexpr double kMaxEdgeWeightSpread = 1e7;

// UV sets in one asset at most (glTF TEXCOORD_0..7).
constexpr uint32_t kMaxUvSets = 8;

// ---- The bake's inputs (optional INPT section; docs/format.md "Inputs") ----
// Every file the bake read and a digest of the bake settings, for build systems
// (a changed input changes `digest`) and for tools that must be handed the same
// source again (lrc-pose --source compares the file against the mesh record).
// Digests are FNV-1a 64 (fnv1a64()) of the file's bytes; not cryptographic.
enum class InputRole : uint32_t { mesh = 1, buffer = 2, spec = 3, selection = 4 };
constexpr uint32_t kMaxInputs = 1024;

struct InputsHeader {
  uint32_t input_count;      // 1..kMaxInputs; the section is 64 + input_count * sizeof(InputRecord) bytes
  uint32_t reserved0;        // zero
  uint64_t digest;           // inputs_digest() of the records and settings_digest, checked at load
  uint64_t settings_digest;  // FNV-1a 64 of the bake settings as the baker spells them
  uint64_t reserved[5];      // zero
};
static_assert(sizeof(InputsHeader) == 64, "inputs header layout");

struct InputRecord {
  char name[kNameCapacity];  // the file's name (its last path component, cut to 47 bytes), NUL-terminated,
                             // non-empty
  uint32_t role;             // InputRole
  uint32_t reserved0;        // zero
  uint64_t size;             // bytes read
  uint64_t digest;           // fnv1a64 of those bytes
  uint64_t reserved1;        // zero
};
static_assert(sizeof(InputRecord) == 80, "input record layout");

// ---- Twist fields (optional TWST section; docs/format.md "Twist") ----
// A split joint j (one with a twist child c(j)) turns about its bone, the line from
// j towards c(j), by its twist angle; the solve sees only the swing, and after it each
// welded vertex v takes the twists: first the whole twist of every joint on the chain
// from a root to base[v], then, in increasing joint order, the fraction g of each entry's
// joint. The section is this header, then
//   u32 twist_child[joint_count]      c(j), a child of j, or kNoJoint (j is not split)
//   u32 base[vertex_count]            the deepest joint whose whole twist v takes, or kNoJoint
//   u32 entry_begin[vertex_count + 1] v's entries are [entry_begin[v], entry_begin[v + 1])
//   TwistEntry entries[entry_total]   per vertex, joints strictly increasing, each a split
//                                     strict descendant of base[v] (any split joint without one)
struct TwistHeader {
  uint32_t joint_count;  // SKEL's joint_count
  uint32_t entry_total;
  uint32_t reserved[14];  // zero
};
static_assert(sizeof(TwistHeader) == 64, "twist header layout");

struct TwistEntry {
  uint32_t joint;  // a split joint
  float fraction;  // g in (0, 1): the share of the joint's twist angle
};
static_assert(sizeof(TwistEntry) == 8, "twist entry layout");

// The normal-group section (kNormalGroups): this header, then
//   u32   group[render_vertex_count]       render vertex -> normal group
//   float rest[3 * group_count]            unit area-weighted rest normal of each group
//   u32   dirty[dirty_group_count]         increasing: the groups with a corner in a dirty face
//   float dirty_static[3 * dirty_group_count]  per dirty group, the unnormalized normal sum of its faces that
//   never move
// A group's faces are the faces with a corner in one of its render vertices; all
// render vertices of a group map to one welded vertex.
struct NormalGroupsHeader {
  uint32_t group_count;
  uint32_t dirty_group_count;
  uint32_t reserved[14];  // zero
};
static_assert(sizeof(NormalGroupsHeader) == 64, "normal groups header layout");

struct Counts {
  uint32_t vertex_count;  // welded vertices
  uint32_t render_vertex_count;
  uint32_t face_count;
  uint32_t roi_count;
  uint32_t handle_count;
  uint32_t handle_vertex_total;
  uint32_t region_vertex_total;  // sum over ROIs of RoiRecord::vertex_count
  uint32_t free_total;           // sum over ROIs of RoiRecord::free_count
  uint64_t adjacency_total;
  uint64_t factor_nonzeros;
  uint64_t weight_total;        // sum over ROIs of free_count * handle_count
  uint32_t dirty_face_count;    // faces touching a vertex that can move
  uint32_t dirty_vertex_count;  // vertices of those faces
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
  uint32_t free_begin;  // sum of free_count of earlier ROIs (kAdjacencyBegin/kFactorColumns start at
                        // free_begin + roi index)
  uint32_t reserved0;
  uint64_t adjacency_begin;  // into kAdjacency (kAdjacencyBegin values are relative to it)
  uint64_t factor_begin;     // into kFactorRows/kFactorValues (kFactorColumns values are relative to it)
  uint64_t weight_begin;     // into kWeights
  uint64_t reserved1;
};
static_assert(sizeof(RoiRecord) == 112, "ROI record layout");

struct HandleRecord {
  char name[kNameCapacity];
  uint32_t roi;
  uint32_t vertex_begin;  // into kHandleVertices
  uint32_t vertex_count;
  uint32_t reserved;
  double pivot[3];  // always double, whatever the scalar size
  uint64_t reserved1;
};
static_assert(sizeof(HandleRecord) == 96, "handle record layout");

// ---- Skeleton (optional SKEL and SKIN sections; docs/format.md "Skeleton") ----
// World space is the rest positions' space: a joint's rest world matrix maps its
// local frame into the space where RPOS lives. Matrices are 4x4, row-major, affine
// (last row 0 0 0 1), always double whatever the scalar size.
constexpr uint32_t kNoJoint = 0xFFFFFFFFu;  // parent of a root joint

struct SkeletonHeader {
  uint32_t
      joint_count;  // >= 1; the section is sizeof(SkeletonHeader) + joint_count * sizeof(JointRecord) bytes
  uint32_t influence_total;  // entries of SKIN (0 exactly when SKIN is absent)
  uint32_t reserved[2];      // zero
  double
      above_roots[16];  // fixed world transform above the roots: rest world of a root = above_roots * local
};
static_assert(sizeof(SkeletonHeader) == 144, "skeleton header layout");

struct JointRecord {
  char name[kNameCapacity];  // NUL-terminated, non-empty, unique within the skeleton
  uint32_t parent;           // kNoJoint (a root) or a smaller joint index: parents before children
  uint32_t handle;           // the handle this joint drives (global index), or kNoHandle
  double rest_translation[3];
  double rest_rotation[4];  // unit quaternion x, y, z, w
  double rest_scale[3];     // positive
  double
      inverse_bind[16];   // the skin's inverse bind matrix (kept for the engine; the runtime does not use it)
  double rest_world[16];  // parent's rest_world (above_roots for a root) * T * R * S, checked at load
};
static_assert(sizeof(JointRecord) == 392, "joint record layout");

// ---- Animation clips (optional ANIM section; docs/format.md "Animations") ----
// Keys as glTF stores them, per channel on one joint's translation, rotation
// (quaternion x, y, z, w) or scale; cubic-spline keys hold in-tangent, value,
// out-tangent. The section: AnimationHeader, ClipRecord[clip_count],
// ChannelRecord[channel_count], double times[key_count], double values[value_count].
struct AnimationHeader {
  uint32_t clip_count;     // >= 1
  uint32_t channel_count;  // sum over clips
  uint32_t key_count;      // sum over channels
  uint32_t value_count;    // sum over channels of key_count * components * (3 for cubic spline, else 1)
};
static_assert(sizeof(AnimationHeader) == 16, "animation header layout");

struct ClipRecord {
  char name[kNameCapacity];  // NUL-terminated, non-empty, unique
  uint32_t channel_begin;    // the previous clips' channels
  uint32_t channel_count;    // >= 1
  double duration;           // the largest key time of its channels, seconds
};
static_assert(sizeof(ClipRecord) == 64, "clip record layout");

enum class ChannelPath : uint32_t { translation = 0, rotation = 1, scale = 2 };
enum class Interpolation : uint32_t { linear = 0, step = 1, cubic_spline = 2 };

struct ChannelRecord {
  uint32_t joint;          // < joint_count
  uint32_t path;           // ChannelPath
  uint32_t interpolation;  // Interpolation
  uint32_t key_count;      // >= 1 (>= 2 not required: one key holds its value)
  uint32_t key_begin;      // into times: the previous channels' keys
  uint32_t value_begin;    // into values: the previous channels' values
};
static_assert(sizeof(ChannelRecord) == 24, "channel record layout");

// ---- The section table: the one description of the sections that the baker's
// writer and the runtime's loader both walk (tag, size rule, destination). ----

// Destination: which array a section is. The loader binds each Asset field by
// this name (never by position in the file), the writer emits the array of the
// same name; kSections[s].id == s.
enum class Section : uint32_t {
  counts,
  rest_positions,
  render_map,
  render_faces,
  rois,
  handles,
  handle_vertices,
  region_map,
  constraint_source,
  adjacency_begin,
  adjacency,
  factor_columns,
  factor_rows,
  factor_values,
  weights,
  rest_normals,
  dirty_faces,
  dirty_vertices,
  dirty_static,
  edge_weights,
  skeleton,
  skin_weights,
  animations,
  bind_pose,
  render_uvs,
  normal_groups,
  rest_tangents,     // render attributes (optional)
  constrained_fans,  // refinement of weighted bakes (optional)
  inputs,            // what the bake read (optional)
  twist,             // twist fields of a skinned bake (optional)
  authored_normals,  // authored render-vertex normals (optional)
};

// Size rule, part 1: the bytes of one element.
enum class Element : uint32_t {
  u32,            // 4 bytes
  f32,            // 4 bytes, always float
  scalar,         // Header::scalar_size bytes (4 or 8)
  counts,         // sizeof(Counts)
  roi_record,     // sizeof(RoiRecord)
  handle_record,  // sizeof(HandleRecord)
};
// Size rule, part 2: how many elements, from the COUNTS section.
enum class Count : uint32_t {
  one,
  vertex,
  render_vertex,
  face,
  roi,
  handle,
  handle_vertex,
  region_vertex,
  constrained,     // region_vertex_total - free_total
  free_plus_rois,  // free_total + roi_count (per ROI, free_count + 1 offsets)
  adjacency,
  factor_nonzero,
  weight,
  dirty_face,
  dirty_vertex,
  // The section describes its own size (e.g. it starts with its own header); the
  // loader only checks that it is a non-empty multiple of the element size, and
  // the feature's own check validates the contents before anything uses them.
  declared,
};

// Optional sections carry features a bake may not have (skeletons, render
// attributes, edge weights): absent, the runtime goes without the feature (the
// uniform Laplacian, no skeleton, no UVs, ...).
enum class Presence : uint32_t { required, optional };

struct SectionSpec {
  Section id;
  uint32_t tag;
  Element element;
  uint32_t per_item;  // elements per counted item (3 for xyz, 3 indices per face)
  Count count;
  Presence presence = Presence::required;
};

constexpr SectionSpec kSections[] = {
    {Section::counts, kCounts, Element::counts, 1, Count::one},
    {Section::rest_positions, kRestPositions, Element::scalar, 3, Count::vertex},
    {Section::render_map, kRenderMap, Element::u32, 1, Count::render_vertex},
    {Section::render_faces, kRenderFaces, Element::u32, 3, Count::face},
    {Section::rois, kRois, Element::roi_record, 1, Count::roi},
    {Section::handles, kHandles, Element::handle_record, 1, Count::handle},
    {Section::handle_vertices, kHandleVertices, Element::u32, 1, Count::handle_vertex},
    {Section::region_map, kRegionMap, Element::u32, 1, Count::region_vertex},
    {Section::constraint_source, kConstraintSource, Element::u32, 1, Count::constrained},
    {Section::adjacency_begin, kAdjacencyBegin, Element::u32, 1, Count::free_plus_rois},
    {Section::adjacency, kAdjacency, Element::u32, 1, Count::adjacency},
    {Section::factor_columns, kFactorColumns, Element::u32, 1, Count::free_plus_rois},
    {Section::factor_rows, kFactorRows, Element::u32, 1, Count::factor_nonzero},
    {Section::factor_values, kFactorValues, Element::scalar, 1, Count::factor_nonzero},
    {Section::weights, kWeights, Element::scalar, 1, Count::weight},
    {Section::rest_normals, kRestNormals, Element::f32, 3, Count::vertex},
    {Section::dirty_faces, kDirtyFaces, Element::u32, 1, Count::dirty_face},
    {Section::dirty_vertices, kDirtyVertices, Element::u32, 1, Count::dirty_vertex},
    {Section::dirty_static, kDirtyStatic, Element::f32, 3, Count::dirty_vertex},
    {Section::edge_weights, kEdgeWeights, Element::scalar, 1, Count::adjacency, Presence::optional},
    {Section::skeleton, kSkeleton, Element::u32, 1, Count::declared, Presence::optional},
    {Section::skin_weights, kSkinWeights, Element::u32, 1, Count::declared, Presence::optional},
    {Section::animations, kAnimations, Element::u32, 1, Count::declared, Presence::optional},
    // Bind pose of a skinned bake: positions then normals, 3 floats each per vertex.
    {Section::bind_pose, kBindPose, Element::f32, 6, Count::vertex, Presence::optional},
    // Render attributes: UV sets (a multiple of 2 * render_vertex_count floats, checked
    // by the loader), normal groups (their own header), rest tangents.
    {Section::render_uvs, kRenderUvs, Element::f32, 2, Count::declared, Presence::optional},
    {Section::normal_groups, kNormalGroups, Element::u32, 1, Count::declared, Presence::optional},
    {Section::rest_tangents, kRestTangents, Element::f32, 4, Count::render_vertex, Presence::optional},
    {Section::constrained_fans, kConstrainedFans, Element::scalar, 6, Count::constrained, Presence::optional},
    {Section::inputs, kInputs, Element::u32, 1, Count::declared, Presence::optional},
    {Section::twist, kTwist, Element::u32, 1, Count::declared, Presence::optional},
    {Section::authored_normals, kAuthoredNormals, Element::f32, 3, Count::render_vertex, Presence::optional},
};

constexpr uint32_t kSectionCount = sizeof(kSections) / sizeof(kSections[0]);

constexpr uint32_t required_section_count() {
  uint32_t n = 0;
  for (const SectionSpec& s : kSections) n += s.presence == Presence::required;
  return n;
}
constexpr uint32_t kRequiredSectionCount = required_section_count();

constexpr const SectionSpec& spec(Section s) { return kSections[uint32_t(s)]; }

constexpr bool table_is_consistent() {
  for (uint32_t s = 0; s < kSectionCount; ++s) {
    if (uint32_t(kSections[s].id) != s) return false;
    for (uint32_t t = s + 1; t < kSectionCount; ++t)
      if (kSections[s].tag == kSections[t].tag) return false;
  }
  return true;
}
static_assert(table_is_consistent(), "kSections: ids in order, tags unique");

// Index into kSections of a tag, or -1 for an unknown tag.
constexpr int section_index(uint32_t tag) {
  for (uint32_t s = 0; s < kSectionCount; ++s)
    if (kSections[s].tag == tag) return int(s);
  return -1;
}

constexpr uint64_t element_bytes(Element e, uint32_t scalar_size) {
  switch (e) {
    case Element::u32:
      return 4;
    case Element::f32:
      return 4;
    case Element::scalar:
      return scalar_size;
    case Element::counts:
      return sizeof(Counts);
    case Element::roi_record:
      return sizeof(RoiRecord);
    case Element::handle_record:
      return sizeof(HandleRecord);
  }
  return 0;
}

constexpr uint64_t item_count(Count n, const Counts& c) {
  switch (n) {
    case Count::one:
      return 1;
    case Count::vertex:
      return c.vertex_count;
    case Count::render_vertex:
      return c.render_vertex_count;
    case Count::face:
      return c.face_count;
    case Count::roi:
      return c.roi_count;
    case Count::handle:
      return c.handle_count;
    case Count::handle_vertex:
      return c.handle_vertex_total;
    case Count::region_vertex:
      return c.region_vertex_total;
    case Count::constrained:
      return uint64_t(c.region_vertex_total) -
             c.free_total;  // free_total <= region_vertex_total checked first
    case Count::free_plus_rois:
      return uint64_t(c.free_total) + c.roi_count;
    case Count::adjacency:
      return c.adjacency_total;
    case Count::factor_nonzero:
      return c.factor_nonzeros;
    case Count::weight:
      return c.weight_total;
    case Count::dirty_face:
      return c.dirty_face_count;
    case Count::dirty_vertex:
      return c.dirty_vertex_count;
    case Count::declared:
      return 0;  // not a rule: see Count::declared
  }
  return 0;
}

// The exact byte size of a section (not defined for Count::declared). The 64-bit
// counts must be bounded first (the loader caps them by the file size) so that
// the product cannot overflow.
constexpr uint64_t section_size(const SectionSpec& s, const Counts& c, uint32_t scalar_size) {
  return element_bytes(s.element, scalar_size) * s.per_item * item_count(s.count, c);
}

// The functions below are pure (any thread, no allocation); `data` may be null
// only when `size` is 0.
// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `size` bytes, continuing `crc`.
uint32_t crc32(const void* data, size_t size, uint32_t crc = 0);

// Fingerprint of the bake settings the runtime must agree with: format version,
// scalar size and index size, hashed as FNV-1a 64 over those three u32 values
// (little-endian bytes) but from the basis 1469598103934665603, not kFnvOffset:
// that is the value every version-1 asset carries in Header::settings_fingerprint.
uint64_t settings_fingerprint(uint32_t scalar_size, uint32_t index_size);

// FNV-1a 64 of `size` bytes, continuing `h` (the INPT digests).
constexpr uint64_t kFnvOffset = 14695981039346656037ull;  // FNV-1a 64's offset basis
uint64_t fnv1a64(const void* data, size_t size, uint64_t h = kFnvOffset);
// INPT's digest: fnv1a64 over settings_digest, then per record its role, size and
// digest (little-endian u32, u64, u64), in record order. Names are left out, so a
// renamed but identical file keeps the digest.
uint64_t inputs_digest(uint64_t settings_digest, const InputRecord* records, uint32_t count);

}  // namespace lrc::format

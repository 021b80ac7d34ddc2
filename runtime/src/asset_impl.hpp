// The loaded asset: one allocation holding this struct, a copy of the file and the
// tables derived from it at load (derived_tables.hpp: float rest positions for
// double assets, rest edges, supernode partition, guard edges, linear edge sums,
// finish()'s order). Every pointer below points into that allocation and was
// checked (asset_checks.cpp) or derived from checked data before the struct was
// published.
#pragma once

#include "lrc/format.hpp"
#include "finish_order.hpp"
#include "lrc/lrc.hpp"
#include "solve_dispatch.hpp"

namespace lrc {

struct Asset {
  Allocator allocator;
  void* allocation;  // the one block, released through `allocator`

  const format::Counts* counts;
  bool is_double;
  const void* rest_positions;       // scalar[3 * vertex_count]
  const float* rest_positions_f32;  // float copy (points at rest_positions for float assets)
  const uint32_t* render_map;
  const uint32_t* render_faces;
  const format::RoiRecord* rois;
  const format::HandleRecord* handles;
  const uint32_t* handle_vertices;
  const uint32_t* region_map;
  const uint32_t* constraint_source;
  const uint32_t* adjacency_begin;
  const uint32_t* adjacency;
  const uint32_t* factor_columns;
  const uint32_t* factor_rows;
  const void* factor_values;  // scalar[factor_nonzeros]
  // The factor's supernode partition (cholesky_solve.hpp, find_supernodes), derived at
  // load from the checked CSC arrays: ROI r's runs start at supernode_first[free_begin + r + s], s = 0 ..
  // supernode_count[r] (the last entry is free_count), indexed like factor_columns.
  const uint32_t* supernode_first;
  const uint32_t* supernode_count;  // u32[roi_count]
  detail::Solve4Supernodal
      solve4;  // the float substitution's build for this CPU (solve_dispatch.hpp), chosen at load
  detail::Solve4Many solve4_many;  // its batch (the same build)
  detail::RhsCompact4
      rhs_compact4;     // the compact right-hand side's build for this CPU (the same build; scalar: no SIMD)
  const void* weights;  // scalar[weight_total]
  const float* rest_normals;  // float[3 * vertex_count]
  const uint32_t* dirty_faces;
  const uint32_t* dirty_vertices;
  const float* dirty_static;     // float[3 * dirty_vertex_count]
  uint32_t max_region_vertices;  // largest RoiRecord::vertex_count (workspace sizing)
  const void* edge_weights;      // scalar[adjacency_total], parallel to adjacency; null: uniform (w = 1)
  const void* rest_edges;  // scalar[3 * adjacency_total + 1]: per ADJI entry k -> j, x_j_rest - x_k_rest
                           // (derived at load), then a zero pad scalar
  // The frame's own derived tables:
  const void*
      roi_edge2;  // scalar[roi_count]: per ROI, the longest free-vertex rest edge, squared (the guard's h^2)
  const void*
      linear_edge_sums;  // scalar[4 * free_total], 16-byte aligned: per free vertex of a one-handle ROI, its
                         // unnormalized linear right-hand side's neighbour sum and a constrained-neighbour
                         // flag (derived_tables.cpp, fill_linear_edge_sums_as); other ROIs' rows unwritten
  const uint32_t*
      dirty_corners;  // u32[3 * dirty_face_count]: the dirty faces' corner slots (finish_order.hpp), in
                      // finish.dirty_face_order: per DFCE entry, slot_of[RMAP[RFCE corner]]
  detail::FinishOrder finish;  // finish()'s spatial order of the welded vertices, and its tables
  const void*
      constrained_fans;  // scalar[6 * constrained], CFAN (needs EWGT); null: constrained rotations held
  // Optional skeleton (SKEL, SKIN): null / 0 when the bake has none.
  const format::SkeletonHeader* skeleton;
  const format::JointRecord* joints;
  uint32_t joint_count;
  const uint32_t* skin_begin;  // vertex_count + 1 offsets (null without SKIN)
  const uint32_t* skin_joint;  // influence_total joint indices
  const float* skin_weight;    // influence_total weights
  // Optional bind pose (BIND, needs SKIN): null without it (LBS then uses the rest pose).
  const float* bind_positions;  // float[3 * vertex_count]: POSITION as the skin stores it
  const float* bind_normals;    // float[3 * vertex_count]: unit area-weighted normals of the bind pose
  // Optional animation clips (ANIM, needs SKEL): null / 0 when the bake has none.
  const format::AnimationHeader* animation;
  const format::ClipRecord* clips;
  const format::ChannelRecord* channels;
  const double* key_times;
  const double* key_values;
  // Render attributes (optional sections; null / 0 when absent).
  uint32_t uv_set_count;
  const float* render_uvs;  // float[2 * render_vertex_count * uv_set_count], set-major
  uint32_t group_count;     // normal groups (0: one per welded vertex, the rest_normals/dirty_* path)
  uint32_t dirty_group_count;
  const uint32_t* normal_group;     // u32[render_vertex_count]
  const float* group_rest_normals;  // float[3 * group_count]
  const uint32_t* dirty_groups;     // u32[dirty_group_count], increasing
  const float* group_static;        // float[3 * dirty_group_count]
  const float* rest_tangents;       // float[4 * render_vertex_count]
  const float* authored_normals;    // float[3 * render_vertex_count] (ANRM): unit, or 0 where none
  // Optional twist fields (TWST, needs SKEL and SKIN; format.hpp TwistHeader): null when absent.
  const format::TwistHeader* twist;
  const uint32_t* twist_child;              // u32[joint_count]: c(j) or kNoJoint
  const uint32_t* twist_base;               // u32[vertex_count]: deepest wholly twisted joint or kNoJoint
  const uint32_t* twist_begin;              // u32[vertex_count + 1]: offsets into twist_entries
  const format::TwistEntry* twist_entries;  // twist->entry_total entries
  // What the bake read (optional INPT; null when absent).
  const format::InputsHeader* inputs_header;
  const format::InputRecord* inputs;  // inputs_header->input_count records
};

// Checks the skeleton sections (skeleton_check.cpp) and binds them into `a`; the
// mesh and handles must be checked first. Absent sections (null) are fine.
Status check_skeleton(Asset& a, const uint8_t* skel, uint64_t skel_size, const uint8_t* skin,
                      uint64_t skin_size);
// Checks the bind-pose section (skeleton_check.cpp) after the skin and binds it.
Status check_bind_pose(Asset& a, const uint8_t* bind, uint64_t bind_size);
// Checks the twist section (skeleton_check.cpp) after the skin and binds it.
Status check_twist(Asset& a, const uint8_t* twist, uint64_t twist_size, const Allocator& alloc);
// Checks the animation section (animation.cpp) after the skeleton and binds it.
Status check_animations(Asset& a, const uint8_t* anim, uint64_t anim_size);

}  // namespace lrc

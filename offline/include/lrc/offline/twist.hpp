// The twist fields of a skinned bake (the TWST section; docs/format.md "Twist",
// docs/skins.md). Each joint with children is split: it turns about its bone, the
// line from it towards its twist child c(j), by a twist angle that the runtime
// takes out of the solve and applies after it. How much of joint j's twist a welded
// vertex v takes is g_j(v), a harmonic field on the whole mesh: 1 where v belongs
// to j's subtree rigidly, 0 where it does not belong to it at all, and in between
// the solution of L g = 0 with the clamped cotangent Laplacian (arap_edge_weights()).
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/skin.hpp"
#include "lrc/offline/topology.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lrc::offline {

// W_j(v) >= kTwistRigidWeight: g_j(v) = 1; W_j(v) <= kTwistNoWeight: g_j(v) = 0
// (W_j: v's skin weights summed over j's subtree, j and its descendants).
constexpr double kTwistRigidWeight = 0.999;
constexpr double kTwistNoWeight = 1e-3;
// Solved values within this of 0 or 1 snap there (snap_twist_field()).
constexpr double kTwistSnap = 1e-5;

// Per joint its twist child c(j): the child with the longest rest bone (the distance
// between the rest world origins of the joint and the child; ties: the lowest index),
// or format::kNoJoint for a leaf (not split).
std::vector<uint32_t> twist_children(const Skeleton& skeleton);

// W_j per welded vertex (`vertex_count` of them): its skin weights on `joint` and
// the joint's descendants, summed.
std::vector<double> subtree_weights(const Rig& rig, uint32_t joint, size_t vertex_count);

// The harmonic field of one split joint from its subtree weights `w`, before
// snapping: g = 1 where w >= kTwistRigidWeight, 0 where w <= kTwistNoWeight, and on
// the other (free) vertices the solution of sum_j w_ij (g_i - g_j) = 0 over each
// free vertex i's ring (`edge_weight` per topology edge, e.g. arap_edge_weights()).
// Where a connected component of the free vertices touches no such Dirichlet
// vertex, and everywhere when no vertex reaches kTwistRigidWeight, g = w.
// Throws Error if the solve fails.
std::vector<double> harmonic_twist_field(const Topology& topology, const std::vector<double>& edge_weight,
                                         const std::vector<double>& w);
// g <= kTwistSnap -> 0, g >= 1 - kTwistSnap -> 1 (what the section stores).
void snap_twist_field(std::vector<double>& g);

// The section's tables (format.hpp TwistHeader) and what the bake summary says of them.
struct TwistTables {
  std::vector<uint32_t> child;  // per joint: c(j) or kNoJoint
  std::vector<uint32_t> base;   // per vertex: the deepest wholly twisted joint or kNoJoint
  std::vector<uint32_t> begin;  // per vertex + 1: offsets into the entries
  std::vector<uint32_t> entry_joint;
  std::vector<float> entry_fraction;  // in (0, 1)
  // Fractional or whole twists a vertex would take that the tables cannot hold (a
  // joint not below the vertex's base; g is monotone down a chain, so none expected).
  size_t dropped = 0;
  size_t split_joints() const;
};

// The tables for the rig's skin on `mesh`. Vertices in no ROI's movable set (free
// or handle vertices of some ROI of `rois`) take no twist: base kNoJoint, no entries.
TwistTables bake_twist_tables(const Mesh& mesh, const Topology& topology, const Rig& rig,
                              const std::vector<RoiSpec>& rois);
// The whole TWST section: TwistHeader, twist_child, base, entry_begin, entries.
std::vector<uint32_t> twist_section(const TwistTables& tables);

// What the bake summary and `lrc-bake --inspect ASSET` say about the twist fields.
struct TwistSummary {
  bool present = false;
  std::vector<uint32_t> child;  // per joint: c(j) or kNoJoint
  size_t entries = 0;
  size_t blended_vertices = 0;  // vertices with at least one entry (a fractional twist)
  size_t dropped = 0;
};
TwistSummary twist_summary(const TwistTables& tables);
// One line per split joint ("  twist Elbow -> Wrist"), then the counts; `names`: per joint.
std::string twist_summary_text(const TwistSummary& summary, const std::vector<std::string>& names);

}  // namespace lrc::offline

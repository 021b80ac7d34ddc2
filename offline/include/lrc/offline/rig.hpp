// Handles from a glTF skin (`lrc-bake CHAR.glb --rig skin`, docs/skins.md): one
// handle per joint whose rigid core (the vertices weighted at least core_weight on
// it) is large enough, named by the joint; the blend zones between cores are free.
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/topology.hpp"

#include <string>
#include <vector>

namespace lrc::offline {

struct SkinRigOptions {
  double core_weight = 0.9;       // in (0, 1]: a vertex is in joint j's core when its weight on j is >= this
  size_t min_core_vertices = 3;   // a smaller core makes no handle (its vertices are free)
};

struct SkinRigReport {
  size_t joints = 0, handles = 0, handle_vertices = 0, free_vertices = 0;
  std::vector<std::string> warnings;  // small cores dropped, components anchored by one vertex
};

// One ROI "skin" over every vertex used by a face; its handles are the joints'
// cores, in skeleton order, each pivoted at its joint's rest world position. A
// connected component with no core vertex gets its most strongly weighted vertex
// as a handle vertex of that vertex's strongest joint, so every free vertex reaches
// a handle. Throws Error when the mesh has no skin, a joint name does not fit the
// asset (1-47 bytes, no '/') or two joints share a name.
RoiSpec rig_from_skin(const Mesh& mesh, const Topology& topology, const Rig& rig, const SkinRigOptions& options = {},
                      SkinRigReport* report = nullptr);

// `lrc-bake CHAR.glb --rig skin --spec S.json`: the spec lays out the ROIs (their
// regions, e.g. by joint weight, and any handles of their own, which may be none);
// each ROI then gets, after its listed handles, one handle per joint whose core
// (as above) has at least min_core_vertices vertices inside its region and outside
// its listed handles, named by the joint and pivoted at its rest world position. A
// free vertex with no handle in reach is refused by the bake's checks, as for any
// spec. Throws Error for a ROI that ends with no handle, or a listed handle named
// like a joint; `report` sums over the ROIs (handles: the joints' only).
std::vector<RoiSpec> rig_rois_from_skin(const Mesh& mesh, const Topology& topology, const Rig& rig, std::vector<RoiSpec> layout,
                                        const SkinRigOptions& options = {}, SkinRigReport* report = nullptr);

// The vertices (sorted, used by a face) whose weight on joint `joint` is >= min_weight.
// Throws Error naming the joint when the rig has no such joint, or when the mesh has no skin.
std::vector<uint32_t> select_by_joint(const Rig& rig, const Topology& topology, const std::string& joint, double min_weight,
                                      const std::string& where);

}  // namespace lrc::offline

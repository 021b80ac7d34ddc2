// Handles from a glTF skin (`lrc-bake CHAR.glb --rig skin`, docs/skins.md): one
// handle per weighted joint, its rigid core (the vertices weighted at least
// core_weight on it) or, where that is too small, its peak; named by the joint; the
// blend zones between them are free.
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/topology.hpp"

#include <string>
#include <vector>

namespace lrc::offline {

struct SkinRigOptions {
  double core_weight = 0.9;      // in (0, 1]: a vertex is in joint j's core when its weight on j is >= this
  size_t min_core_vertices = 3;  // a smaller core is replaced by the joint's peak (below)
  // A weighted joint whose core has fewer than min_core_vertices vertices (smooth
  // artist weights: Neck, Head, hands often peak at 0.5-0.85) takes its *peak* as its
  // handle instead: the vertices where it is the strongest influence and whose weight
  // on it is within peak_margin of its own largest weight (its small core included);
  // a joint that is nowhere the strongest takes the vertices within peak_margin of its
  // largest weight that no other joint's core or peak holds. Negative: no peaks (such
  // joints make no handle; their vertices move only with the handles around them).
  double peak_margin = 0.1;
  // Which of those joints take their peak: `unreached`, those with no handle in their
  // subtree (rotating the others already moves their vertices through a descendant's
  // handle, and a peak in mid-limb narrows the zones a twist or bend spreads over);
  // `all`, every one.
  enum class Peaks : uint8_t { unreached, all } peaks = Peaks::unreached;
};

// What moves a joint's vertices in the rig (docs/skins.md "Rig from the skin").
enum class JointDrive : uint8_t {
  core,        // its own handle: its core at core_weight
  peak,        // its own handle: its peak (weights within peak_margin of its maximum)
  others,      // weighted, but no handle of its own: its vertices follow the handles around them
  unweighted,  // no vertex is weighted on it (it moves no vertex under linear blend skinning either)
};
const char* joint_drive_name(JointDrive drive);  // "core", "peak", "others", "unweighted"

struct JointRigReport {
  std::string name;
  double max_weight = 0;         // its largest weight over the vertices used by a face
  size_t weighted_vertices = 0;  // vertices used by a face with a weight > 0 on it
  size_t handle_vertices = 0;    // its handle's vertices (0 without a handle)
  double min_handle_weight = 0;  // the smallest weight on it among its handle's vertices (0 without a handle)
  JointDrive drive = JointDrive::unweighted;
};

struct SkinRigReport {
  size_t joints = 0, handles = 0, handle_vertices = 0, free_vertices = 0;
  size_t peak_handles = 0;                // handles that are joints' peaks, not cores
  std::vector<JointRigReport> per_joint;  // in skeleton order (rig_from_skin; rig_rois_from_skin: the cores
                                          // before the ROIs split them)
  std::vector<std::string>
      warnings;  // peaks taken, joints without a handle, components anchored by one vertex
};

// One line per joint ("  NAME: max weight W, N weighted vertices; handle: its core, K vertices >= w"), as
// lrc-bake and --inspect print it.
std::string joint_rig_lines(const SkinRigReport& report);

// One ROI "skin" over every vertex used by a face; its handles are the joints'
// cores or peaks, in skeleton order, each pivoted at its joint's rest world position. A
// connected component with no core vertex gets its most strongly weighted vertex
// as a handle vertex of that vertex's strongest joint, so every free vertex reaches
// a handle. Throws Error when the mesh has no skin, a joint name does not fit the
// asset (1-47 bytes, no '/') or two joints share a name.
RoiSpec rig_from_skin(const Mesh& mesh, const Topology& topology, const Rig& rig,
                      const SkinRigOptions& options = {}, SkinRigReport* report = nullptr);

// `lrc-bake CHAR.glb --rig skin --spec S.json`: the spec lays out the ROIs (their
// regions, e.g. by joint weight, and any handles of their own, which may be none);
// each ROI then gets, after its listed handles, one handle per joint whose core
// (as above) has at least min_core_vertices vertices inside its region and outside
// its listed handles, or whose peak (as above, decided over the whole mesh) has any,
// named by the joint and pivoted at its rest world position. A
// free vertex with no handle in reach is refused by the bake's checks, as for any
// spec. Throws Error for a ROI that ends with no handle, or a listed handle named
// like a joint; `report` sums over the ROIs (handles: the joints' only).
std::vector<RoiSpec> rig_rois_from_skin(const Mesh& mesh, const Topology& topology, const Rig& rig,
                                        std::vector<RoiSpec> layout, const SkinRigOptions& options = {},
                                        SkinRigReport* report = nullptr);

// The vertices (sorted, used by a face) whose weight on joint `joint` is >= min_weight.
// Throws Error naming the joint when the rig has no such joint, or when the mesh has no skin.
std::vector<uint32_t> select_by_joint(const Rig& rig, const Topology& topology, const std::string& joint,
                                      double min_weight, const std::string& where);

}  // namespace lrc::offline

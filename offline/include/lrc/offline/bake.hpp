// lrc-bake's core: ROI elimination, ordering, Cholesky factorization, harmonic
// handle weights (lrc-math.md §4b) and the binary asset (docs/format.md).
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/skin.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/twist.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lrc::offline {

enum class Precision { single, double_precision };

// The Laplacian's edge weights w_ij (lrc-bake --weights): the paper's uniform
// weights (w = 1, no EWGT section: the asset is byte-identical to one baked before
// the option existed), or cotangent weights (cot a + cot b) / 2, clamped to
// [1e-3, 1e3] times the mesh's mean positive weight (arap_edge_weights(); docs/math-notes.md).
// They weight the factor, the harmonic weight solve, the position right-hand side
// and the ARAP refinement alike.
enum class LaplacianWeights { uniform, cotangent };

// A bake stage has begun. Per-ROI stages: "factoring" (ordering and Cholesky),
// "weights" (one solve per handle); then the whole-asset stages "normals" and
// "writing". `fraction` is the share of the bake done so far, by region vertices
// (0 at the first report, nondecreasing).
struct BakeProgress {
  const char* stage;
  size_t roi;  // ROI index; roi_count for the whole-asset stages
  size_t roi_count;
  const std::string* roi_name;  // null for the whole-asset stages
  double fraction;
};

// The fill-reducing elimination order of each ROI's free vertices, which is also
// the ROI-local order the runtime stores and sweeps them in. AMD (Eigen's) is the
// default: on the project's meshes METIS nested dissection gives the same fill
// (within 1%) and no faster frame (docs/benchmarks.md, "Internal order"). It is
// kept for that comparison, in builds that found METIS (nested_dissection_available();
// otherwise bake_asset() throws). The posed result does not depend on the order
// beyond float round-off.
enum class Ordering { amd, nested_dissection };
bool nested_dissection_available();

struct BakeOptions {
  Precision precision = Precision::single;
  Ordering ordering = Ordering::amd;
  // Refine the ordering so that factor columns of equal shape are adjacent (the same
  // elimination tree and fill, another topological order of it): the runtime's
  // substitution loops then end at predictable counts, which makes the substitution
  // faster (docs/benchmarks.md, "Columns grouped by shape"); off only to measure that.
  bool group_columns = true;
  LaplacianWeights weights = LaplacianWeights::uniform;
  // Called at the start of every stage when set (lrc-bake prints them to stderr
  // once a bake has run for more than 2 s).
  std::function<void(const BakeProgress&)> progress;
  // A skinned mesh's rig (ImportedMesh::rig), or null: when set and not empty, the
  // asset keeps its skeleton (SKEL: names, parents, rest local transforms, inverse
  // bind matrices, above_roots, and per joint the handle of the same name, if any)
  // and, when the rig has weights, every welded vertex's influences (SKIN).
  // Not owned; must outlive the bake_asset() call.
  const Rig* rig = nullptr;
  // With a rig that has weights: the twist fields (TWST, twist.hpp; docs/format.md
  // "Twist"), how much of each joint's twist about its bone every welded vertex takes
  // after the solve. Written when the skeleton has a joint with children. lrc-bake
  // sets it for --rig skin bakes (--twist off clears it), not for --spec or --sel ones.
  bool twist_fields = false;
  // The files the bake read and a digest of its settings (lrc-bake: the mesh, a
  // glTF's buffers, the spec or selection; FNV-1a 64 of its settings' spelling), or
  // null: when set and not empty, the asset gets the INPT section (docs/format.md
  // "Inputs"); names are cut to their last path component. Not owned.
  const std::vector<InputFile>* inputs = nullptr;
  uint64_t settings_digest = 0;
};

struct RoiBakeStats {
  std::string name;
  size_t vertices = 0, free = 0, fixed = 0, handle_vertices = 0, handles = 0;
  size_t factor_nonzeros = 0;
  size_t bytes = 0;  // bytes of the asset owned by this ROI (region tables, factor, weights)
};

struct BakeResult {
  std::vector<uint8_t> bytes;  // the complete asset
  std::vector<RoiBakeStats> rois;
  std::vector<std::string> warnings;
  TwistSummary twist;  // present: the asset has the TWST section
};

// Bakes every ROI. `render` may be empty (then render vertex i = vertex i and the
// render faces are the mesh faces). Deterministic: identical inputs give identical bytes.
BakeResult bake_asset(const Mesh& mesh, const RenderTopology& render, const Topology& topology,
                      const std::vector<RoiSpec>& rois, const BakeOptions& options = {});
// The same with render attributes (UV sets, normal groups, tangents; each empty
// or one entry per render vertex): the asset gets their optional sections. With
// empty attributes the bytes are exactly the overload's above.
BakeResult bake_asset(const Mesh& mesh, const RenderTopology& render, const RenderAttributes& attributes,
                      const Topology& topology, const std::vector<RoiSpec>& rois,
                      const BakeOptions& options = {});

}  // namespace lrc::offline

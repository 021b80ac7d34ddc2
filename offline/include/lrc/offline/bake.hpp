// lrc-bake's core: ROI elimination, ordering, Cholesky factorization, harmonic
// handle weights (lrc-math.md §4b) and the binary asset (docs/format.md).
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "lrc/offline/topology.hpp"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace lrc::offline {

enum class Precision { single, double_precision };

struct BakeOptions {
  Precision precision = Precision::single;
  std::ostream* progress = nullptr;  // stage messages (lrc-bake prints them for meshes over ~50k vertices)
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
};

// Bakes every ROI. `render` may be empty (then render vertex i = vertex i and the
// render faces are the mesh faces). Deterministic: identical inputs give identical bytes.
BakeResult bake_asset(const Mesh& mesh, const RenderTopology& render, const Topology& topology,
                      const std::vector<RoiSpec>& rois, const BakeOptions& options = {});

// Writes `bytes` to `path` through a temporary file in the same folder and a
// rename, so readers never see a partial file and a failure leaves nothing behind.
void write_file_atomically(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace lrc::offline

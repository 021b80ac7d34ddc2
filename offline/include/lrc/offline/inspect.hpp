// The asset-pipeline lint behind `lrc-bake --inspect`: validation plus the
// one-frame exact-reconstruction check (lrc-math.md §6 check 2) per component.
#pragma once

#include "lrc/offline/import.hpp"
#include "lrc/offline/mesh.hpp"
#include "lrc/offline/rig.hpp"
#include "lrc/offline/twist.hpp"
#include "lrc/offline/validate.hpp"

#include <string>

namespace lrc::offline {

struct Inspection {
  MeshReport report;
  // Max vertex error of the reconstruction from one fixed frame and position per
  // component, over the bounding-box diagonal; negative when not computed (invalid mesh).
  double reconstruction_error = -1;
  // A skinned glTF's skin (docs/skins.md): the skeleton, the clips, and what `lrc-bake
  // --rig skin` (with the given SkinRigOptions) makes drive each joint's vertices.
  struct Clip {
    std::string name;
    double duration = 0;
    size_t channels = 0;
  };
  // A glTF's meshes (empty for other formats) and the one imported (lrc-bake --mesh).
  std::vector<GltfRenderSource::MeshInfo> gltf_meshes;
  int32_t gltf_mesh = -1;
  bool skinned = false;
  std::vector<int32_t> joint_parents;  // per joint (skeleton order), -1: a root
  std::vector<Clip> clips;
  SkinRigReport rig;  // per_joint empty when the rig could not be made (rig_error says why)
  std::string rig_error;
  bool bakeable() const { return report.ok() && reconstruction_error >= 0 && reconstruction_error < 1e-6; }
};

Inspection inspect_mesh(const Mesh& mesh);
// The same for an imported file, whose report.warnings then start with the importer's
// warnings (imported.warnings, in order): every warning lrc-bake prints before baking;
// a skinned mesh also gets its skin's report (Inspection::skinned and below).
Inspection inspect_mesh(const ImportedMesh& imported, const SkinRigOptions& rig = {});
std::string inspection_json(const Inspection& inspection, const std::string& path);
std::string inspection_text(const Inspection& inspection, const std::string& path);

// The twist fields of an asset file's bytes (its TWST section, docs/format.md
// "Twist"), for `lrc-bake --inspect ASSET.lrc`; `present` false when the asset has
// none. Read the bytes only after the runtime has accepted them (load_asset): this
// reads the section without checking it again (out-of-range tables read as absent).
TwistSummary asset_twist_summary(const std::vector<uint8_t>& asset_bytes);

}  // namespace lrc::offline

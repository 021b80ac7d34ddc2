// Bake in memory, load with the runtime, pose; and the same edit through the
// paper's two-system reference solver (offline, double) for comparison.
#pragma once

#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/roi_spec.hpp"

#include <memory>
#include <vector>

namespace lrc::test {

struct AssetDeleter {
  void operator()(Asset* a) const { destroy_asset(a); }
};
using AssetPtr = std::unique_ptr<Asset, AssetDeleter>;

// A mesh with its ROIs, baked and loaded.
struct Baked {
  offline::Mesh mesh;
  offline::Topology topology;
  std::vector<offline::RoiSpec> rois;
  std::vector<uint8_t> bytes;
  AssetPtr asset;
};

Baked bake_and_load(const offline::Mesh& mesh, std::vector<offline::RoiSpec> rois,
                    offline::Precision precision = offline::Precision::single);
Baked bake_and_load(const offline::Mesh& mesh, std::vector<offline::RoiSpec> rois,
                    const offline::BakeOptions& options);

// Runs one PoseJob and returns the welded positions (double) in vertex order.
std::vector<Eigen::Vector3d> pose(const Asset* asset, const std::vector<HandleTransform>& transforms,
                                  Blend blend = Blend::linear, Normalize normalize = Normalize::automatic,
                                  std::vector<Eigen::Vector3d>* normals = nullptr);

// The paper's method (K_F frames, optional polar, then positions) for the same edit.
std::vector<Eigen::Vector3d> reference_pose(const Baked& baked, const offline::Encoding& encoding,
                                            const std::vector<HandleTransform>& transforms, bool normalize);

double max_distance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);

// ROI from a predicate on rest positions: region where in_region(x), handle where in_handle(x).
offline::RoiSpec roi_where(const offline::Mesh& mesh, const char* name,
                           bool (*in_region)(const Eigen::Vector3d&),
                           bool (*in_handle)(const Eigen::Vector3d&));
// ROI "upper": the vertices whose height (y, as a fraction of the bounding box)
// lies above region_from; its handle "top": those above handle_from.
offline::RoiSpec roi_above(const offline::Mesh& mesh, double region_from, double handle_from);

}  // namespace lrc::test

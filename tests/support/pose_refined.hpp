// Helpers of the refinement and edge-weight tests (definitions in pose_harness.cpp):
// a bake with a chosen Laplacian weighting, and one PoseJob with refinement iterations.
#pragma once

#include "support/pose_harness.hpp"

namespace lrc::test {

Baked bake_and_load(const offline::Mesh& mesh, std::vector<offline::RoiSpec> rois,
                    offline::Precision precision, offline::LaplacianWeights weights);

// One PoseJob with `iterations` refinement iterations; welded positions in vertex order.
std::vector<Eigen::Vector3d> pose_refined(const Asset* asset, const std::vector<HandleTransform>& transforms,
                                          uint32_t iterations, Blend blend = Blend::linear);

}  // namespace lrc::test

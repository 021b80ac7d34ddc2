// The CesiumMan arm case of lrc-bench-arap, shared with its test
// (tests/runtime/test_cotangent_weights.cpp): cesium-man.glb, the left arm from its
// skin weights (read with tinygltf: the vertices with weight >= 0.5 on
// Skeleton_arm_joint_L__4_/__3_/__2_; the handle is those with weight >= 0.5 on the
// last, the hand), rotated rigidly about the shoulder joint (its bind position from
// the inverse bind matrix), about the axis perpendicular to the arm (shoulder to
// hand centroid) and to the coordinate axis least aligned with it.
#pragma once

#include "lrc/offline/import.hpp"
#include "lrc/offline/mesh.hpp"
#include "lrc/offline/roi_spec.hpp"

#include <Eigen/Geometry>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace lrc::bench {

struct CesiumArm {
  offline::Mesh mesh;
  offline::RoiSpec roi;  // one handle (the hand), pivot at the shoulder
  Eigen::Vector3d axis;  // the rotation axis of the case
};

// Reads component `c` of element `i` of an accessor as double (float, normalized or plain integers).
inline double accessor_value(const tinygltf::Model& m, int accessor, size_t i, int c) {
  const tinygltf::Accessor& a = m.accessors[size_t(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[size_t(a.bufferView)];
  const int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
  const int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
  const size_t stride = v.byteStride ? v.byteStride : size_t(comps * size);
  const unsigned char* p =
      m.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset + i * stride + size_t(c * size);
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return a.normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t s;
      std::memcpy(&s, p, 2);
      return a.normalized ? s / 65535.0 : s;
    }
    default:
      throw offline::Error("accessor " + std::to_string(accessor) + ": unsupported component type");
  }
}

inline Eigen::Matrix3d axis_angle(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * M_PI / 180, axis.normalized()).toRotationMatrix();
}

inline Eigen::Vector3d least_aligned_axis(const Eigen::Vector3d& d) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(d[i]) < std::fabs(d[k])) k = i;
  return Eigen::Vector3d::Unit(k);
}

// False when `path` is absent. `arm_weight`: the skin-weight threshold of the region.
inline bool cesium_arm(const std::string& path, CesiumArm& c, double arm_weight = 0.5) {
  if (!std::ifstream(path)) return false;
  const offline::ImportedMesh imported = offline::import_mesh_file(path);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, path)) throw offline::Error(path + ": " + err);
  const tinygltf::Skin& skin = model.skins.at(0);
  auto joint = [&](const char* name) {
    for (size_t j = 0; j < skin.joints.size(); ++j)
      if (model.nodes[size_t(skin.joints[j])].name == name) return int(j);
    throw offline::Error(path + ": no joint " + name);
  };
  const int shoulder = joint("Skeleton_arm_joint_L__4_"), elbow = joint("Skeleton_arm_joint_L__3_"),
            hand = joint("Skeleton_arm_joint_L__2_");
  const tinygltf::Primitive& prim = model.meshes.at(0).primitives.at(0);
  const int joints = prim.attributes.at("JOINTS_0"), weights = prim.attributes.at("WEIGHTS_0");
  const size_t n = imported.mesh.positions.size();
  std::vector<double> arm(n, 0.0), at_hand(n, 0.0);
  for (size_t r = 0; r < imported.render.render_to_vertex.size(); ++r) {
    double a = 0, h = 0;
    for (int k = 0; k < 4; ++k) {
      const int j = int(accessor_value(model, joints, r, k));
      const double w = accessor_value(model, weights, r, k);
      if (j == shoulder || j == elbow || j == hand) a += w;
      if (j == hand) h += w;
    }
    const uint32_t v = imported.render.render_to_vertex[r];
    arm[v] = std::max(arm[v], a), at_hand[v] = std::max(at_hand[v], h);
  }
  // The shoulder's bind position: the translation of its inverse bind matrix's inverse.
  Eigen::Matrix4d ibm;
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row)
      ibm(row, col) = accessor_value(model, skin.inverseBindMatrices, size_t(shoulder), 4 * col + row);
  const Eigen::Vector3d pivot = ibm.inverse().block<3, 1>(0, 3);
  // The case is set in the file's bind space (POSITION as stored, where the inverse
  // bind matrices put the shoulder), the space the CGAL comparison uses: the importer's
  // rest pose is the skinned scene pose (standing up), a rigid motion away.
  c.mesh = imported.mesh;
  if (imported.rig.bind_positions.size() == c.mesh.positions.size())
    c.mesh.positions = imported.rig.bind_positions;
  c.roi.name = "arm";
  offline::HandleSpec h;
  h.name = "hand";
  Eigen::Vector3d hand_centroid = Eigen::Vector3d::Zero();
  for (uint32_t v = 0; v < n; ++v) {
    if (arm[v] >= arm_weight) c.roi.region.push_back(v);
    if (arm[v] >= arm_weight && at_hand[v] >= 0.5)
      h.vertices.push_back(v), hand_centroid += c.mesh.positions[v];
  }
  hand_centroid /= double(h.vertices.size());
  h.pivot = pivot;
  c.roi.handles.push_back(h);
  const Eigen::Vector3d arm_dir = hand_centroid - pivot;
  c.axis = arm_dir.cross(least_aligned_axis(arm_dir));
  return true;
}

}  // namespace lrc::bench

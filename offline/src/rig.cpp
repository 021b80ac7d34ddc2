#include "lrc/offline/rig.hpp"

#include "lrc/format.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

namespace lrc::offline {

namespace {

std::string shortest(double x) {  // 0.9, not std::to_string's 0.900000
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

void check_joint_names(const Skeleton& skeleton) {
  std::map<std::string, size_t> seen;
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    const std::string& name = skeleton.joints[j].name;
    if (name.empty() || name.size() >= format::kNameCapacity || name.find('/') != std::string::npos ||
        name.find('\0') != std::string::npos)
      throw Error("joint " + std::to_string(j) + " \"" + name + "\": a handle name must be 1 to " +
                  std::to_string(format::kNameCapacity - 1) + " bytes without '/' or NUL (it has " +
                  std::to_string(name.size()) + " bytes); rename the joint in the file");
    const auto [it, added] = seen.emplace(name, j);
    if (!added)
      throw Error("joints " + std::to_string(it->second) + " and " + std::to_string(j) +
                  " share the name \"" + name + "\" (handles are named by joint): rename one in the file");
  }
}

void check_weights(const Rig& rig, size_t vertex_count) {
  if (rig.empty()) throw Error("the mesh has no skin (no glTF skin on the imported mesh's node)");
  if (rig.weights.begin.size() != vertex_count + 1)
    throw Error("the skin weights cover " +
                std::to_string(rig.weights.begin.empty() ? 0 : rig.weights.begin.size() - 1) +
                " vertices, the mesh has " + std::to_string(vertex_count));
}

}  // namespace

const char* joint_drive_name(JointDrive drive) {
  switch (drive) {
    case JointDrive::core:
      return "core";
    case JointDrive::peak:
      return "peak";
    case JointDrive::others:
      return "others";
    case JointDrive::unweighted:
      return "unweighted";
  }
  return "?";
}

std::string joint_rig_lines(const SkinRigReport& report) {
  std::string s;
  char line[256];
  for (const JointRigReport& r : report.per_joint) {
    s += "  " + r.name + ": ";
    if (r.drive == JointDrive::unweighted) {
      s += "no weighted vertex (moves none)\n";
      continue;
    }
    std::snprintf(line, sizeof line, "max weight %.3f over %zu vertices; ", r.max_weight,
                  r.weighted_vertices);
    s += line;
    if (r.drive == JointDrive::others) {
      s += "no handle of its own: its vertices turn with the handles in its subtree and around it\n";
      continue;
    }
    std::snprintf(line, sizeof line, "handle: its %s, %zu vertices weighted %.3f-%.3f\n",
                  joint_drive_name(r.drive), r.handle_vertices, r.min_handle_weight, r.max_weight);
    s += line;
  }
  return s;
}

std::vector<uint32_t> select_by_joint(const Rig& rig, const Topology& topology, const std::string& joint,
                                      double min_weight, const std::string& where) {
  if (rig.empty())
    throw Error(where + ": joint \"" + joint +
                "\": the mesh has no skin (joint selections need a skinned glTF mesh)");
  const size_t n = topology.ring_begin.size() - 1;
  check_weights(rig, n);
  const auto found = std::find_if(rig.skeleton.joints.begin(), rig.skeleton.joints.end(),
                                  [&](const Joint& j) { return j.name == joint; });
  if (found == rig.skeleton.joints.end()) {
    std::string names;
    for (size_t j = 0; j < rig.skeleton.joints.size() && j < 8; ++j)
      names += (j ? ", " : "") + rig.skeleton.joints[j].name;
    if (rig.skeleton.joints.size() > 8) names += ", ...";
    throw Error(where + ": no joint named \"" + joint + "\" in the skin (joints: " + names + ")");
  }
  const uint32_t index = uint32_t(found - rig.skeleton.joints.begin());
  std::vector<uint32_t> out;
  for (size_t v = 0; v < n; ++v) {
    if (!topology.referenced(v)) continue;
    for (uint32_t i = rig.weights.begin[v]; i < rig.weights.begin[v + 1]; ++i)
      if (rig.weights.joint[i] == index && rig.weights.weight[i] >= min_weight) out.push_back(uint32_t(v));
  }
  return out;
}

namespace {

// The smallest weight on joint j among `vertices` (its handle's), for the report.
double min_weight_on(const Rig& rig, size_t j, const std::vector<uint32_t>& vertices) {
  double lowest = vertices.empty() ? 0 : 1;
  for (uint32_t v : vertices) {
    double w = 0;
    for (uint32_t i = rig.weights.begin[v]; i < rig.weights.begin[v + 1]; ++i)
      if (rig.weights.joint[i] == j) w = rig.weights.weight[i];
    lowest = std::min(lowest, w);
  }
  return lowest;
}

// Starts `out`'s report (per joint its name, largest weight and weighted vertices)
// and finds each vertex's strongest joint (-1: none) and its weight.
void weigh_joints(const Rig& rig, const Topology& topology, size_t n, SkinRigReport& out,
                  std::vector<int32_t>& strongest, std::vector<double>& strength) {
  const size_t joints = rig.skeleton.joints.size();
  out = SkinRigReport{};
  out.joints = joints;
  out.per_joint.resize(joints);
  for (size_t j = 0; j < joints; ++j) out.per_joint[j].name = rig.skeleton.joints[j].name;
  strongest.assign(n, -1);
  strength.assign(n, 0);
  for (size_t v = 0; v < n; ++v)
    for (uint32_t i = rig.weights.begin[v]; i < rig.weights.begin[v + 1]; ++i) {
      const double w = rig.weights.weight[i];
      if (w > strength[v]) strength[v] = w, strongest[v] = int32_t(rig.weights.joint[i]);
      if (!topology.referenced(v) || !(w > 0)) continue;
      JointRigReport& r = out.per_joint[rig.weights.joint[i]];
      r.max_weight = std::max(r.max_weight, w), ++r.weighted_vertices;
    }
}

// Per joint its rigid core: the referenced vertices whose strongest weight, at
// least core_weight, is on it; empty when fewer than min_core_vertices.
std::vector<std::vector<uint32_t>> rigid_cores(const Topology& topology,
                                               const std::vector<int32_t>& strongest,
                                               const std::vector<double>& strength, size_t joints,
                                               const SkinRigOptions& options) {
  std::vector<std::vector<uint32_t>> core(joints);
  for (size_t v = 0; v < strongest.size(); ++v)
    if (topology.referenced(v) && strongest[v] >= 0 && strength[v] >= options.core_weight)
      core[size_t(strongest[v])].push_back(uint32_t(v));
  for (std::vector<uint32_t>& c : core)
    if (c.size() < options.min_core_vertices) c.clear();
  return core;
}

// The coreless weighted joints that take a peak (all of them with Peaks::all). A
// coreless joint's vertices already turn with it when there is a handle in its
// subtree and one outside it (the zone between them spreads the rotation): then it
// takes no peak (Peaks::unreached). Leaves first, so a peak counts for the parents;
// then the roots down, for the handles outside.
std::vector<uint8_t> peaked_joints(const Skeleton& skeleton, const std::vector<std::vector<uint32_t>>& core,
                                   const SkinRigReport& out, const SkinRigOptions& options) {
  const size_t joints = skeleton.joints.size();
  std::vector<uint8_t> peaked(joints, 0);
  size_t handles_total = 0;
  for (size_t j = 0; j < joints; ++j) handles_total += !core[j].empty();
  std::vector<size_t> in_subtree(joints, 0);  // handles in the joint's subtree
  for (size_t j = joints; j-- > 0;) {
    in_subtree[j] += !core[j].empty();
    const int32_t parent = skeleton.joints[j].parent;
    if (parent >= 0) in_subtree[size_t(parent)] += in_subtree[j];
  }
  for (size_t j = joints; j-- > 0;) {
    const bool wanted = core[j].empty() && options.peak_margin >= 0 && out.per_joint[j].weighted_vertices;
    const bool spread = in_subtree[j] > 0 && handles_total > in_subtree[j];
    if (wanted && (options.peaks == SkinRigOptions::Peaks::all || !spread)) {
      peaked[j] = 1, ++handles_total;
      for (int32_t a = int32_t(j); a >= 0; a = skeleton.joints[size_t(a)].parent) ++in_subtree[size_t(a)];
    }
  }
  return peaked;
}

// The peaked joints' handle vertices, added to `core`: where the joint is the
// strongest influence, within peak_margin of its largest weight (disjoint from
// every core: a vertex has one strongest joint); for a joint nowhere the strongest,
// the unclaimed vertices near its own largest weight (skeleton order decides
// between such joints).
void add_peaks(const Rig& rig, const Topology& topology, const std::vector<int32_t>& strongest,
               const std::vector<double>& strength, const std::vector<uint8_t>& peaked,
               const SkinRigReport& out, const SkinRigOptions& options,
               std::vector<std::vector<uint32_t>>& core) {
  const size_t n = strongest.size();
  for (size_t v = 0; v < n; ++v) {
    if (!topology.referenced(v) || strongest[v] < 0) continue;
    const size_t j = size_t(strongest[v]);
    if (peaked[j] && strength[v] >= out.per_joint[j].max_weight - options.peak_margin)
      core[j].push_back(uint32_t(v));
  }
  std::vector<uint8_t> claimed(n, 0);
  for (const std::vector<uint32_t>& c : core)
    for (uint32_t v : c) claimed[v] = 1;
  for (size_t j = 0; j < core.size(); ++j) {
    if (!peaked[j] || !core[j].empty()) continue;
    const double from = out.per_joint[j].max_weight - options.peak_margin;
    for (size_t v = 0; v < n; ++v) {
      if (claimed[v] || !topology.referenced(v)) continue;
      for (uint32_t i = rig.weights.begin[v]; i < rig.weights.begin[v + 1]; ++i)
        if (rig.weights.joint[i] == j && rig.weights.weight[i] > 0 && rig.weights.weight[i] >= from)
          core[j].push_back(uint32_t(v)), claimed[v] = 1;
    }
  }
}

// Per joint, how its handle drives it, in `out`'s report, with warnings for the
// joints driven by their peaks and for the weighted joints without a handle.
void report_drives(const Rig& rig, const std::vector<std::vector<uint32_t>>& core,
                   const std::vector<uint8_t>& peaked, const SkinRigOptions& options, SkinRigReport& out) {
  size_t peaks = 0, without = 0;
  std::string example;
  for (size_t j = 0; j < core.size(); ++j) {
    JointRigReport& r = out.per_joint[j];
    r.handle_vertices = core[j].size();
    r.min_handle_weight = min_weight_on(rig, j, core[j]);
    if (!r.weighted_vertices)
      r.drive = JointDrive::unweighted;
    else if (core[j].empty())
      r.drive = JointDrive::others, example = example.empty() ? r.name : example, ++without;
    else
      r.drive = peaked[j] ? JointDrive::peak : JointDrive::core;
    peaks += r.drive == JointDrive::peak;
  }
  if (peaks)
    out.warnings.push_back(std::to_string(peaks) + " joint(s) have fewer than " +
                           std::to_string(options.min_core_vertices) +
                           " vertices weighted >= " + shortest(options.core_weight) +
                           ": their handles are their peaks (their weights within " +
                           shortest(options.peak_margin) + " of their largest; see the per-joint lines)");
  if (without)
    out.warnings.push_back(std::to_string(without) +
                           " weighted joint(s) have no handle of their own (first: \"" + example +
                           "\"): their vertices turn with the handles in their subtree and around it "
                           "(--peaks all gives them their peaks)");
}

// Each joint's handle vertices, in increasing order: its rigid core (the vertices
// used by a face whose strongest weight, at least core_weight, is on it; ties: the
// lower joint index) or, when that has fewer than min_core_vertices vertices, its
// peak (SkinRigOptions::peak_margin; empty with a negative margin). Fills `out`'s
// per-joint report and warnings. `strongest` and `strength`: each vertex's strongest
// joint (-1: none) and its weight.
std::vector<std::vector<uint32_t>> joint_cores(const Mesh& mesh, const Topology& topology, const Rig& rig,
                                               const SkinRigOptions& options, SkinRigReport& out,
                                               std::vector<int32_t>& strongest,
                                               std::vector<double>& strength) {
  const size_t n = mesh.positions.size();
  check_weights(rig, n);
  if (!(options.core_weight > 0 && options.core_weight <= 1))
    throw Error("core weight " + std::to_string(options.core_weight) + " is not in (0, 1]");
  if (!(options.peak_margin < 1))
    throw Error("peak margin " + std::to_string(options.peak_margin) + " is not below 1");
  check_joint_names(rig.skeleton);
  weigh_joints(rig, topology, n, out, strongest, strength);
  std::vector<std::vector<uint32_t>> core =
      rigid_cores(topology, strongest, strength, rig.skeleton.joints.size(), options);
  const std::vector<uint8_t> peaked = peaked_joints(rig.skeleton, core, out, options);
  add_peaks(rig, topology, strongest, strength, peaked, out, options, core);
  report_drives(rig, core, peaked, options, out);
  return core;
}

// The handle of joint j's core `vertices`, named by the joint, pivoted at its rest world position.
HandleSpec joint_handle(const Skeleton& skeleton, const std::vector<Eigen::Matrix4d>& rest_world, size_t j,
                        std::vector<uint32_t> vertices) {
  HandleSpec h;
  h.name = skeleton.joints[j].name;
  h.vertices = std::move(vertices);
  h.pivot = Eigen::Vector3d(rest_world[j].topRightCorner<3, 1>());
  return h;
}

}  // namespace

RoiSpec rig_from_skin(const Mesh& mesh, const Topology& topology, const Rig& rig,
                      const SkinRigOptions& options, SkinRigReport* report) {
  const size_t n = mesh.positions.size();
  const Skeleton& skeleton = rig.skeleton;
  const size_t joints = skeleton.joints.size();
  SkinRigReport local;
  SkinRigReport& out = report ? *report : local;
  std::vector<int32_t> strongest;
  std::vector<double> strength;
  std::vector<std::vector<uint32_t>> core =
      joint_cores(mesh, topology, rig, options, out, strongest, strength);

  // Components without a core vertex: anchored by their most strongly weighted vertex.
  std::vector<uint8_t> in_core(n, 0);
  for (const auto& c : core)
    for (uint32_t v : c) in_core[v] = 1;
  std::vector<uint8_t> seen(n, 0);
  size_t anchored = 0;
  for (size_t start = 0; start < n; ++start) {
    if (seen[start] || !topology.referenced(start)) continue;
    std::vector<uint32_t> stack = {uint32_t(start)}, component;
    seen[start] = 1;
    bool has_core = false;
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      component.push_back(v);
      has_core |= in_core[v] != 0;
      for (uint32_t e = topology.ring_begin[v]; e < topology.ring_begin[v + 1]; ++e)
        if (!seen[topology.ring[e]]) seen[topology.ring[e]] = 1, stack.push_back(topology.ring[e]);
    }
    if (has_core) continue;
    uint32_t best = component[0];
    for (uint32_t v : component)
      if (strength[v] > strength[best] || (strength[v] == strength[best] && v < best)) best = v;
    if (strongest[best] < 0) throw Error("vertex " + std::to_string(best) + " has no skin weight");
    const size_t j = size_t(strongest[best]);
    std::vector<uint32_t>& c = core[j];
    c.insert(std::upper_bound(c.begin(), c.end(), best), best);
    JointRigReport& r = out.per_joint[j];
    if (r.drive == JointDrive::others) r.drive = JointDrive::peak;  // the anchor is its peak (one vertex)
    r.handle_vertices = c.size(), r.min_handle_weight = min_weight_on(rig, j, c);
    ++anchored;
  }
  if (anchored)
    out.warnings.push_back(std::to_string(anchored) +
                           " connected component(s) have no core or peak vertex: each follows its most "
                           "strongly weighted vertex's joint");

  RoiSpec roi;
  roi.name = "skin";
  for (size_t v = 0; v < n; ++v)
    if (topology.referenced(v)) roi.region.push_back(uint32_t(v));
  const std::vector<Eigen::Matrix4d> world = skeleton.rest_world();
  for (size_t j = 0; j < joints; ++j) {
    if (core[j].empty()) continue;
    out.handle_vertices += core[j].size();
    out.peak_handles += out.per_joint[j].drive == JointDrive::peak;
    roi.handles.push_back(joint_handle(skeleton, world, j, core[j]));
  }
  if (roi.handles.empty())
    throw Error(
        "no joint has a core or a peak (every vertex's weights are below the core weight, and peaks are "
        "off)");
  out.handles = roi.handles.size();
  out.free_vertices = roi.region.size() - out.handle_vertices;
  return roi;
}

std::vector<RoiSpec> rig_rois_from_skin(const Mesh& mesh, const Topology& topology, const Rig& rig,
                                        std::vector<RoiSpec> layout, const SkinRigOptions& options,
                                        SkinRigReport* report) {
  SkinRigReport local;
  SkinRigReport& out = report ? *report : local;
  std::vector<int32_t> strongest;
  std::vector<double> strength;
  const std::vector<std::vector<uint32_t>> core =
      joint_cores(mesh, topology, rig, options, out, strongest, strength);
  const Skeleton& skeleton = rig.skeleton;
  const std::vector<Eigen::Matrix4d> world = skeleton.rest_world();
  std::vector<uint8_t> taken(mesh.positions.size(), 0);  // in a handle the spec lists
  for (RoiSpec& roi : layout) {
    std::vector<uint8_t> inside(mesh.positions.size(), 0);
    for (uint32_t v : roi.region) inside[v] = 1;
    for (const HandleSpec& h : roi.handles) {
      for (uint32_t v : h.vertices) taken[v] = 1;
      for (const Joint& joint : skeleton.joints)
        if (h.name == joint.name)
          throw Error("ROI \"" + roi.name + "\": handle \"" + h.name +
                      "\" has the name of a joint, which --rig skin gives its core's handle");
    }
    const size_t listed = roi.handles.size();
    for (size_t j = 0; j < core.size(); ++j) {
      std::vector<uint32_t> part;
      for (uint32_t v : core[j])
        if (inside[v] && !taken[v]) part.push_back(v);
      const bool peak = out.per_joint[j].drive == JointDrive::peak;  // a peak has no minimum size
      if (part.empty() || (!peak && part.size() < options.min_core_vertices)) continue;
      out.handle_vertices += part.size();
      out.peak_handles += peak;
      roi.handles.push_back(joint_handle(skeleton, world, j, std::move(part)));
    }
    if (roi.handles.empty())
      throw Error(
          "ROI \"" + roi.name + "\": no handle (the spec lists none and no joint has a core of at least " +
          std::to_string(options.min_core_vertices) +
          " vertices weighted >= " + std::to_string(options.core_weight) + " or a peak in its region)");
    out.handles += roi.handles.size() - listed;
    size_t handle_vertices = 0;
    for (const HandleSpec& h : roi.handles) handle_vertices += h.vertices.size();
    out.free_vertices += roi.region.size() - std::min(roi.region.size(), handle_vertices);
  }
  return layout;
}

}  // namespace lrc::offline

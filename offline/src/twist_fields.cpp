// The twist fields of a skinned bake (twist.hpp; docs/format.md "Twist").
#include "lrc/offline/twist.hpp"

#include "lrc/offline/arap_reference.hpp"

#include "lrc/format.hpp"

#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cstring>

namespace lrc::offline {

namespace {

enum : uint8_t { kFree = 0, kZero = 1, kOne = 2 };

// Per vertex: kOne, kZero (the Dirichlet sets) or kFree.
std::vector<uint8_t> dirichlet_kinds(const std::vector<double>& w) {
  std::vector<uint8_t> kind(w.size(), kFree);
  for (size_t v = 0; v < w.size(); ++v)
    kind[v] = w[v] >= kTwistRigidWeight ? kOne : w[v] <= kTwistNoWeight ? kZero : kFree;
  return kind;
}

// Per free vertex, its index among the solved unknowns, or -1: a free vertex in a
// component (of the free vertices, through mesh edges) with no Dirichlet neighbour
// is not solved (its field is its subtree weight), nor is a Dirichlet vertex.
std::vector<int32_t> solved_unknowns(const Topology& topo, const std::vector<uint8_t>& kind,
                                     uint32_t& unknown_count) {
  const size_t n = kind.size();
  std::vector<int32_t> index(n, -1);
  std::vector<uint8_t> seen(n, 0);
  std::vector<uint32_t> component, stack;
  unknown_count = 0;
  for (uint32_t s = 0; s < n; ++s) {
    if (kind[s] != kFree || seen[s]) continue;
    component.clear();
    stack.assign(1, s);
    seen[s] = 1;
    bool anchored = false;
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      component.push_back(v);
      for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e) {
        const uint32_t u = topo.ring[e];
        if (kind[u] != kFree)
          anchored = true;
        else if (!seen[u])
          seen[u] = 1, stack.push_back(u);
      }
    }
    if (!anchored) continue;
    std::sort(component.begin(), component.end());  // a deterministic numbering
    for (uint32_t v : component) index[v] = int32_t(unknown_count++);
  }
  return index;
}

}  // namespace

std::vector<uint32_t> twist_children(const Skeleton& skeleton) {
  const size_t n = skeleton.joints.size();
  const std::vector<Eigen::Matrix4d> world = skeleton.rest_world();
  std::vector<uint32_t> child(n, format::kNoJoint);
  std::vector<double> longest(n, -1.0);
  for (size_t c = 0; c < n; ++c) {
    const int32_t p = skeleton.joints[c].parent;
    if (p < 0) continue;
    const double length = (world[c].block<3, 1>(0, 3) - world[size_t(p)].block<3, 1>(0, 3)).norm();
    if (length > longest[size_t(p)]) longest[size_t(p)] = length, child[size_t(p)] = uint32_t(c);
  }
  return child;
}

std::vector<double> subtree_weights(const Rig& rig, uint32_t joint, size_t vertex_count) {
  const std::vector<Joint>& joints = rig.skeleton.joints;
  std::vector<uint8_t> inside(joints.size(), 0);  // parents precede children: one pass
  for (size_t k = joint; k < joints.size(); ++k)
    inside[k] = k == joint || (joints[k].parent >= 0 && inside[size_t(joints[k].parent)]);
  std::vector<double> w(vertex_count, 0.0);
  const SkinWeights& sw = rig.weights;
  for (size_t v = 0; v < vertex_count && v + 1 < sw.begin.size(); ++v)
    for (uint32_t e = sw.begin[v]; e < sw.begin[v + 1]; ++e)
      if (sw.joint[e] < inside.size() && inside[sw.joint[e]]) w[v] += sw.weight[e];
  return w;
}

std::vector<double> harmonic_twist_field(const Topology& topo, const std::vector<double>& edge_weight,
                                         const std::vector<double>& w) {
  std::vector<double> g = w;
  const std::vector<uint8_t> kind = dirichlet_kinds(w);
  if (std::find(kind.begin(), kind.end(), kOne) == kind.end()) return g;  // no rigid vertex: g = W
  for (size_t v = 0; v < w.size(); ++v)
    if (kind[v] != kFree) g[v] = kind[v] == kOne ? 1.0 : 0.0;
  uint32_t m = 0;
  const std::vector<int32_t> index = solved_unknowns(topo, kind, m);
  if (m == 0) return g;
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
  for (uint32_t v = 0; v < w.size(); ++v) {
    if (index[v] < 0) continue;
    double diagonal = 0;
    for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e) {
      const uint32_t u = topo.ring[e];
      const double we = edge_weight[topo.ring_edge[e]];
      diagonal += we;
      if (index[u] >= 0)
        t.emplace_back(index[v], index[u], -we);
      else
        rhs[index[v]] += we * g[u];  // a Dirichlet neighbour (a free one is in v's component)
    }
    t.emplace_back(index[v], index[v], diagonal);
  }
  Eigen::SparseMatrix<double> L(m, m);
  L.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(L);
  if (solver.info() != Eigen::Success) throw Error("twist fields: the Laplacian of a blend zone is singular");
  const Eigen::VectorXd x = solver.solve(rhs);
  for (uint32_t v = 0; v < w.size(); ++v)
    if (index[v] >= 0) g[v] = x[index[v]];
  return g;
}

void snap_twist_field(std::vector<double>& g) {
  for (double& x : g) x = x <= kTwistSnap ? 0.0 : x >= 1 - kTwistSnap ? 1.0 : x;
}

size_t TwistTables::split_joints() const {
  return size_t(std::count_if(child.begin(), child.end(), [](uint32_t c) { return c != format::kNoJoint; }));
}

namespace {

// Per vertex: 1 when some ROI may move it (a free or handle vertex of that ROI).
std::vector<uint8_t> movable_vertices(const Mesh& mesh, const Topology& topo,
                                      const std::vector<RoiSpec>& rois) {
  std::vector<uint8_t> movable(mesh.positions.size(), 0);
  for (const RoiSpec& roi : rois) {
    const RoiRoles roles = classify_roi(roi, mesh, topo);
    for (size_t v = 0; v < movable.size(); ++v)
      if (roles.role[v] == RoiRoles::free || roles.role[v] == RoiRoles::handle) movable[v] = 1;
  }
  return movable;
}

// Whether joint k lies strictly below joint b (parents precede children).
bool strictly_below(const Skeleton& sk, uint32_t k, uint32_t b) {
  for (int32_t p = sk.joints[k].parent; p >= 0; p = sk.joints[size_t(p)].parent)
    if (uint32_t(p) == b) return true;
  return false;
}

// One vertex's base and entries from the snapped fields (`field[j]` empty: 0 everywhere).
void vertex_twists(const Skeleton& sk, const std::vector<std::vector<double>>& field,
                   const std::vector<uint32_t>& depth, uint32_t v, TwistTables& t) {
  const size_t n = sk.joints.size();
  std::vector<uint8_t> whole(n, 0);  // g = 1 on the joint and every ancestor
  uint32_t base = format::kNoJoint;
  for (uint32_t j = 0; j < n; ++j) {
    if (field[j].empty() || field[j][v] != 1.0) continue;
    const int32_t p = sk.joints[j].parent;
    whole[j] = p < 0 || whole[size_t(p)];
    if (whole[j] && (base == format::kNoJoint || depth[j] > depth[base])) base = j;
  }
  for (uint32_t j = 0; j < n; ++j) {
    if (field[j].empty() || field[j][v] == 0.0) continue;
    const bool fractional = field[j][v] < 1.0;
    const bool below = base == format::kNoJoint || strictly_below(sk, j, base);
    if (fractional && below) {
      t.entry_joint.push_back(j);
      t.entry_fraction.push_back(float(field[j][v]));
    } else if (fractional || (j != base && !strictly_below(sk, base, j))) {
      ++t.dropped;  // a twist off the chain from a root to the base
    }
  }
  t.base[v] = base;
}

}  // namespace

TwistTables bake_twist_tables(const Mesh& mesh, const Topology& topo, const Rig& rig,
                              const std::vector<RoiSpec>& rois) {
  const Skeleton& sk = rig.skeleton;
  const size_t n = mesh.positions.size(), joints = sk.joints.size();
  TwistTables t;
  t.child = twist_children(sk);
  const std::vector<double> edge_weight = arap_edge_weights(mesh, topo, ArapWeights::cotangent);
  std::vector<std::vector<double>> field(joints);
  std::vector<uint32_t> depth(joints, 0);
  for (uint32_t j = 0; j < joints; ++j) {
    if (sk.joints[j].parent >= 0) depth[j] = depth[size_t(sk.joints[j].parent)] + 1;
    if (t.child[j] == format::kNoJoint) continue;
    const std::vector<double> w = subtree_weights(rig, j, n);
    if (std::all_of(w.begin(), w.end(), [](double x) { return x <= kTwistNoWeight; })) continue;
    field[j] = harmonic_twist_field(topo, edge_weight, w);
    snap_twist_field(field[j]);
  }
  const std::vector<uint8_t> movable = movable_vertices(mesh, topo, rois);
  t.base.assign(n, format::kNoJoint);
  t.begin.assign(n + 1, 0);
  for (uint32_t v = 0; v < n; ++v) {
    if (movable[v]) vertex_twists(sk, field, depth, v, t);
    t.begin[v + 1] = uint32_t(t.entry_joint.size());
  }
  return t;
}

std::vector<uint32_t> twist_section(const TwistTables& t) {
  format::TwistHeader h{};
  h.joint_count = uint32_t(t.child.size());
  h.entry_total = uint32_t(t.entry_joint.size());
  std::vector<uint32_t> s(sizeof h / 4);
  std::memcpy(s.data(), &h, sizeof h);
  s.insert(s.end(), t.child.begin(), t.child.end());
  s.insert(s.end(), t.base.begin(), t.base.end());
  s.insert(s.end(), t.begin.begin(), t.begin.end());
  for (size_t e = 0; e < t.entry_joint.size(); ++e) {
    uint32_t bits;
    std::memcpy(&bits, &t.entry_fraction[e], 4);
    s.push_back(t.entry_joint[e]);
    s.push_back(bits);
  }
  return s;
}

TwistSummary twist_summary(const TwistTables& t) {
  TwistSummary s;
  s.present = true;
  s.child = t.child;
  s.entries = t.entry_joint.size();
  s.dropped = t.dropped;
  for (size_t v = 0; v < t.base.size(); ++v)
    if (t.begin[v + 1] > t.begin[v]) ++s.blended_vertices;
  return s;
}

std::string twist_summary_text(const TwistSummary& s, const std::vector<std::string>& names) {
  if (!s.present) return "twist fields: none\n";
  std::string joints;
  size_t split = 0;
  for (size_t j = 0; j < s.child.size(); ++j) {
    if (s.child[j] == format::kNoJoint) continue;
    const auto name = [&](size_t k) { return k < names.size() ? names[k] : "joint" + std::to_string(k); };
    joints += std::string(split++ ? ", " : "") + name(j) + " -> " + name(s.child[j]);
  }
  std::string text = "twist fields: " + std::to_string(split) + " split joints, " +
                     std::to_string(s.entries) + " fractional entries on " +
                     std::to_string(s.blended_vertices) + " vertices";
  if (s.dropped)
    text += ", " + std::to_string(s.dropped) + " twists dropped (a joint off its vertex's chain)";
  return text + "\n" + (split ? "  split joints: " + joints + "\n" : "");
}

}  // namespace lrc::offline

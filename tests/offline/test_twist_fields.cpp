// The twist fields (offline twist.hpp, docs/format.md "Twist"): the twist children,
// the harmonic fields (range, Dirichlet sets, residual, monotone down a chain, the
// component rule), the per-vertex tables, the loader binding them, and lrc-bake's
// --twist, on the procedural skinned arm and on CesiumMan and the fox
// (../shared/meshes; skipped with a message when absent).
#include "asset_impl.hpp"
#include "lrc/format.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/arap_reference.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/inspect.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/rig.hpp"
#include "lrc/offline/twist.hpp"
#include "support/cli_run.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace lrc;
using namespace lrc::offline;

namespace {

struct Character {
  Mesh mesh;
  Rig rig;
  std::vector<RoiSpec> rois;
  Topology topo;
};

Character arm_character() {
  SkinnedSample s = make_skinned_arm();
  Character c{std::move(s.mesh), std::move(s.rig), std::move(s.rois), {}};
  c.topo = build_topology(c.mesh);
  return c;
}

// A shared glTF character rigged as `lrc-bake --rig skin` rigs it; false (skipped) when absent.
bool shared_character(const std::string& file, Character& c) {
  const std::string path = test::shared_mesh(file);
  if (path.empty()) return false;
  ImportedMesh m = import_mesh_file(path);
  c.mesh = std::move(m.mesh);
  c.rig = std::move(m.rig);
  c.topo = build_topology(c.mesh);
  c.rois = {rig_from_skin(c.mesh, c.topo, c.rig)};
  return true;
}

// The free vertices (neither Dirichlet set) in a component of the free vertices with
// no Dirichlet neighbour, found independently of the field's solve.
std::vector<uint8_t> unanchored(const Topology& topo, const std::vector<double>& w) {
  const auto is_free = [&](uint32_t v) { return w[v] > kTwistNoWeight && w[v] < kTwistRigidWeight; };
  std::vector<int> component(w.size(), -1);
  std::vector<uint8_t> anchored;
  for (uint32_t s = 0; s < w.size(); ++s) {
    if (!is_free(s) || component[s] >= 0) continue;
    const int id = int(anchored.size());
    anchored.push_back(0);
    std::vector<uint32_t> stack = {s};
    component[s] = id;
    while (!stack.empty()) {
      const uint32_t v = stack.back();
      stack.pop_back();
      for (uint32_t e = topo.ring_begin[v]; e < topo.ring_begin[v + 1]; ++e) {
        const uint32_t u = topo.ring[e];
        if (!is_free(u))
          anchored[size_t(id)] = 1;
        else if (component[u] < 0)
          component[u] = id, stack.push_back(u);
      }
    }
  }
  std::vector<uint8_t> out(w.size(), 0);
  for (size_t v = 0; v < w.size(); ++v) out[v] = component[v] >= 0 && !anchored[size_t(component[v])];
  return out;
}

// One joint's field against its definition: returns the snapped field.
std::vector<double> check_field(const Character& c, const std::vector<double>& edge_weight, uint32_t j) {
  const std::vector<double> w = subtree_weights(c.rig, j, c.mesh.positions.size());
  const std::vector<double> raw = harmonic_twist_field(c.topo, edge_weight, w);
  std::vector<double> g = raw;
  snap_twist_field(g);
  const bool rigid_somewhere =
      std::any_of(w.begin(), w.end(), [](double x) { return x >= kTwistRigidWeight; });
  const std::vector<uint8_t> lone = unanchored(c.topo, w);
  double worst_residual = 0;
  size_t range_bad = 0, dirichlet_bad = 0, rule_bad = 0, snap_bad = 0;
  for (uint32_t v = 0; v < w.size(); ++v) {
    range_bad += !(g[v] >= 0 && g[v] <= 1);
    snap_bad += (g[v] > 0 && g[v] <= kTwistSnap) || (g[v] < 1 && g[v] >= 1 - kTwistSnap);
    if (!rigid_somewhere || lone[v]) {
      rule_bad += raw[v] != w[v];
      continue;
    }
    if (w[v] >= kTwistRigidWeight || w[v] <= kTwistNoWeight) {
      dirichlet_bad += raw[v] != (w[v] >= kTwistRigidWeight ? 1.0 : 0.0);
      continue;
    }
    double lg = 0, diagonal = 0;
    for (uint32_t e = c.topo.ring_begin[v]; e < c.topo.ring_begin[v + 1]; ++e) {
      const double we = edge_weight[c.topo.ring_edge[e]];
      lg += we * (raw[v] - raw[c.topo.ring[e]]), diagonal += we;
    }
    worst_residual = std::max(worst_residual, std::fabs(lg) / diagonal);
  }
  CHECK_MESSAGE(range_bad == 0, "joint " << j);
  CHECK_MESSAGE(snap_bad == 0, "joint " << j);
  CHECK_MESSAGE(dirichlet_bad == 0, "joint " << j);
  CHECK_MESSAGE(rule_bad == 0, "joint " << j);
  CHECK_MESSAGE(worst_residual <= 1e-9, "joint " << j << ": residual " << worst_residual);
  return g;
}

// Every split joint's field checked; g of each split joint at most its split
// parent's; the tables' base and entries exactly what the fields give.
void check_character(const Character& c) {
  const Skeleton& sk = c.rig.skeleton;
  const std::vector<double> edge_weight = arap_edge_weights(c.mesh, c.topo, ArapWeights::cotangent);
  const std::vector<uint32_t> child = twist_children(sk);
  std::vector<std::vector<double>> g(sk.joints.size());
  size_t fields = 0;
  for (uint32_t j = 0; j < sk.joints.size(); ++j)
    if (child[j] != format::kNoJoint) g[j] = check_field(c, edge_weight, j), ++fields;
  CHECK(fields > 0);
  double worst = -1;
  for (uint32_t j = 0; j < sk.joints.size(); ++j) {
    const int32_t p = sk.joints[j].parent;
    if (g[j].empty() || p < 0) continue;
    for (size_t v = 0; v < g[j].size(); ++v) worst = std::max(worst, g[j][v] - g[size_t(p)][v]);
  }
  CHECK_MESSAGE(worst <= 1e-9, "g_child - g_parent up to " << worst);

  const TwistTables t = bake_twist_tables(c.mesh, c.topo, c.rig, c.rois);
  CHECK(t.child == child);
  CHECK(t.dropped == 0);
  size_t mismatched = 0;
  for (uint32_t v = 0; v < c.mesh.positions.size(); ++v) {
    uint32_t base = format::kNoJoint;  // the deepest joint whose chain from its root is all 1
    for (uint32_t j = 0; j < sk.joints.size(); ++j) {
      bool chain = !g[j].empty();
      for (int32_t a = int32_t(j); chain && a >= 0; a = sk.joints[size_t(a)].parent)
        chain = !g[size_t(a)].empty() && g[size_t(a)][v] == 1.0;
      const auto depth = [&](uint32_t k) {
        int d = 0;
        for (int32_t a = sk.joints[k].parent; a >= 0; a = sk.joints[size_t(a)].parent) ++d;
        return d;
      };
      if (chain && (base == format::kNoJoint || depth(j) > depth(base))) base = j;
    }
    std::vector<std::pair<uint32_t, float>> expect;
    for (uint32_t j = 0; j < sk.joints.size(); ++j)
      if (!g[j].empty() && g[j][v] > 0 && g[j][v] < 1) expect.emplace_back(j, float(g[j][v]));
    std::vector<std::pair<uint32_t, float>> got;
    for (uint32_t e = t.begin[v]; e < t.begin[v + 1]; ++e)
      got.emplace_back(t.entry_joint[e], t.entry_fraction[e]);
    mismatched += t.base[v] != base || got != expect;
  }
  CHECK_MESSAGE(mismatched == 0, mismatched << " vertices whose base or entries differ from the fields");
}

}  // namespace

TEST_CASE("twist fields: the twist child is the child with the longest rest bone, ties the lowest index") {
  Skeleton sk;
  sk.joints.resize(6);
  const double lengths[] = {1.0, 2.0, 2.0};  // joints 1, 2, 3: children of the root
  for (int k = 1; k <= 3; ++k) {
    sk.joints[size_t(k)].parent = 0;
    sk.joints[size_t(k)].rest.translation = Eigen::Vector3d(0, lengths[k - 1], 0);
  }
  sk.joints[4].parent = 1;  // joint 4 under joint 1, joint 5 under joint 4 (leaf)
  sk.joints[4].rest.translation = Eigen::Vector3d(0.5, 0, 0);
  sk.joints[5].parent = 4;
  sk.joints[5].rest.translation = Eigen::Vector3d(0, 0, 3);
  sk.joints[0].rest.scale = Eigen::Vector3d(1, 3, 1);  // rest bones are measured in world space
  sk.joints[4].rest.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()));
  const std::vector<uint32_t> child = twist_children(sk);
  const std::vector<uint32_t> expect = {2, 4, format::kNoJoint, format::kNoJoint, 5, format::kNoJoint};
  CHECK(child == expect);
  sk.joints[0].rest.scale = Eigen::Vector3d(1, 1, 1);
  sk.joints[1].rest.translation = Eigen::Vector3d(0, 0, 2.5);
  CHECK(twist_children(sk)[0] == 1);
}

TEST_CASE("twist fields: the component rule, and a joint that never reaches the rigid weight") {
  // Two bars, one mesh: bar A (vertices [0, n)) rigid in the joint below z = 0.5,
  // then a cubic fall to 0 at z = 1.5 (the harmonic blend is linear in z instead);
  // bar B wholly in the blend (0.5).
  const Mesh bar = make_bar(8, 21, 0.2, 2.0);
  Mesh two = bar;
  const uint32_t n = uint32_t(bar.positions.size());
  for (const Eigen::Vector3d& p : bar.positions) two.positions.push_back(p + Eigen::Vector3d(1, 0, 0));
  for (const Face& f : bar.faces) two.faces.push_back({f[0] + n, f[1] + n, f[2] + n});
  const Topology topo = build_topology(two);
  const std::vector<double> ew = arap_edge_weights(two, topo, ArapWeights::cotangent);
  std::vector<double> w(2 * n, 0.5);
  for (uint32_t v = 0; v < n; ++v) w[v] = std::pow(std::clamp(1.5 - two.positions[v].z(), 0.0, 1.0), 3.0);
  const std::vector<double> g = harmonic_twist_field(topo, ew, w);
  size_t b_equal = 0, a_solved = 0;
  for (uint32_t v = n; v < 2 * n; ++v) b_equal += g[v] == 0.5;
  for (uint32_t v = 0; v < n; ++v) a_solved += w[v] > 0 && w[v] < 1 && std::fabs(g[v] - w[v]) > 0.1;
  CHECK(b_equal == n);
  CHECK(a_solved > 0);  // bar A's blend is the harmonic field, not its weights
  for (uint32_t v = 0; v < n; ++v) {
    if (w[v] >= 1) CHECK(g[v] == 1.0);
    if (w[v] <= 0) CHECK(g[v] == 0.0);
  }
  // No vertex reaches the rigid weight: the field is the weight everywhere.
  std::vector<double> low(2 * n);
  for (uint32_t v = 0; v < 2 * n; ++v) low[v] = 0.9 * w[v];
  CHECK(harmonic_twist_field(topo, ew, low) == low);
}

TEST_CASE("twist fields: the skinned arm's fields and tables") {
  const Character c = arm_character();
  check_character(c);
  const TwistTables t = bake_twist_tables(c.mesh, c.topo, c.rig, c.rois);
  CHECK(t.split_joints() == 2);
  CHECK(t.entry_joint.size() > 0);
  for (uint32_t v = 0; v < c.mesh.positions.size(); ++v) CHECK(t.base[v] != format::kNoJoint);
  // Vertices no ROI may move take no twist: a ROI over the arm below z = 2.2,
  // handled by the shoulder and elbow cores there (its boundary ring is fixed).
  RoiSpec part;
  part.name = "upper";
  for (uint32_t v = 0; v < c.mesh.positions.size(); ++v)
    if (c.mesh.positions[v].z() < 2.2) part.region.push_back(v);
  for (const HandleSpec& h : c.rois[0].handles) {
    HandleSpec cut = h;
    cut.vertices.clear();
    for (uint32_t v : h.vertices)
      if (std::binary_search(part.region.begin(), part.region.end(), v)) cut.vertices.push_back(v);
    if (!cut.vertices.empty()) part.handles.push_back(cut);
  }
  REQUIRE(part.handles.size() == 2);
  const RoiRoles roles = classify_roi(part, c.mesh, c.topo);
  const TwistTables tp = bake_twist_tables(c.mesh, c.topo, c.rig, {part});
  size_t still = 0, moving = 0, wrong = 0;
  for (uint32_t v = 0; v < c.mesh.positions.size(); ++v) {
    const bool movable = roles.role[v] == RoiRoles::free || roles.role[v] == RoiRoles::handle;
    if (movable) {
      ++moving;
      wrong += tp.base[v] != t.base[v] || tp.begin[v + 1] - tp.begin[v] != t.begin[v + 1] - t.begin[v];
    } else {
      ++still;
      wrong += tp.base[v] != format::kNoJoint || tp.begin[v + 1] != tp.begin[v];
    }
  }
  CHECK(still > 0);
  CHECK(moving > 0);
  CHECK(wrong == 0);
}

TEST_CASE("twist fields: CesiumMan's and the fox's fields and tables (shared meshes)") {
  for (const char* file : {"cesium-man.glb", "fox.glb"}) {
    Character c;
    if (!shared_character(file, c)) continue;
    INFO(file);
    check_character(c);
  }
}

TEST_CASE("twist fields: the loader accepts the bake and binds the tables; twist off writes no TWST") {
  const Character c = arm_character();
  BakeOptions options;
  options.rig = &c.rig;
  options.twist_fields = true;
  const BakeResult on = bake_asset(c.mesh, {}, c.topo, c.rois, options);
  CHECK(on.twist.present);
  CHECK(on.twist.entries > 0);
  Asset* a = nullptr;
  REQUIRE(load_asset(on.bytes.data(), on.bytes.size(), &a) == Status::ok);
  test::AssetPtr keep(a);
  REQUIRE(a->twist != nullptr);
  const TwistTables t = bake_twist_tables(c.mesh, c.topo, c.rig, c.rois);
  const uint32_t n = uint32_t(c.mesh.positions.size());
  CHECK(a->twist->joint_count == 3);
  CHECK(a->twist->entry_total == t.entry_joint.size());
  CHECK(std::equal(t.child.begin(), t.child.end(), a->twist_child));
  CHECK(std::equal(t.base.begin(), t.base.end(), a->twist_base));
  CHECK(std::equal(t.begin.begin(), t.begin.end(), a->twist_begin));
  size_t differ = 0;
  for (size_t e = 0; e < t.entry_joint.size(); ++e)
    differ +=
        a->twist_entries[e].joint != t.entry_joint[e] || a->twist_entries[e].fraction != t.entry_fraction[e];
  CHECK(differ == 0);
  CHECK(a->twist_begin[n] == a->twist->entry_total);

  options.twist_fields = false;
  const BakeResult off = bake_asset(c.mesh, {}, c.topo, c.rois, options);
  CHECK(!off.twist.present);
  Asset* b = nullptr;
  REQUIRE(load_asset(off.bytes.data(), off.bytes.size(), &b) == Status::ok);
  test::AssetPtr keep_b(b);
  CHECK(b->twist == nullptr);
  CHECK(b->twist_entries == nullptr);
  CHECK(off.bytes.size() < on.bytes.size());
}

TEST_CASE("twist fields: lrc-bake --rig skin writes TWST by default, --twist off does not (shared meshes)") {
  const std::string path = test::shared_mesh("fox.glb");
  if (path.empty()) return;
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake";
  test::TempDir dir;
  const auto has_twist = [&](const std::string& asset) {
    const std::vector<uint8_t> bytes = [&] {
      const std::string s = test::read_file(asset);
      return std::vector<uint8_t>(s.begin(), s.end());
    }();
    return asset_twist_summary(bytes).present;
  };
  const test::ToolRun on =
      test::run_tool(bake, dir, test::quote(path) + " --rig skin -o " + test::quote(dir / "on.lrc"));
  REQUIRE(on.code == 0);
  CHECK(on.out.find("twist fields: 18 split joints, ") != std::string::npos);
  CHECK(has_twist(dir / "on.lrc"));
  const test::ToolRun inspect = test::run_tool(bake, dir, "--inspect " + test::quote(dir / "on.lrc"));
  REQUIRE(inspect.code == 0);
  CHECK(inspect.out.find("twist fields: 18 split joints, ") != std::string::npos);
  CHECK(inspect.out.find("b_LeftForeArm_010 -> b_LeftHand_011") != std::string::npos);
  const test::ToolRun json = test::run_tool(bake, dir, "--inspect --json " + test::quote(dir / "on.lrc"));
  CHECK(
      json.out.find("\"twist\": {\"split_joints\": [{\"joint\": \"_rootJoint\", \"child\": \"b_Root_00\"}") !=
      std::string::npos);

  const test::ToolRun off = test::run_tool(
      bake, dir, test::quote(path) + " --rig skin --twist off -o " + test::quote(dir / "off.lrc"));
  REQUIRE(off.code == 0);
  CHECK(off.out.find("twist fields") == std::string::npos);
  CHECK(!has_twist(dir / "off.lrc"));
  const test::ToolRun off_inspect = test::run_tool(bake, dir, "--inspect " + test::quote(dir / "off.lrc"));
  CHECK(off_inspect.out.find("twist") == std::string::npos);
  // The setting is part of the settings digest.
  CHECK(inspect.out.substr(inspect.out.find("settings digest"), 33) !=
        off_inspect.out.substr(off_inspect.out.find("settings digest"), 33));
  const test::ToolRun bad =
      test::run_tool(bake, dir, test::quote(path) + " --rig skin --twist maybe -o x.lrc");
  CHECK(bad.code == 2);
  const test::ToolRun no_rig =
      test::run_tool(bake, dir, test::quote(path) + " --spec none.json --twist off -o x.lrc");
  CHECK(no_rig.code == 2);
  CHECK(no_rig.err.find("--twist applies to --rig skin bakes only") != std::string::npos);
}

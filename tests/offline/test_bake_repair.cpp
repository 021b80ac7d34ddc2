// lrc-bake --repair (repair.hpp: RepairOptions, apply_repair of an ImportedMesh):
// each procedural defect is refused by validate_mesh() before and bakes after; the
// baked asset, posed at rest, gives back every render vertex's repaired position;
// render vertices, UVs, normal groups and skin weights follow the repair. The five
// real models of the assimp test-model package bake with `lrc-bake --repair`.
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/repair.hpp"
#include "lrc/offline/topology.hpp"
#include "lrc/offline/validate.hpp"
#include "support/cli_run.hpp"
#include "support/pose_buffers.hpp"
#include "support/test_support.hpp"
#include "union_find.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <string>
#include <vector>

using namespace lrc::offline;
using lrc::test::quote;
using lrc::test::TempDir;
using lrc::test::ToolRun;

namespace {

const std::string kBake = LRC_BINARY_DIR "/offline/lrc-bake";
const std::string kAssimpModels = "/usr/share/assimp/models";

// The lowest vertex of each connected component of the mesh's faces.
std::vector<uint32_t> component_anchors(const Mesh& mesh) {
  UnionFind components(mesh.positions.size());
  std::vector<uint8_t> used(mesh.positions.size(), 0);
  for (const Face& f : mesh.faces) {
    components.unite(f[0], f[1]);
    components.unite(f[1], f[2]);
    for (uint32_t v : f) used[v] = 1;
  }
  std::vector<uint32_t> anchors;
  std::vector<uint8_t> seen(mesh.positions.size(), 0);
  for (uint32_t v = 0; v < mesh.positions.size(); ++v)
    if (used[v] && !seen[components.find(v)]) seen[components.find(v)] = 1, anchors.push_back(v);
  return anchors;
}

// One ROI over every used vertex, one handle "anchor" holding a vertex of each component.
RoiSpec whole_mesh_roi(const Mesh& mesh) {
  RoiSpec roi;
  roi.name = "all";
  for (uint32_t v = 0; v < mesh.positions.size(); ++v) roi.region.push_back(v);
  std::vector<uint8_t> used(mesh.positions.size(), 0);
  for (const Face& f : mesh.faces)
    for (uint32_t v : f) used[v] = 1;
  roi.region.erase(std::remove_if(roi.region.begin(), roi.region.end(), [&](uint32_t v) { return !used[v]; }),
                   roi.region.end());
  roi.handles.push_back({"anchor", component_anchors(mesh), std::nullopt});
  return roi;
}

// Every render face corner names the render vertex of its mesh face corner.
void check_render_maps_mesh(const ImportedMesh& m) {
  REQUIRE(m.render.faces.size() == m.mesh.faces.size());
  for (size_t f = 0; f < m.mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      REQUIRE(m.render.render_to_vertex[m.render.faces[f][k]] == m.mesh.faces[f][k]);
}

// Repairs `imported` as lrc-bake --repair does, checks it validates, bakes it, poses it
// at rest (identity handles) and checks every render vertex against its repaired
// vertex's rest position. Returns the plan.
MeshRepair repair_bake_and_pose(const ImportedMesh& imported, ImportedMesh* repaired_out = nullptr) {
  CHECK_FALSE(validate_mesh(imported.mesh).ok());
  const MeshRepair plan = plan_repair(imported.mesh, bake_repair_options(imported));
  const ImportedMesh repaired = apply_repair(plan, imported);
  const MeshReport report = validate_mesh(repaired.mesh);
  REQUIRE_MESSAGE(report.ok(), report.problems.front());
  CHECK(plan.remaining.empty());
  if (!repaired.render.render_to_vertex.empty()) check_render_maps_mesh(repaired);

  const Topology topo = build_topology(repaired.mesh);
  BakeOptions options;
  options.rig = &repaired.rig;
  const BakeResult baked = bake_asset(repaired.mesh, repaired.render, repaired.attributes, topo,
                                      {whole_mesh_roi(repaired.mesh)}, options);
  lrc::Asset* asset = nullptr;
  const lrc::Status s = lrc::load_asset(baked.bytes.data(), baked.bytes.size(), &asset);
  REQUIRE_MESSAGE(s == lrc::Status::ok, lrc::status_message(s));
  {
    lrc::test::PoseBuffers buffers(asset);
    REQUIRE(buffers.job().run() == lrc::Status::ok);
    const uint32_t* map = lrc::asset_render_to_vertex(asset);
    const double tolerance = 1e-5 * bounding_box_diagonal(repaired.mesh.positions);
    double worst = 0;
    for (uint32_t r = 0; r < lrc::asset_render_vertex_count(asset); ++r) {
      if (!repaired.render.render_to_vertex.empty()) REQUIRE(map[r] == repaired.render.render_to_vertex[r]);
      const Eigen::Vector3d p(buffers.positions[3 * r], buffers.positions[3 * r + 1],
                              buffers.positions[3 * r + 2]);
      worst = std::max(worst, (p - repaired.mesh.positions[map[r]]).norm());
    }
    CHECK(worst <= tolerance);
  }
  lrc::destroy_asset(asset);
  if (repaired_out) *repaired_out = repaired;
  return plan;
}

ImportedMesh imported_from(const Mesh& mesh) {
  ImportedMesh m;
  m.mesh = mesh;
  return m;
}

// Grid `b` appended to `a`, shifted by `offset`, its vertex k being a's shared[k] where given.
Mesh joined(const Mesh& a, const Mesh& b, const Eigen::Vector3d& offset, const std::vector<int>& shared) {
  Mesh out = a;
  std::vector<uint32_t> id(b.positions.size());
  for (size_t k = 0; k < b.positions.size(); ++k) {
    if (k < shared.size() && shared[k] >= 0) {
      id[k] = uint32_t(shared[k]);
      continue;
    }
    id[k] = uint32_t(out.positions.size());
    out.positions.push_back(b.positions[k] + offset);
  }
  for (const Face& f : b.faces) out.faces.push_back({id[f[0]], id[f[1]], id[f[2]]});
  return out;
}

}  // namespace

TEST_CASE("bake repair: a bowtie vertex is split and each fan bakes and poses exactly at rest") {
  const Mesh grid = make_grid(4, 4);  // vertex 24 is the far corner (1, 1, 0)
  const Mesh bowtie = joined(grid, grid, {1, 1, 0}, {24});
  ImportedMesh repaired;
  const MeshRepair plan = repair_bake_and_pose(imported_from(bowtie), &repaired);
  CHECK(plan.split_vertices == 1);
  CHECK(plan.new_vertices == 1);
  REQUIRE(plan.source_vertex.size() == bowtie.positions.size() + 1);
  CHECK(plan.source_vertex.back() == 24);
  CHECK(repaired.mesh.positions.back() == bowtie.positions[24]);
  CHECK(plan.actions.back().find("split 1 non-manifold vertex") != std::string::npos);
}

TEST_CASE("bake repair: a zero-area face and a repeated-vertex face are dropped") {
  Mesh grid = make_grid(4, 4);
  const size_t faces = grid.faces.size();
  // A midpoint on the boundary edge 0-1, and a flat face along that edge.
  grid.positions.push_back(0.5 * (grid.positions[0] + grid.positions[1]));
  grid.faces.push_back({0, uint32_t(grid.positions.size() - 1), 1});
  grid.faces.push_back({2, 2, 7});  // names vertex 2 twice
  const MeshRepair plan = repair_bake_and_pose(imported_from(grid));
  CHECK(plan.zero_area_faces == 1);
  CHECK(plan.repeated_vertex_faces == 1);
  CHECK(plan.faces.size() == faces);
  CHECK(plan.unreferenced_vertices == 1);  // the midpoint
  CHECK(plan.actions[0].find("face " + std::to_string(faces + 1) + ")") != std::string::npos);
  CHECK(plan.actions[1].find("1 zero-area face (face " + std::to_string(faces)) != std::string::npos);
  // lrc-morph's plan (no options) leaves zero-area faces to validation.
  CHECK(plan_repair(grid).remaining.size() == 1);
}

TEST_CASE("bake repair: exact duplicate vertices are welded into one sheet") {
  const Mesh grid = make_grid(4, 4);  // rows of 5; the top row of one, the bottom row of the other
  Mesh two = joined(grid, grid, {0, 1, 0}, {});
  CHECK(validate_mesh(two).components == 2);
  two.faces.push_back({0, 0, 1});  // so that it needs repairing (a valid mesh would bake as two sheets)
  ImportedMesh repaired;
  const MeshRepair plan = repair_bake_and_pose(imported_from(two), &repaired);
  CHECK(plan.welded_vertices == 5);
  CHECK(plan.unreferenced_vertices == 5);
  CHECK(validate_mesh(repaired.mesh).components == 1);
  CHECK(plan.actions[0].find("welded 5 vertices onto a lower vertex at the same position (25 -> 20") !=
        std::string::npos);
  // Without the option the sheets stay apart.
  CHECK(plan_repair(two).welded_vertices == 0);
}

TEST_CASE("bake repair: render vertices, UVs and normal groups follow a split vertex") {
  const Mesh grid = make_grid(2, 2);  // 9 vertices, vertex 8 the far corner
  const Mesh bowtie = joined(grid, grid, {1, 1, 0}, {8});
  ImportedMesh in = imported_from(bowtie);
  // One render vertex per welded vertex (so the bowtie's corner is one render vertex
  // shared by both fans), plus a UV set and one normal group per welded vertex.
  for (uint32_t v = 0; v < bowtie.positions.size(); ++v) {
    in.render.render_to_vertex.push_back(v);
    in.attributes.normal_groups.push_back(v);
  }
  in.render.faces = bowtie.faces;
  in.attributes.uv_sets.resize(1);
  for (const auto& p : bowtie.positions) in.attributes.uv_sets[0].push_back(p.head<2>().cast<float>());
  ImportedMesh out;
  repair_bake_and_pose(in, &out);
  const size_t n = bowtie.positions.size();
  REQUIRE(out.render.render_to_vertex.size() == n + 1);
  CHECK(out.render.render_to_vertex[n] == n);  // the new render vertex is on the new vertex
  CHECK(out.attributes.uv_sets[0][n] == in.attributes.uv_sets[0][8]);
  REQUIRE(out.attributes.normal_groups.size() == n + 1);
  CHECK(out.attributes.normal_groups[n] == n);  // a group of its own, not vertex 8's
}

TEST_CASE("bake repair: a split vertex of a skinned mesh keeps its skin weights") {
  const SkinnedSample arm = make_skinned_arm();
  ImportedMesh in;
  in.mesh = arm.mesh;
  in.rig = arm.rig;
  if (in.rig.bind_positions.empty()) in.rig.bind_positions = arm.mesh.positions;  // bind pose = rest pose
  // A fin triangle touching the arm at vertex 0 only: vertex 0 gets two fans.
  const uint32_t n = uint32_t(arm.mesh.positions.size());
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(-0.1, 0, 0), Eigen::Vector3d(-0.1, -0.1, 0)}) {
    in.mesh.positions.push_back(arm.mesh.positions[0] + d);
    in.rig.bind_positions.push_back(in.rig.bind_positions[0] + d);
    SkinWeights& w = in.rig.weights;
    for (uint32_t i = w.begin[0]; i < w.begin[1]; ++i)
      w.joint.push_back(w.joint[i]), w.weight.push_back(w.weight[i]);
    w.begin.push_back(uint32_t(w.joint.size()));
  }
  in.mesh.faces.push_back({0, n, n + 1});
  ImportedMesh out;
  const MeshRepair plan = repair_bake_and_pose(in, &out);
  REQUIRE(plan.split_vertices == 1);
  REQUIRE(plan.source_vertex.size() == n + 3);
  CHECK(plan.source_vertex[n + 2] == 0);
  const SkinWeights& w = out.rig.weights;
  REQUIRE(w.begin.size() == n + 4);
  REQUIRE(w.begin[n + 3] - w.begin[n + 2] == w.begin[1] - w.begin[0]);
  for (uint32_t i = 0; i < w.begin[1] - w.begin[0]; ++i) {
    CHECK(w.joint[w.begin[n + 2] + i] == w.joint[w.begin[0] + i]);
    CHECK(w.weight[w.begin[n + 2] + i] == w.weight[w.begin[0] + i]);
  }
  CHECK(out.rig.bind_positions[n + 2] == in.rig.bind_positions[0]);
}

TEST_CASE("bake repair: vertices at one position with different skin weights are not welded") {
  const SkinnedSample arm = make_skinned_arm();
  ImportedMesh in;
  in.mesh = arm.mesh;
  in.rig = arm.rig;
  if (in.rig.bind_positions.empty()) in.rig.bind_positions = arm.mesh.positions;  // bind pose = rest pose
  // A copy of the last face on fresh vertices at the same positions, the first of
  // them weighted differently: the other two weld, it does not.
  const Face last = arm.mesh.faces.back();
  Face copy;
  for (int k = 0; k < 3; ++k) {
    copy[k] = uint32_t(in.mesh.positions.size());
    in.mesh.positions.push_back(arm.mesh.positions[last[k]]);
    in.rig.bind_positions.push_back(in.rig.bind_positions[last[k]]);
    SkinWeights& w = in.rig.weights;
    if (k == 0) {
      w.joint.push_back(0), w.weight.push_back(1.0);
      if (w.joint[w.begin[last[0]]] == 0 && w.begin[last[0] + 1] - w.begin[last[0]] == 1) w.joint.back() = 1;
    } else {
      for (uint32_t i = w.begin[last[k]]; i < w.begin[last[k] + 1]; ++i)
        w.joint.push_back(w.joint[i]), w.weight.push_back(w.weight[i]);
    }
    w.begin.push_back(uint32_t(w.joint.size()));
  }
  in.mesh.faces.push_back(copy);
  const MeshRepair plan = plan_repair(in.mesh, bake_repair_options(in));
  CHECK(plan.welded_vertices == 2);
  ImportedMesh plain = in;
  plain.rig = Rig{};
  CHECK(plan_repair(plain.mesh, bake_repair_options(plain)).welded_vertices == 3);
}

TEST_CASE("bake repair: the assimp test models refused for their topology bake with lrc-bake --repair") {
  REQUIRE(lrc::test::file_exists(kBake));
  if (!lrc::test::file_exists(kAssimpModels + "/OBJ/spider.obj")) {
    lrc::test::skip("Debian's assimp-testmodels is not installed (" + kAssimpModels +
                    "; scripts/setup-debian.sh --tests installs it)");
    return;
  }
  TempDir dir;
  for (const char* model : {"OBJ/WusonOBJ.obj", "OFF/Wuson.off", "OBJ/spider.obj", "OBJ/regr01.obj",
                            "glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}) {
    const std::string name = model;
    CAPTURE(name);
    const std::string path = kAssimpModels + "/" + model;
    const ToolRun refused = lrc::test::run_tool(kBake, dir, "--inspect " + quote(path));
    CHECK(refused.code == 1);
    const ToolRun inspected = lrc::test::run_tool(kBake, dir, "--inspect --repair " + quote(path));
    CHECK_MESSAGE(inspected.code == 0, (inspected.out + inspected.err));
    CHECK(inspected.err.find("lrc-bake: repair: ") != std::string::npos);
    // A spec anchoring every component of the repaired mesh (the library's repair is the tool's).
    const ImportedMesh imported = import_mesh_file(path);
    const ImportedMesh repaired =
        apply_repair(plan_repair(imported.mesh, bake_repair_options(imported)), imported);
    std::string indices;
    for (uint32_t v : component_anchors(repaired.mesh))
      indices += (indices.empty() ? "" : ", ") + std::to_string(v);
    lrc::test::write_file(dir / "spec.json", R"({"rois": [{"name": "all", "region": {"all": true}, )"
                                             R"("handles": [{"name": "anchor", "select": {"indices": [)" +
                                                 indices + "]}}]}]}");
    const ToolRun unrepaired = lrc::test::run_tool(
        kBake, dir,
        quote(path) + " --spec " + quote(dir / "spec.json") + " -o " + quote(dir / "m.lrc") + " --quiet");
    CHECK(unrepaired.code == 1);
    CHECK(unrepaired.err.find("lrc-bake: --repair ") != std::string::npos);
    const ToolRun baked = lrc::test::run_tool(kBake, dir,
                                              quote(path) + " --repair --spec " + quote(dir / "spec.json") +
                                                  " -o " + quote(dir / "m.lrc") + " --quiet");
    CHECK_MESSAGE(baked.code == 0, baked.err);
    lrc::Asset* asset = nullptr;
    REQUIRE(lrc::load_asset_file((dir / "m.lrc").c_str(), &asset) == lrc::Status::ok);
    CHECK(lrc::asset_vertex_count(asset) == repaired.mesh.positions.size());
    CHECK(lrc::asset_face_count(asset) == repaired.mesh.faces.size());
    lrc::destroy_asset(asset);
  }
}

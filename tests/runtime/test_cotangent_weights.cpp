// Cotangent Laplacian weights as a bake setting (lrc-bake --weights cotangent,
// the EWGT section): the uniform bake keeps its bytes, the cotangent bake matches
// the paper's two-system reference solver with the same weights and the
// cotangent ARAP oracle, the loader rejects corrupt weights, and the CesiumMan arm
// reaches CGAL ARAP x10's quality at the recommended k.
#include "lrc/format.hpp"
#include "lrc/lrc.h"
#include "lrc/offline/arap_reference.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "support/cli_run.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"
#include "support/pose_refined.hpp"
#include "support/test_support.hpp"

#include "../../bench/cesium_arm.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <functional>

using namespace lrc;
using namespace lrc::test;

namespace {

Baked bake_weighted(const offline::Mesh& mesh, std::vector<offline::RoiSpec> rois,
                    offline::LaplacianWeights weights,
                    offline::Precision precision = offline::Precision::single) {
  offline::BakeOptions options;
  options.precision = precision;
  options.weights = weights;
  return bake_and_load(mesh, std::move(rois), options);
}

offline::RoiSpec bar_bend(const offline::Mesh& bar) {
  return roi_where(
      bar, "bend", [](const Eigen::Vector3d& x) { return x.z() > 0.3; },
      [](const Eigen::Vector3d& x) { return x.z() > 0.95; });
}

// An irregular bar: the procedural bar with its vertices jittered, so that the
// cotangent weights differ from uniform ones (some obtuse angles, clamped).
offline::Mesh jittered_bar() {
  offline::Mesh bar = offline::make_bar(10, 50, 0.1, 1.0);
  uint64_t state = 12345;
  for (Eigen::Vector3d& p : bar.positions)
    for (int i = 0; i < 3; ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      p[i] += 0.006 * (double(state >> 11) / double(1ull << 53) - 0.5);
    }
  return bar;
}

// The section table entry of `tag`, or null.
format::SectionEntry* find_entry(std::vector<uint8_t>& bytes, uint32_t tag) {
  format::Header h;
  std::memcpy(&h, bytes.data(), sizeof h);
  auto* table = reinterpret_cast<format::SectionEntry*>(bytes.data() + sizeof(format::Header));
  for (uint32_t s = 0; s < h.section_count; ++s)
    if (table[s].tag == tag) return &table[s];
  return nullptr;
}

// The section of `tag` taken out of the table (its bytes stay, unreferenced).
void drop_entry(std::vector<uint8_t>& bytes, uint32_t tag) {
  auto* h = reinterpret_cast<format::Header*>(bytes.data());
  auto* table = reinterpret_cast<format::SectionEntry*>(bytes.data() + sizeof(format::Header));
  format::SectionEntry* e = find_entry(bytes, tag);
  REQUIRE(e != nullptr);
  std::memmove(e, e + 1, size_t(table + h->section_count - (e + 1)) * sizeof *e);
  --h->section_count;
}

Status load_resealed(std::vector<uint8_t> bytes) {
  auto* h = reinterpret_cast<format::Header*>(bytes.data());
  h->checksum = format::crc32(bytes.data() + sizeof(format::Header), bytes.size() - sizeof(format::Header));
  Asset* a = nullptr;
  const Status s = load_asset(bytes.data(), bytes.size(), &a);
  if (a) destroy_asset(a);
  return s;
}

// The paper's two systems (K_F frames, then positions) with the asset's edge
// weights: w_ij on every frame equation and on both position equations of an edge.
std::vector<Eigen::Vector3d> weighted_reference(const Baked& b, const HandleTransform& t, bool normalize,
                                                bool single,
                                                offline::ArapWeights kind = offline::ArapWeights::cotangent) {
  const offline::Encoding enc = offline::encode(b.mesh, b.topology);
  const offline::Topology& topo = enc.topology;  // the solver's edge and ring numbering
  std::vector<double> w = offline::arap_edge_weights(b.mesh, topo, kind);
  if (single)
    for (double& v : w) v = double(float(v));
  offline::ReferenceWeights rw;
  rw.edge = w;
  for (uint32_t e = 0; e < topo.ring.size(); ++e) rw.entry.push_back(w[topo.ring_edge[e]]);
  offline::ReferenceProblem p;
  const size_t n = b.mesh.positions.size();
  p.is_free.assign(n, 0);
  p.frames = enc.frames;
  p.positions = b.mesh.positions;
  const offline::RoiRoles roles = offline::classify_roi(b.rois[0], b.mesh, b.topology);
  Eigen::Matrix3d a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a(r, c) = t.linear[3 * r + c];
  for (size_t v = 0; v < n; ++v) {
    if (roles.role[v] == offline::RoiRoles::free) p.is_free[v] = 1, p.positions[v].setZero();
    if (roles.role[v] != offline::RoiRoles::handle) continue;
    const Eigen::Vector3d pivot = roles.pivots[size_t(roles.handle_of[v])];
    p.frames[v] = a * enc.frames[v];
    p.positions[v] = a * (b.mesh.positions[v] - pivot) + pivot +
                     Eigen::Vector3d(t.translation[0], t.translation[1], t.translation[2]);
  }
  offline::ReferenceSolver solver(enc.topology, p.is_free, rw);
  solver.set_transitions(enc.transitions);
  solver.solve(enc.coords, p.frames, p.positions, normalize);
  return p.positions;
}

std::vector<Eigen::Vector3d> refined(const Asset* a, const HandleTransform& h, uint32_t k) {
  return pose_refined(a, {h}, k);
}

offline::ArapHandleInput input_of(const HandleTransform& h) {
  offline::ArapHandleInput in;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in.linear(r, c) = h.linear[3 * r + c];
  in.translation = Eigen::Vector3d(h.translation[0], h.translation[1], h.translation[2]);
  return in;
}

}  // namespace

TEST_CASE(
    "cotangent weights: a uniform bake has no EWGT section and keeps its bytes; a cotangent bake stores w "
    "per adjacency entry") {
  const offline::Mesh bar = jittered_bar();
  const Baked uniform = bake_weighted(bar, {bar_bend(bar)}, offline::LaplacianWeights::uniform);
  const Baked plain = bake_and_load(bar, {bar_bend(bar)});  // BakeOptions' default
  CHECK(uniform.bytes == plain.bytes);
  std::vector<uint8_t> ub = uniform.bytes;
  CHECK(find_entry(ub, format::kEdgeWeights) == nullptr);
  CHECK(!asset_has_edge_weights(uniform.asset.get()));
  CHECK(lrc_asset_has_edge_weights(reinterpret_cast<const lrc_asset*>(uniform.asset.get())) == 0);
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const Baked cot = bake_weighted(bar, {bar_bend(bar)}, offline::LaplacianWeights::cotangent, precision);
    std::vector<uint8_t> cb = cot.bytes;
    const format::SectionEntry* e = find_entry(cb, format::kEdgeWeights);
    REQUIRE(e != nullptr);
    CHECK(asset_has_edge_weights(cot.asset.get()));
    CHECK(lrc_asset_has_edge_weights(reinterpret_cast<const lrc_asset*>(cot.asset.get())) == 1);
    CHECK(lrc_asset_has_edge_weights(nullptr) == 0);
    const size_t scalar = precision == offline::Precision::single ? 4 : 8;
    // One weight per adjacency entry, and the weights really differ from 1.
    const std::vector<double> w =
        offline::arap_edge_weights(bar, cot.topology, offline::ArapWeights::cotangent);
    double lo = 1e300, hi = 0;
    for (double v : w) lo = std::min(lo, v), hi = std::max(hi, v);
    MESSAGE("cotangent weights on the jittered bar: " << lo << " .. " << hi << ", EWGT " << e->size
                                                      << " bytes");
    const offline::RoiRoles roles = offline::classify_roi(cot.rois[0], bar, cot.topology);
    size_t entries = 0;  // ADJI: every neighbour of every free vertex
    for (uint32_t v = 0; v < bar.positions.size(); ++v)
      entries += roles.role[v] == offline::RoiRoles::free ? cot.topology.degree(v) : 0;
    CHECK(e->size == scalar * entries);
    CHECK(hi > 1.5 * lo);
    // CFAN beside it: 6 scalars per constrained vertex; absent from uniform bakes.
    const format::SectionEntry* f = find_entry(cb, format::kConstrainedFans);
    REQUIRE(f != nullptr);
    CHECK(f->size == 6 * scalar * (roles.fixed_count + roles.handle_vertex_count));
  }
  CHECK(find_entry(ub, format::kConstrainedFans) == nullptr);
}

TEST_CASE(
    "cotangent weights: the runtime matches the paper's two-system reference solver with the same weights") {
  const offline::Mesh bar = jittered_bar();
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const bool single = precision == offline::Precision::single;
    const Baked b = bake_weighted(bar, {bar_bend(bar)}, offline::LaplacianWeights::cotangent, precision);
    const Baked u = bake_weighted(bar, {bar_bend(bar)}, offline::LaplacianWeights::uniform, precision);
    const float axis[3] = {1, 0.2f, 0}, shift[3] = {0.05f, 0.02f, 0};
    const HandleTransform h = transform_axis_angle(axis, float(60 * M_PI / 180), 1.0f, shift);
    const float shear[9] = {1.0f, 0.3f, 0.0f, 0.0f, 1.1f, 0.0f, 0.1f, 0.0f, 0.9f};
    const HandleTransform s = transform_matrix(shear, shift);
    for (const auto& [t, normalize] : {std::pair{h, true}, std::pair{s, false}}) {
      const auto runtime = pose(b.asset.get(), {t});
      const auto reference = weighted_reference(b, t, normalize, single);
      const double err = max_distance(runtime, reference);
      const double differs = max_distance(runtime, pose(u.asset.get(), {t}));
      MESSAGE(std::string(single ? "float" : "double")
              << (normalize ? ", rigid" : ", shear") << ": max |runtime - weighted reference| = " << err
              << ", cotangent vs uniform bake " << differs);
      // The same reference with unit weights is the uniform bake's (the paper's) result.
      CHECK(max_distance(pose(u.asset.get(), {t}),
                         weighted_reference(u, t, normalize, single, offline::ArapWeights::uniform)) <=
            (single ? 1e-5 : 1e-6));
      CHECK(err <= (single ? 1e-5 : 1e-6));
      CHECK(differs > 100 * err);  // the weights matter: the check is not vacuous
    }
  }
}

TEST_CASE(
    "cotangent weights: refinement lowers the cotangent ARAP energy (constrained rotations fitted) and "
    "approaches that oracle's fixed point") {
  const offline::Mesh bar = jittered_bar();
  offline::RoiSpec roi = bar_bend(bar);
  roi.handles[0].pivot = Eigen::Vector3d(0, 0, 0.3);
  const Baked b =
      bake_weighted(bar, {roi}, offline::LaplacianWeights::cotangent, offline::Precision::double_precision);
  // Cotangent bakes carry CFAN, so the runtime fits the constrained vertices'
  // rotations as CGAL does: the oracle with ConstrainedRotations::fitted.
  const offline::ArapReference oracle(bar, b.topology, roi, offline::ArapWeights::cotangent,
                                      offline::ConstrainedRotations::fitted);
  const float axis[3] = {1, 0, 0};
  const HandleTransform h = transform_axis_angle(axis, float(90 * M_PI / 180));
  const std::vector<offline::ArapHandleInput> in = {input_of(h)};
  offline::ArapOptions options;
  options.max_iterations = 3000;
  options.tolerance = 1e-14;
  const std::vector<Eigen::Vector3d> start = refined(b.asset.get(), h, 0);
  const offline::ArapSolution fixed_point = oracle.solve(in, options, &start);
  const double e0 = oracle.energy(start, in);
  double previous = 1e300;
  for (uint32_t k : {0u, 1u, 2u, 5u, 20u, 100u, 400u}) {
    const auto x = refined(b.asset.get(), h, k);
    const double e = oracle.energy(x, in);
    MESSAGE("k = " << k << ": cotangent energy " << e << " (fixed point " << fixed_point.energy.back()
                   << "), distance " << max_distance(x, fixed_point.positions));
    CHECK(e <= previous + 1e-6 * e0);
    previous = e;
  }
  CHECK(previous < 0.9 * e0);
  CHECK(max_distance(refined(b.asset.get(), h, 400), fixed_point.positions) <
        0.25 * max_distance(start, fixed_point.positions));
  // Not the held oracle's fixed point: the fitted constrained rotations change the result.
  const offline::ArapReference held(bar, b.topology, roi, offline::ArapWeights::cotangent);
  const offline::ArapSolution held_point = held.solve(in, options, &start);
  CHECK(max_distance(refined(b.asset.get(), h, 400), fixed_point.positions) <
        0.25 * max_distance(held_point.positions, fixed_point.positions));
}

TEST_CASE("cotangent weights: corrupt EWGT and CFAN sections are rejected (corrupt: edge weights)") {
  const offline::Mesh bar = jittered_bar();
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const bool dbl = precision == offline::Precision::double_precision;
    const Baked b = bake_weighted(bar, {bar_bend(bar)}, offline::LaplacianWeights::cotangent, precision);
    CHECK(load_resealed(b.bytes) == Status::ok);
    auto set = [&](std::vector<uint8_t>& bytes, size_t i, double v) {
      format::SectionEntry* e = find_entry(bytes, format::kEdgeWeights);
      if (dbl)
        reinterpret_cast<double*>(bytes.data() + e->offset)[i] = v;
      else
        reinterpret_cast<float*>(bytes.data() + e->offset)[i] = float(v);
    };
    auto get = [&](std::vector<uint8_t>& bytes, size_t i) {
      format::SectionEntry* e = find_entry(bytes, format::kEdgeWeights);
      return dbl ? reinterpret_cast<double*>(bytes.data() + e->offset)[i]
                 : double(reinterpret_cast<float*>(bytes.data() + e->offset)[i]);
    };
    auto set_fan = [&](std::vector<uint8_t>& bytes, size_t i, double v) {
      format::SectionEntry* e = find_entry(bytes, format::kConstrainedFans);
      if (dbl)
        reinterpret_cast<double*>(bytes.data() + e->offset)[i] = v;
      else
        reinterpret_cast<float*>(bytes.data() + e->offset)[i] = float(v);
    };
    struct Case {
      const char* what;
      std::function<void(std::vector<uint8_t>&)> edit;
      Status expect;
    };
    const std::vector<Case> cases = {
        {"a NaN weight", [&](std::vector<uint8_t>& m) { set(m, 3, std::nan("")); }, Status::bad_factor},
        {"a zero weight", [&](std::vector<uint8_t>& m) { set(m, 3, 0.0); }, Status::bad_factor},
        {"a negative weight", [&](std::vector<uint8_t>& m) { set(m, 3, -get(m, 3)); }, Status::bad_factor},
        {"a weight above kMaxEdgeWeight",
         [&](std::vector<uint8_t>& m) { set(m, 3, 2 * format::kMaxEdgeWeight); }, Status::bad_factor},
        {"a spread above kMaxEdgeWeightSpread", [&](std::vector<uint8_t>& m) { set(m, 3, get(m, 3) * 1e-8); },
         Status::bad_factor},
        {"one weight changed (the factor no longer matches: the probes)",
         [&](std::vector<uint8_t>& m) { set(m, 3, get(m, 3) * 1.5); }, Status::bad_factor},
        {"every weight scaled by 1e-3 (the factor of another Laplacian: the pivot bound)",
         [&](std::vector<uint8_t>& m) {
           const format::SectionEntry* e = find_entry(m, format::kEdgeWeights);
           for (size_t i = 0; i < e->size / (dbl ? 8 : 4); ++i) set(m, i, get(m, i) * 1e-3);
         },
         Status::bad_factor},
        {"a NaN constrained fan", [&](std::vector<uint8_t>& m) { set_fan(m, 7, std::nan("")); },
         Status::bad_roi},
        {"a constrained fan with a negative diagonal", [&](std::vector<uint8_t>& m) { set_fan(m, 6, -1.0); },
         Status::bad_roi},
        {"a constrained fan entry above 1e30",
         [&](std::vector<uint8_t>& m) { set_fan(m, 1, dbl ? 1e31 : 3e38); }, Status::bad_roi},
        {"CFAN one element short",
         [&](std::vector<uint8_t>& m) { find_entry(m, format::kConstrainedFans)->size -= dbl ? 8 : 4; },
         Status::bad_section_table},
        {"CFAN absent (a cotangent bake from before CFAN: constrained rotations held)",
         [&](std::vector<uint8_t>& m) { drop_entry(m, format::kConstrainedFans); }, Status::ok},
        {"CFAN without EWGT", [&](std::vector<uint8_t>& m) { drop_entry(m, format::kEdgeWeights); },
         Status::bad_section_table},
        {"EWGT one element short",
         [&](std::vector<uint8_t>& m) { find_entry(m, format::kEdgeWeights)->size -= dbl ? 8 : 4; },
         Status::bad_section_table},
        {"EWGT empty", [&](std::vector<uint8_t>& m) { find_entry(m, format::kEdgeWeights)->size = 0; },
         Status::bad_section_table},
    };
    for (const Case& c : cases) {
      std::vector<uint8_t> m = b.bytes;
      c.edit(m);
      const Status s = load_resealed(m);
      CHECK_MESSAGE(s == c.expect, (dbl ? "double: " : "float: ") << c.what << ": " << status_message(s));
    }
  }
}

TEST_CASE(
    "cotangent weights: a mesh of slivers (a bent grid squashed to 1e-7 of its width) bakes within the "
    "loader's "
    "weight bound and poses as its weights say") {
  // Every cell is a sliver: its short edges are opposite angles of ~1e-7 rad, cotangent
  // weights up to 1.2e7 and a mean positive weight of 5e6, so the clamp's cap 1e3 x the
  // mean lies above the loader's kMaxEdgeWeight (1e6) and weights beyond it would be
  // refused: arap_edge_weights() divides by the mean there (as on assimp's regr01, whose
  // slivers give a mean of 3.5e4 and weights up to 1.5e7).
  offline::Mesh grid = offline::make_grid(12, 12);
  for (Eigen::Vector3d& p : grid.positions) p.y() *= 1e-7, p.z() = 0.2 * std::sin(M_PI * p.x());
  const offline::RoiSpec roi = roi_where(
      grid, "strip", [](const Eigen::Vector3d& x) { return x.x() > 0.2; },
      [](const Eigen::Vector3d& x) { return x.x() > 0.9; });
  const offline::Topology topo = offline::build_topology(grid);
  const std::vector<double> w = offline::arap_edge_weights(grid, topo, offline::ArapWeights::cotangent);
  double lo = 1e300, hi = 0;
  for (double v : w) lo = std::min(lo, v), hi = std::max(hi, v);
  MESSAGE("sliver grid: cotangent weights " << lo << " .. " << hi);
  CHECK(hi <= format::kMaxEdgeWeight);
  CHECK(hi >= 1e3 * lo);  // the slivers still weigh far more than the rest: no flattening
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const bool single = precision == offline::Precision::single;
    const Baked b = bake_weighted(grid, {roi}, offline::LaplacianWeights::cotangent, precision);
    CHECK(max_distance(pose(b.asset.get(), {transform_identity()}), grid.positions) <= 1e-6);
    const float axis[3] = {0, 1, 0}, shift[3] = {0, 0, 0.05f};
    const HandleTransform t = transform_axis_angle(axis, float(30 * M_PI / 180), 1.0f, shift);
    const double err = max_distance(pose(b.asset.get(), {t}), weighted_reference(b, t, true, single));
    MESSAGE(std::string(single ? "float" : "double") << ": max |runtime - weighted reference| = " << err);
    CHECK(err <= (single ? 1e-5 : 1e-6));
  }
}

TEST_CASE(
    "cotangent weights: the CesiumMan arm at the recommended k: mean at most CGAL ARAP x10's, max within "
    "x1.25, far below uniform; CGAL's own fixed point as k grows") {
  const std::string path = shared_mesh("cesium-man.glb");
  if (path.empty()) return;
  bench::CesiumArm arm;
  REQUIRE(bench::cesium_arm(path, arm));
  const Baked b = bake_weighted(arm.mesh, {arm.roi}, offline::LaplacianWeights::cotangent);
  const Baked u = bake_weighted(arm.mesh, {arm.roi}, offline::LaplacianWeights::uniform);
  const offline::RoiRoles roles = offline::classify_roi(arm.roi, arm.mesh, b.topology);
  // CGAL 5.5 Surface_mesh_deformation (ORIGINAL_ARAP, cotangent, 10 iterations) on the
  // same ROI and constraints: measured by lrc-bench-arap (docs/benchmarks.md), mean /
  // max relative edge-length change. CGAL fits the control vertices' rotations too;
  // so does the runtime on a cotangent bake (CFAN), and its fixed point is CGAL's
  // (the fitted oracle converges to 0.0498 / 0.279 and 0.0973 / 0.517). With the
  // control rotations held at identity (no CFAN) the fixed point is 0.052 / 0.27 and
  // 0.104 / 0.48: the mean bounds below fail without the fitted rotations. At k = 3 the over-relaxed
  // iteration (arap_refine.hpp) gives 0.0491 / 0.289 and 0.0967 / 0.527 (the plain
  // one 0.0540 / 0.255 and 0.1081 / 0.462: it needs k ~ 10); its max is above CGAL's
  // own by 4% / 2%, within the target's 1.25x. CGAL's figures to 4 digits, same run.
  const struct {
    double degrees, cgal_mean, cgal_max;
  } targets[] = {{30, 0.0496, 0.279}, {60, 0.0974, 0.516}};
  for (const auto& t : targets) {
    HandleTransform h;
    const Eigen::Matrix3d r = bench::axis_angle(arm.axis, t.degrees);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) h.linear[3 * i + j] = float(r(i, j));
    const auto d = offline::edge_distortion(b.topology, roles, arm.mesh.positions,
                                            refined(b.asset.get(), h, kRecommendedIterations));
    const auto du = offline::edge_distortion(u.topology, roles, arm.mesh.positions,
                                             refined(u.asset.get(), h, kRecommendedIterations));
    const auto d20 =
        offline::edge_distortion(b.topology, roles, arm.mesh.positions, refined(b.asset.get(), h, 20));
    MESSAGE(t.degrees << " deg: k = " << kRecommendedIterations << ": cotangent " << d.mean << " / " << d.max
                      << ", uniform " << du.mean << " / " << du.max << "; k = 20: " << d20.mean << " / "
                      << d20.max << " (CGAL ARAP x10 " << t.cgal_mean << " / " << t.cgal_max << ")");
    CHECK(d.mean <= t.cgal_mean);  // the targets: mean at most CGAL's, max within 1.25x
    CHECK(d.max <= 1.25 * t.cgal_max);
    CHECK(d.mean <= 0.7 * du.mean);
    CHECK(d.max <= 0.5 * du.max);
    CHECK(d20.mean <= t.cgal_mean + 0.0015);  // the fixed point: 0.0498 (above CGAL's 10 iterations), 0.0973
    CHECK(d20.max <= 1.25 * t.cgal_max);
  }
}

TEST_CASE(
    "cotangent weights: lrc-bake writes EWGT by default (--weights cotangent), not with --weights uniform, "
    "others are refused") {
  const std::string bake = LRC_BINARY_DIR "/offline/lrc-bake";
  const std::string cactus = shared_mesh("cactus.off"), sel = shared_mesh("cactus.sel");
  if (cactus.empty() || sel.empty()) {
    MESSAGE("skipped: cactus.off / cactus.sel are absent from the shared meshes");
    return;
  }
  TempDir dir;
  const std::string in = quote(cactus) + " --sel " + quote(sel) + " --quiet -o ";
  REQUIRE(run_tool(bake, dir, in + quote(dir / "default.lrc")).code == 0);
  const ToolRun loud =
      run_tool(bake, dir, quote(cactus) + " --sel " + quote(sel) + " -o " + quote(dir / "loud.lrc"));
  REQUIRE(loud.code == 0);
  CHECK_MESSAGE(loud.out.find(", cotangent weights, ") != std::string::npos, loud.out);
  REQUIRE(run_tool(bake, dir, in + quote(dir / "uniform.lrc") + " --weights uniform").code == 0);
  REQUIRE(run_tool(bake, dir, in + quote(dir / "cot.lrc") + " --weights cotangent").code == 0);
  const std::string d = read_file(dir / "default.lrc"), u = read_file(dir / "uniform.lrc"),
                    c = read_file(dir / "cot.lrc");
  CHECK(d == c);
  CHECK(d != u);
  std::vector<uint8_t> ub(u.begin(), u.end()), cb(c.begin(), c.end());
  CHECK(find_entry(ub, format::kEdgeWeights) == nullptr);
  CHECK(find_entry(cb, format::kEdgeWeights) != nullptr);
  Asset* a = nullptr;
  REQUIRE(load_asset(cb.data(), cb.size(), &a) == Status::ok);
  CHECK(asset_has_edge_weights(a));
  destroy_asset(a);
  const ToolRun bad = run_tool(bake, dir, in + quote(dir / "bad.lrc") + " --weights harmonic");
  CHECK(bad.code == 2);
  CHECK(bad.err.find("--weights must be uniform or cotangent") != std::string::npos);
  CHECK(!file_exists(dir / "bad.lrc"));
}

TEST_CASE(
    "cotangent weights: with CFAN, the split job and the batch job write the single job's bytes; iterations "
    "0 ignores CFAN") {
  const offline::Mesh bar = jittered_bar();
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    // Two ROIs (the bar's two ends), so the split job's per-ROI slices matter.
    offline::RoiSpec top = roi_where(
        bar, "top", [](const Eigen::Vector3d& x) { return x.z() > 0.6; },
        [](const Eigen::Vector3d& x) { return x.z() > 0.95; });
    offline::RoiSpec bottom = roi_where(
        bar, "bottom", [](const Eigen::Vector3d& x) { return x.z() < 0.4; },
        [](const Eigen::Vector3d& x) { return x.z() < 0.05; });
    const Baked b = bake_weighted(bar, {top, bottom}, offline::LaplacianWeights::cotangent, precision);
    std::vector<uint8_t> bytes = b.bytes;
    REQUIRE(find_entry(bytes, format::kConstrainedFans) != nullptr);
    const float axis[3] = {1, 0, 0};
    const float shift[3] = {0.02f, 0, 0};
    PoseBuffers single(b.asset.get()), split(b.asset.get()), batched(b.asset.get());
    const HandleTransform h0 = transform_axis_angle(axis, float(70 * M_PI / 180)),
                          h1 = transform_axis_angle(axis, -0.5f, 1.0f, shift);
    single.handles = split.handles = batched.handles = {h0, h1};
    PoseJob js = single.job(), jp = split.job(), jb = batched.job();
    js.iterations = jp.iterations = jb.iterations = 5;
    REQUIRE(js.run() == Status::ok);
    REQUIRE(jp.begin() == Status::ok);
    for (uint32_t r = asset_roi_count(b.asset.get()); r-- > 0;)
      REQUIRE(jp.solve_roi(r) == Status::ok);  // reverse order
    REQUIRE(jp.finish() == Status::ok);
    REQUIRE(jb.begin() == Status::ok);
    for (uint32_t r = 0; r < asset_roi_count(b.asset.get()); ++r)
      REQUIRE(PoseJob::solve_roi_batch(&jb, 1, r) == Status::ok);
    REQUIRE(jb.finish() == Status::ok);
    CHECK(std::memcmp(single.positions.data(), split.positions.data(),
                      single.positions.size() * sizeof(float)) == 0);
    CHECK(std::memcmp(single.positions.data(), batched.positions.data(),
                      single.positions.size() * sizeof(float)) == 0);
    // k = 0 is the one-shot solve whether or not the asset has CFAN.
    std::vector<uint8_t> without = b.bytes;
    drop_entry(without, format::kConstrainedFans);
    auto* hd = reinterpret_cast<format::Header*>(without.data());
    hd->checksum =
        format::crc32(without.data() + sizeof(format::Header), without.size() - sizeof(format::Header));
    Asset* plain = nullptr;
    REQUIRE(load_asset(without.data(), without.size(), &plain) == Status::ok);
    PoseBuffers a(b.asset.get()), c(plain);
    a.handles = c.handles = {h0, h1};
    REQUIRE(a.job().run() == Status::ok);
    REQUIRE(c.job().run() == Status::ok);
    CHECK(std::memcmp(a.positions.data(), c.positions.data(), a.positions.size() * sizeof(float)) == 0);
    // With k > 0 the fitted constrained rotations change the result.
    PoseJob ja = a.job(), jc = c.job();
    ja.iterations = jc.iterations = 5;
    REQUIRE(ja.run() == Status::ok);
    REQUIRE(jc.run() == Status::ok);
    CHECK(std::memcmp(a.positions.data(), c.positions.data(), a.positions.size() * sizeof(float)) != 0);
    destroy_asset(plain);
  }
}

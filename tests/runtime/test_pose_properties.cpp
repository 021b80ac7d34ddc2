// lrc-math.md §6 checks 3-6 through the runtime, multiple handles and ROIs, the
// survey's cactus benchmark, and the rotation-aware blend at 170 and 315 degrees.
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/pose_harness.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace lrc;
using namespace lrc::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

bool above_04(const Eigen::Vector3d& x) { return x.z() > 0.4; }
bool above_19(const Eigen::Vector3d& x) { return x.z() > 1.9; }

Baked bar_asset(int segments = 16, int rings = 200) {
  const offline::Mesh bar = offline::make_bar(segments, rings, 0.1, 2.0);
  return bake_and_load(bar, {roi_where(bar, "bend", above_04, above_19)});
}

HandleTransform rotation(const Eigen::Vector3d& axis, double radians,
                         const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  const float a[3] = {float(axis.x()), float(axis.y()), float(axis.z())};
  const float tt[3] = {float(t.x()), float(t.y()), float(t.z())};
  return transform_axis_angle(a, float(radians), 1.0f, tt);
}

HandleTransform affine(const Eigen::Matrix3d& a, const Eigen::Vector3d& t) {
  float m[9], tt[3] = {float(t.x()), float(t.y()), float(t.z())};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[3 * r + c] = float(a(r, c));
  return transform_matrix(m, tt);
}

// Max and mean relative edge-length change over edges with an endpoint in `touch`.
struct EdgeChange {
  double max = 0, mean = 0;
};
EdgeChange edge_change(const offline::Topology& topo, const std::vector<Eigen::Vector3d>& rest,
                       const std::vector<Eigen::Vector3d>& posed, const std::vector<uint8_t>& touch) {
  EdgeChange c;
  size_t count = 0;
  for (const auto& e : topo.edges) {
    if (!touch[e[0]] && !touch[e[1]]) continue;
    const double l0 = (rest[e[0]] - rest[e[1]]).norm(), l1 = (posed[e[0]] - posed[e[1]]).norm();
    const double d = std::fabs(l1 - l0) / l0;
    c.max = std::max(c.max, d);
    c.mean += d;
    ++count;
  }
  c.mean /= double(count);
  return c;
}

std::vector<uint8_t> region_mask(const Baked& b, size_t roi = 0) {
  std::vector<uint8_t> m(b.mesh.positions.size(), 0);
  for (uint32_t v : b.rois[roi].region) m[v] = 1;
  return m;
}

}  // namespace

TEST_CASE("pose: the identity edit leaves every vertex exactly at rest (§6 check 3)") {
  const Baked b = bar_asset();
  for (Blend blend : {Blend::linear, Blend::rotation}) {
    const auto x = pose(b.asset.get(), {transform_identity()}, blend);
    double err = 0;
    for (size_t i = 0; i < x.size(); ++i)
      err = std::max(err, (x[i] - b.mesh.positions[i].cast<float>().cast<double>()).norm());
    CHECK(err == 0.0);
  }
}

TEST_CASE("pose: rotating the mesh and all constraints rotates the result (§6 check 4)") {
  const offline::Mesh bar = offline::make_bar(16, 120, 0.1, 2.0);
  const Eigen::Matrix3d q = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  offline::Mesh turned = bar;
  for (auto& p : turned.positions) p = q * p;
  const offline::RoiSpec roi = roi_where(bar, "bend", above_04, above_19);
  const Baked a = bake_and_load(bar, {roi}), b = bake_and_load(turned, {roi});
  const double diag = offline::bounding_box_diagonal(bar.positions);
  const Eigen::Vector3d axis(1, 0.3, 0), t(0.1, -0.2, 0.05);
  for (Blend blend : {Blend::linear, Blend::rotation}) {
    const auto xa = pose(a.asset.get(), {rotation(axis, 1.2, t)}, blend);
    const auto xb = pose(b.asset.get(), {rotation(q * axis, 1.2, q * t)}, blend);
    double err = 0;
    for (size_t i = 0; i < xa.size(); ++i) err = std::max(err, (q * xa[i] - xb[i]).norm());
    MESSAGE("equivariance (" << std::string(blend == Blend::linear ? "linear" : "rotation")
                             << "): max |Q x - x'| = " << err / diag << " x bbox diagonal");
    CHECK(err <= 1e-5 * diag);
  }
}

TEST_CASE("pose: without normalization the result is linear in the handle parameters (§6 check 5)") {
  const Baked b = bar_asset();
  const double diag = offline::bounding_box_diagonal(b.mesh.positions);
  Eigen::Matrix3d d1, d2;
  d1 << 0.1, -0.3, 0.05, 0.2, 0.0, 0.1, -0.1, 0.05, 0.15;
  d2 << -0.05, 0.1, 0.2, 0.0, 0.2, -0.1, 0.3, 0.0, -0.1;
  const Eigen::Vector3d t1(0.1, 0.0, -0.05), t2(-0.02, 0.15, 0.0);
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  const auto r1 = pose(b.asset.get(), {affine(id + d1, t1)}, Blend::linear, Normalize::never);
  const auto r2 = pose(b.asset.get(), {affine(id + d2, t2)}, Blend::linear, Normalize::never);
  const auto r12 = pose(b.asset.get(), {affine(id + d1 + d2, t1 + t2)}, Blend::linear, Normalize::never);
  double err = 0, size = 0;
  for (size_t i = 0; i < r1.size(); ++i) {
    const Eigen::Vector3d& x0 = b.mesh.positions[i];
    err = std::max(err, ((r12[i] - x0) - (r1[i] - x0) - (r2[i] - x0)).norm());
    size = std::max(size, (r12[i] - x0).norm());
  }
  MESSAGE("superposition: max defect " << err / diag << " x bbox diagonal (max displacement " << size / diag
                                       << ")");
  CHECK(size > 0.05 * diag);
  CHECK(err <= 1e-5 * diag);
}

TEST_CASE("pose: vertices outside the ROI and on its fixed boundary never move (§6 check 6)") {
  const Baked b = bar_asset();
  const offline::RoiRoles roles = offline::classify_roi(b.rois[0], b.mesh, b.topology);
  for (Blend blend : {Blend::linear, Blend::rotation}) {
    const auto x = pose(b.asset.get(), {rotation({1, 0, 0}, 2.0, {0, 0.3, -0.2})}, blend);
    size_t moved = 0, checked = 0;
    for (size_t i = 0; i < x.size(); ++i)
      if (roles.role[i] == offline::RoiRoles::outside || roles.role[i] == offline::RoiRoles::fixed) {
        ++checked;
        moved += x[i] != b.mesh.positions[i].cast<float>().cast<double>();
      }
    CHECK(checked > 100);
    CHECK(moved == 0);
  }
}

TEST_CASE("pose: several handles in one ROI and several ROIs match the reference") {
  const offline::Mesh bar = offline::make_bar(16, 200, 0.1, 2.0);
  offline::RoiSpec top = roi_where(
      bar, "top", [](const Eigen::Vector3d& x) { return x.z() > 1.2; },
      [](const Eigen::Vector3d& x) { return x.z() > 1.9; });
  offline::HandleSpec side;  // a second handle in the middle of the top ROI, on one side
  side.name = "side";
  for (uint32_t v : top.region)
    if (std::fabs(bar.positions[v].z() - 1.6) < 0.03 && bar.positions[v].x() > 0.05)
      side.vertices.push_back(v);
  top.handles.push_back(side);
  offline::RoiSpec bottom = roi_where(
      bar, "bottom", [](const Eigen::Vector3d& x) { return x.z() < 0.8; },
      [](const Eigen::Vector3d& x) { return x.z() < 0.1; });
  const Baked b = bake_and_load(bar, {top, bottom});
  REQUIRE(asset_roi_count(b.asset.get()) == 2);
  REQUIRE(asset_handle_count(b.asset.get()) == 3);
  CHECK(find_handle(b.asset.get(), "top/side") == 1);
  CHECK(find_handle(b.asset.get(), "bottom/tip") == 2);
  CHECK(find_handle(b.asset.get(), "bottom/side") == -1);
  const offline::Encoding enc = offline::encode(b.mesh, b.topology);
  const double diag = offline::bounding_box_diagonal(bar.positions);
  const std::vector<HandleTransform> t = {rotation({1, 0, 0}, 0.7, {0, -0.2, 0}),
                                          rotation({0, 0, 1}, 0.3, {0.05, 0, 0}),
                                          rotation({0, 1, 0}, -0.5, {0.1, 0, 0.05})};
  const auto runtime = pose(b.asset.get(), t, Blend::linear);
  const auto reference = reference_pose(b, enc, t, true);
  const double err = max_distance(runtime, reference) / diag;
  MESSAGE("2 ROIs, 3 handles: max |runtime - reference| = " << err << " x bbox diagonal");
  CHECK(err <= 1e-5);
  CHECK(max_distance(runtime, b.mesh.positions) > 0.05 * diag);
}

TEST_CASE("pose: normals are the area-weighted normals of the posed mesh, also outside the ROI") {
  // The ROI covers the middle of the bar only, so most faces keep their baked normals.
  const offline::Mesh bar = offline::make_bar(16, 120, 0.1, 2.0);
  const Baked b =
      bake_and_load(bar, {roi_where(
                             bar, "mid", [](const Eigen::Vector3d& x) { return x.z() > 0.6 && x.z() < 1.4; },
                             [](const Eigen::Vector3d& x) { return x.z() > 1.3; })});
  std::vector<Eigen::Vector3d> normals;
  const auto x = pose(b.asset.get(), {rotation({1, 0, 0}, 0.9, {0, 0.2, 0})}, Blend::linear,
                      Normalize::automatic, &normals);
  const auto expected = offline::area_weighted_normals(x, bar.faces);
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) worst = std::max(worst, (normals[i] - expected[i]).norm());
  MESSAGE("max |runtime normal - area-weighted normal of the posed mesh| = " << worst);
  CHECK(worst < 1e-5);
  CHECK(max_distance(x, bar.positions) > 0.1);
}

TEST_CASE("pose: the survey cactus benchmark (cactus.sel / cactus.def) beats linear editing") {
  // Two independent truths for lrc's output: the paper's two-system reference
  // solver on the same edit (everywhere), and the survey's own deformation
  // (cactus-bent.off, Laplacian editing under the same .sel/.def), which must agree
  // with ours wherever the .sel fixes the answer (label 2, the handle, moved by the
  // .def; label 0, outside the region, at rest): that also proves the .def is read
  // the way the survey meant it. (Our fixed ring, the region's label-1 vertices next
  // to label 0, is free in the survey's solve, so it is not compared.)
  const std::string mesh_path = shared_mesh("cactus.off"), sel = shared_mesh("cactus.sel"),
                    def = shared_mesh("cactus.def"), bent = shared_mesh("cactus-bent.off");
  if (mesh_path.empty() || sel.empty() || def.empty() || bent.empty()) return;
  const offline::Mesh cactus = offline::import_mesh_file(mesh_path).mesh;
  const Baked b = bake_and_load(cactus, {offline::read_sel_file(sel, cactus)});
  // The .def matrix M maps handle vertices x -> M x (pivot 0, column vectors).
  std::ifstream in(def);
  std::string line, text;
  while (std::getline(in, line))
    if (line.empty() || line[0] != '#') text += line + " ";
  std::istringstream numbers(text);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) numbers >> m(r, c);
  HandleInfo info;
  asset_handle_info(b.asset.get(), 0, &info);
  CHECK(info.pivot[0] == 0.0f);
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  const HandleTransform edit = affine(a, m.topRightCorner<3, 1>());
  // The .def's A is a rotation to 1e-3, so Normalize::automatic would polar-normalize
  // too (lrc.hpp); say so explicitly, as the reference solver is told.
  const auto x = pose(b.asset.get(), {edit}, Blend::linear, Normalize::always);
  const double diag = offline::bounding_box_diagonal(cactus.positions);
  const offline::RoiRoles roles = offline::classify_roi(b.rois[0], cactus, b.topology);
  const std::vector<Eigen::Vector3d> survey_x = offline::import_mesh_file(bent).mesh.positions;
  REQUIRE(survey_x.size() == x.size());
  double handle_err = 0, fixed_moved = 0, constrained_vs_survey = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d target = a * cactus.positions[i] + m.topRightCorner<3, 1>();
    if (roles.role[i] == offline::RoiRoles::handle) handle_err = std::max(handle_err, (x[i] - target).norm());
    if (roles.role[i] == offline::RoiRoles::fixed || roles.role[i] == offline::RoiRoles::outside)
      fixed_moved = std::max(fixed_moved, (x[i] - cactus.positions[i]).norm());
    if (roles.role[i] == offline::RoiRoles::handle || roles.role[i] == offline::RoiRoles::outside)
      constrained_vs_survey = std::max(constrained_vs_survey, (x[i] - survey_x[i]).norm());
  }
  const offline::Encoding enc = offline::encode(b.mesh, b.topology);
  const double vs_reference = max_distance(x, reference_pose(b, enc, {edit}, true)) / diag;
  // Edges touching the .sel's region (label 1: our free and fixed vertices).
  std::vector<uint8_t> touch(x.size(), 0);
  for (size_t i = 0; i < x.size(); ++i)
    touch[i] = roles.role[i] == offline::RoiRoles::free || roles.role[i] == offline::RoiRoles::fixed;
  const EdgeChange ours = edge_change(b.topology, cactus.positions, x, touch);
  const EdgeChange survey = edge_change(b.topology, cactus.positions, survey_x, touch);
  MESSAGE("cactus: handle error " << handle_err / diag << " x bbox, fixed moved " << fixed_moved
                                  << ", max |lrc - reference solver| " << vs_reference
                                  << " x bbox, constrained vertices vs the survey's "
                                  << constrained_vs_survey / diag
                                  << " x bbox, mean relative edge-length change " << ours.mean
                                  << " (survey's linear editing: " << survey.mean << ")");
  CHECK(handle_err <= 1e-5 * diag);
  CHECK(fixed_moved <= 1e-6 * diag);
  CHECK(vs_reference <= 1e-5);
  CHECK(constrained_vs_survey <= 1e-5 * diag);
  CHECK(ours.mean <= 0.5 * survey.mean);
}

TEST_CASE("pose: rotation blend bends a bar 170 degrees without the linear blend's kink") {
  const Baked b = bar_asset(24, 240);
  // A compatible bend (paper Fig. 8): the handle turns by theta about x and moves to
  // the end of the circular arc the ROI would follow.
  const double theta = 170.0 * kPi / 180.0, z0 = 0.4;
  HandleInfo info;
  asset_handle_info(b.asset.get(), 0, &info);
  const double length = info.pivot[2] - z0, radius = length / theta;
  const Eigen::Vector3d end(0, radius * (std::cos(theta) - 1), z0 + radius * std::sin(theta));
  const Eigen::Vector3d t = end - Eigen::Vector3d(info.pivot[0], info.pivot[1], info.pivot[2]);
  const HandleTransform h = rotation({1, 0, 0}, theta, t);
  const std::vector<uint8_t> touch = region_mask(b);
  const EdgeChange lin =
      edge_change(b.topology, b.mesh.positions, pose(b.asset.get(), {h}, Blend::linear), touch);
  const EdgeChange rot =
      edge_change(b.topology, b.mesh.positions, pose(b.asset.get(), {h}, Blend::rotation), touch);
  MESSAGE("170 degree bend: max relative edge-length change linear "
          << lin.max << ", rotation " << rot.max << " (means " << lin.mean << ", " << rot.mean << ")");
  CHECK(rot.max <= 0.5 * lin.max);
}

TEST_CASE("pose: rotation blend twists a bar by 315 degrees in one step, monotonically") {
  const Baked b = bar_asset(16, 200);
  const double theta = 315.0 * kPi / 180.0;
  const auto x = pose(b.asset.get(), {rotation({0, 0, 1}, theta)}, Blend::rotation);
  // Follow one generator line (segment 0 of every ring) from the fixed end up:
  // its unwrapped angle about the axis must grow monotonically to 315 degrees.
  const int segments = 16, rings = 200;
  double previous = 0, unwrapped = 0;
  bool monotonic = true;
  for (int r = 0; r < rings; ++r) {
    const Eigen::Vector3d p = x[size_t(r * segments)];
    const double angle = std::atan2(p.y(), p.x());
    double step = angle - previous;
    while (step > kPi) step -= 2 * kPi;
    while (step < -kPi) step += 2 * kPi;
    unwrapped += step;
    previous = angle;
    monotonic &= step >= -1e-4;
  }
  MESSAGE("315 degree twist: the handle end turned by " << unwrapped * 180 / kPi << " degrees");
  CHECK(monotonic);
  CHECK(unwrapped * 180 / kPi == doctest::Approx(315.0).epsilon(0.002));
}

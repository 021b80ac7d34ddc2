// As-rigid-as-possible refinement (PoseJob::iterations) and position-only handles,
// checked against the independent double-precision oracle (offline/arap_reference).
#include "arap_refine.hpp"
#include "lrc/lrc.h"
#include "lrc/offline/arap_reference.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/cli_run.hpp"
#include "support/counting_allocator.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"
#include "support/pose_refined.hpp"
#include "support/refine_cases.hpp"
#include "support/test_support.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

using namespace lrc;
using namespace lrc::test;

namespace {

// Poses with `k` refinement iterations; welded positions in vertex order.
std::vector<Eigen::Vector3d> refined(const Asset* a, const std::vector<HandleTransform>& handles, uint32_t k,
                                     Blend blend = Blend::linear) {
  return pose_refined(a, handles, k, blend);
}

HandleTransform rotation_about_x(double degrees) {
  const float axis[3] = {1, 0, 0};
  return transform_axis_angle(axis, float(degrees * M_PI / 180));
}

offline::ArapHandleInput oracle_input(const HandleTransform& h) {
  offline::ArapHandleInput in;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in.linear(r, c) = h.linear[3 * r + c];
  in.translation = Eigen::Vector3d(h.translation[0], h.translation[1], h.translation[2]);
  in.position_only = h.position_only;
  return in;
}

}  // namespace

TEST_CASE(
    "refine: iterations = 0 is today's one-shot result bit for bit, whatever ran before in the workspace") {
  const offline::Mesh bar = offline::make_bar(10, 40, 0.1, 1.0);
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const Baked b = bake_and_load(bar, {bar_roi(bar, 0.3)}, precision);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int trial = 0; trial < 6; ++trial) {
      const float axis[3] = {u(rng), u(rng), u(rng)};
      const float t[3] = {0.2f * u(rng), 0.2f * u(rng), 0.2f * u(rng)};
      const HandleTransform h = transform_axis_angle(axis, 2 * u(rng), trial % 2 ? 1.0f : 1.1f, t);
      for (Blend blend : {Blend::linear, Blend::rotation}) {
        PoseBuffers fresh(b.asset.get()), reused(b.asset.get());
        fresh.handles = reused.handles = {h};
        REQUIRE(fresh.job(blend).run() == Status::ok);
        PoseJob dirty = reused.job(blend);
        dirty.iterations = 4;
        REQUIRE(dirty.run() == Status::ok);
        REQUIRE(reused.job(blend).run() == Status::ok);  // iterations = 0 by default
        CHECK(std::memcmp(fresh.positions.data(), reused.positions.data(),
                          fresh.positions.size() * sizeof(float)) == 0);
        CHECK(std::memcmp(fresh.normals.data(), reused.normals.data(),
                          fresh.normals.size() * sizeof(float)) == 0);
        // The paper's reference still holds for k = 0 (same call as the reference tests).
        CHECK(max_distance(pose(b.asset.get(), {h}, blend), refined(b.asset.get(), {h}, 0, blend)) == 0.0);
      }
    }
  }
}

TEST_CASE(
    "refine: each iteration lowers the oracle's ARAP energy and the result approaches its fixed point") {
  struct Case {
    std::string name;
    offline::Mesh mesh;
    offline::RoiSpec roi;
    HandleTransform h;
  };
  std::vector<Case> cases;
  {
    const offline::Mesh bar = offline::make_bar(12, 60, 0.1, 1.0);
    cases.push_back({"bar 90 deg", bar, bar_roi(bar, 0.3), rotation_about_x(90)});
  }
  const std::string armadillo = shared_mesh("armadillo-14k.obj");
  if (!armadillo.empty()) {
    const offline::Mesh m = offline::import_mesh_file(armadillo).mesh;
    offline::RoiSpec roi = armadillo_arm(m);
    const offline::RoiRoles roles = offline::classify_roi(roi, m, offline::build_topology(m));
    roi.handles[0].pivot = fixed_centroid(roles, m);  // the shoulder
    const float axis[3] = {0, 0, 1};
    cases.push_back(
        {"armadillo-14k arm 60 deg", m, roi, transform_axis_angle(axis, float(-60 * M_PI / 180))});
  }
  for (const Case& c : cases) {
    for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
      const Baked b = bake_and_load(c.mesh, {c.roi}, precision);
      const std::string label = c.name + (precision == offline::Precision::single ? " (float)" : " (double)");
      const offline::ArapReference oracle(c.mesh, b.topology, c.roi);
      const std::vector<offline::ArapHandleInput> in = {oracle_input(c.h)};
      offline::ArapOptions options;
      options.max_iterations = 3000;
      options.tolerance = 1e-13;
      const std::vector<Eigen::Vector3d> start = refined(b.asset.get(), {c.h}, 0);
      const offline::ArapSolution converged = oracle.solve(in, options, &start);  // from the same warm start
      const double scale = offline::bounding_box_diagonal(c.mesh.positions);
      double previous_energy = 1e300, previous_distance = 1e300;
      const double e0 = oracle.energy(refined(b.asset.get(), {c.h}, 0), in);
      for (uint32_t k : {0u, 1u, 2u, 3u, 5u, 10u, 20u, 50u, 100u}) {
        const std::vector<Eigen::Vector3d> x = refined(b.asset.get(), {c.h}, k);
        const double e = oracle.energy(x, in);
        const double d = max_distance(x, converged.positions) / scale;
        MESSAGE(label << ": k = " << k << ": energy " << e << " (converged " << converged.energy.back()
                      << "), max distance to the fixed point " << d << " x bbox");
        // Monotone up to float round-off of the positions (relative 1e-6 of the one-shot energy).
        CHECK(e <= previous_energy + 1e-6 * e0);
        CHECK(e >= converged.energy.back() * (1 - 1e-6) - 1e-9 * e0);
        if (k >= 10) CHECK(d <= previous_distance * 1.001 + 1e-6);
        previous_energy = e, previous_distance = d;
      }
      CHECK(previous_energy < 1.2 * converged.energy.back() + 1e-9 * e0);
      CHECK(previous_energy < 0.9 * e0);
      // The fixed point is reached: after 100 iterations much closer than the warm start.
      CHECK(previous_distance < 0.25 * max_distance(start, converged.positions) / scale);
    }
  }
}

TEST_CASE("refine: a position-only handle given a zero translation stays at rest") {
  const offline::Mesh bar = offline::make_bar(10, 40, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {bar_roi(bar, 1.0)});
  HandleTransform h = rotation_about_x(70);  // ignored: only the position is given
  h.position_only = true;
  for (uint32_t k : {0u, 1u, 3u, 10u}) {
    const double moved = max_distance(refined(b.asset.get(), {h}, k), bar.positions);
    MESSAGE("k = " << k << ": max displacement " << moved);
    CHECK(moved < 1e-5);
  }
}

TEST_CASE("refine: a reachable position-only target bends like the rigid swing") {
  const offline::Mesh bar = offline::make_bar(12, 60, 0.1, 1.0);
  const offline::RoiSpec roi = bar_roi(bar, 1.0);  // pivot at the top, on the axis
  const Baked b = bake_and_load(bar, {roi});
  const offline::RoiRoles roles = offline::classify_roi(roi, bar, b.topology);
  const Eigen::Vector3d c = fixed_centroid(roles, bar), p = roles.pivots[0];
  for (double degrees : {45.0, 90.0}) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d t = r * (p - c) + c - p;
    const float tt[3] = {float(t.x()), float(t.y()), float(t.z())};
    const float axis[3] = {1, 0, 0};
    const HandleTransform swing = transform_axis_angle(axis, float(degrees * M_PI / 180), 1.0f, tt);
    HandleTransform target;
    std::memcpy(target.translation, tt, sizeof tt);
    target.position_only = true;
    // k = 0: the inferred rotation is that swing, so the one-shot result is the rigid swing's.
    CHECK(max_distance(refined(b.asset.get(), {target}, 0), refined(b.asset.get(), {swing}, 0)) < 1e-4);
    for (uint32_t k : {kRecommendedIterations, 10u}) {
      const auto d_target =
          offline::edge_distortion(b.topology, roles, bar.positions, refined(b.asset.get(), {target}, k));
      const auto d_swing =
          offline::edge_distortion(b.topology, roles, bar.positions, refined(b.asset.get(), {swing}, k));
      MESSAGE(degrees << " deg, k = " << k << ": position-only " << d_target.mean << " / " << d_target.max
                      << ", rigid swing " << d_swing.mean << " / " << d_swing.max);
      CHECK(d_target.mean <= 1.25 * d_swing.mean + 1e-4);
      CHECK(d_target.max <= 1.25 * d_swing.max + 1e-3);
    }
  }
}

TEST_CASE("refine: the survey cactus refined is not worse than one-shot") {
  const std::string off = shared_mesh("cactus.off"), sel = shared_mesh("cactus.sel"),
                    def = shared_mesh("cactus.def");
  if (off.empty() || sel.empty() || def.empty()) return;
  const offline::Mesh m = offline::import_mesh_file(off).mesh;
  const offline::RoiSpec roi = offline::read_sel_file(sel, m);
  const Baked b = bake_and_load(m, {roi});
  // cactus.def: the benchmark's 4x4 handle matrix (rotation about the origin + translation).
  const double matrix[12] = {0.999641, 0.021031,  0.016579, -0.019322, -0.022776, 0.342021,
                             0.939416, -0.134331, 0.014087, -0.939457, 0.342378,  0.821073};
  HandleTransform h;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) h.linear[3 * r + c] = float(matrix[4 * r + c]);
    h.translation[r] = float(matrix[4 * r + 3]);
  }
  const offline::RoiRoles roles = offline::classify_roi(roi, m, b.topology);
  const offline::ArapReference oracle(m, b.topology, roi);
  const auto one_shot = refined(b.asset.get(), {h}, 0);
  const auto d0 = offline::edge_distortion(b.topology, roles, m.positions, one_shot);
  const double e0 = oracle.energy(one_shot, {oracle_input(h)});
  for (uint32_t k : {1u, kRecommendedIterations, 10u}) {
    const auto x = refined(b.asset.get(), {h}, k);
    const auto d = offline::edge_distortion(b.topology, roles, m.positions, x);
    const double e = oracle.energy(x, {oracle_input(h)});
    MESSAGE("cactus k = " << k << ": edge change " << d.mean << " / " << d.max << " (one-shot " << d0.mean
                          << " / " << d0.max << "), energy " << e << " (one-shot " << e0 << ")");
    CHECK(e <= e0);
    CHECK(d.mean <= d0.mean * 1.02);
  }
}

TEST_CASE("refine: PoseJob with iterations and position-only handles allocates nothing") {
  const offline::Mesh bar = offline::make_bar(10, 40, 0.1, 1.0);
  for (offline::Precision precision : {offline::Precision::single, offline::Precision::double_precision}) {
    const Baked b = bake_and_load(bar, {bar_roi(bar, 1.0)}, precision);
    PoseBuffers buffers(b.asset.get());
    HandleTransform target;
    target.translation[1] = 0.3f;
    target.position_only = true;
    buffers.handles = {target};
    PoseJob job = buffers.job();
    job.iterations = 5;
    AllocationCounts counts;
    Status s = Status::ok;
    {
      CountingScope scope;
      for (int f = 0; f < 10; ++f) {
        target.translation[2] = -0.01f * float(f);
        buffers.handles[0] = target;
        s = job.run();
      }
      counts = scope.counts();
    }
    CHECK(s == Status::ok);
    CHECK(counts.allocations == 0);
  }
}

TEST_CASE(
    "refine: bad iteration counts are rejected; the C API passes iterations and position_only through") {
  const offline::Mesh bar = offline::make_bar(8, 30, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {bar_roi(bar, 1.0)});
  PoseBuffers cpp(b.asset.get());
  HandleTransform target;
  target.translation[1] = 0.25f;
  target.position_only = true;
  cpp.handles = {target};
  PoseJob job = cpp.job();
  job.iterations = kMaxIterations + 1;
  std::vector<float> before = cpp.positions;
  CHECK(job.run() == Status::invalid_argument);
  CHECK(cpp.positions == before);
  job.iterations = kRecommendedIterations;
  REQUIRE(job.run() == Status::ok);

  const lrc_asset* ca = reinterpret_cast<const lrc_asset*>(b.asset.get());
  const size_t ws_size = lrc_pose_workspace_size(ca);
  void* ws = std::aligned_alloc(LRC_WORKSPACE_ALIGNMENT, (ws_size + 63) / 64 * 64);
  std::vector<float> out(cpp.positions.size());
  lrc_handle_transform h = lrc_transform_identity();
  CHECK(h.position_only == 0);
  h.translation[1] = 0.25f;
  h.position_only = 1;
  lrc_pose_job c{};
  c.asset = ca;
  c.handles = &h;
  c.handle_count = 1;
  c.workspace = ws;
  c.workspace_size = ws_size;
  c.output.positions = out.data();
  c.output.position_stride = 12;
  c.output.vertex_count = asset_render_vertex_count(b.asset.get());
  c.iterations = LRC_RECOMMENDED_ITERATIONS;
  CHECK(lrc_pose(&c) == LRC_STATUS_OK);
  CHECK(out == cpp.positions);
  h.position_only = 2;
  CHECK(lrc_pose(&c) == LRC_STATUS_INVALID_ARGUMENT);
  h.position_only = 1;
  c.iterations = LRC_MAX_ITERATIONS + 1;
  CHECK(lrc_pose(&c) == LRC_STATUS_INVALID_ARGUMENT);
  std::free(ws);
}

TEST_CASE(
    "refine: an armadillo arm pulled by position only, at the recommended k, is at most as distorted as CGAL "
    "ARAP x10") {
  const std::string path = shared_mesh("armadillo-14k.obj");
  if (path.empty()) return;
  const offline::Mesh m = offline::import_mesh_file(path).mesh;
  const offline::RoiSpec roi = armadillo_arm(m);
  const Baked b = bake_and_load(m, {roi});
  const offline::RoiRoles roles = offline::classify_roi(roi, m, b.topology);
  for (const ArmadilloPull& t : armadillo_pulls()) {
    const HandleTransform h = armadillo_pull(t, roles, m);
    const auto d = offline::edge_distortion(b.topology, roles, m.positions,
                                            refined(b.asset.get(), {h}, kRecommendedIterations));
    MESSAGE(std::string(t.name) << ": k = " << kRecommendedIterations << ": " << d.mean << " / " << d.max
                                << " (CGAL ARAP x10 " << t.cgal_mean << " / " << t.cgal_max << ")");
    CHECK(d.mean <= t.cgal_mean);
    CHECK(d.max <= 1.25 * t.cgal_max);
  }
}

TEST_CASE("refine: lrc-pose --free-rotation --refine and --iterations pose like the job") {
  const std::string tool = LRC_BINARY_DIR "/runtime/lrc-pose";
  if (!file_exists(tool)) {
    MESSAGE("skipped: " << tool << " is not built");
    return;
  }
  const offline::Mesh bar = offline::make_bar(8, 30, 0.1, 1.0);
  const Baked b = bake_and_load(bar, {bar_roi(bar, 1.0)});
  TempDir dir("lrc-refine-cli");
  write_file(dir / "bar.lrc", std::string(b.bytes.begin(), b.bytes.end()));
  auto obj_positions = [](const std::string& text) {
    std::vector<Eigen::Vector3d> out;
    std::istringstream in(text);
    std::string tag;
    for (std::string line; std::getline(in, line);) {
      std::istringstream l(line);
      double x, y, z;
      if (l >> tag && tag == "v" && l >> x >> y >> z) out.emplace_back(x, y, z);
    }
    return out;
  };
  HandleTransform target;
  target.translation[1] = 0.25f;
  target.position_only = true;
  // --refine: to the recommended tolerance within kConvergeIterationCap; the job's
  // own count is what stdout reports.
  PoseBuffers converge(b.asset.get());
  converge.handles = {target};
  PoseJob job = converge.job();
  job.iterations = kConvergeIterationCap;
  job.tolerance = kRecommendedTolerance;
  REQUIRE(job.run() == Status::ok);
  const uint32_t used = job.iterations_used(0);
  CHECK(used > kRecommendedIterations);
  CHECK(used < kConvergeIterationCap);
  struct {
    std::string args;
    uint32_t k;
  } runs[] = {{"--free-rotation --refine", used},
              {"--free-rotation --iterations 2", 2},
              {"--free-rotation --iterations " + std::to_string(used + 5) + " --tolerance 3e-3", used}};
  for (const auto& r : runs) {
    const ToolRun run = run_tool(tool, dir,
                                 quote(dir / "bar.lrc") + " --handle bend/tip --translate 0,0.25,0 " +
                                     r.args + " -o " + quote(dir / "out.obj"));
    REQUIRE_MESSAGE(run.code == 0, run.err);
    const std::vector<Eigen::Vector3d> got = obj_positions(read_file(dir / "out.obj"));
    REQUIRE(got.size() == bar.positions.size());
    CHECK(max_distance(got, refined(b.asset.get(), {target}, r.k)) < 1e-5);
    CHECK_MESSAGE(
        run.out.find("refinement: ROI bend " + std::to_string(r.k) + " iterations") != std::string::npos,
        run.out);
  }
  const ToolRun bad_tolerance =
      run_tool(tool, dir, quote(dir / "bar.lrc") + " --tolerance -1 -o " + quote(dir / "out.obj"));
  CHECK(bad_tolerance.code == 2);
  CHECK(bad_tolerance.err.find("--tolerance") != std::string::npos);
  const ToolRun bad =
      run_tool(tool, dir, quote(dir / "bar.lrc") + " --iterations -1 -o " + quote(dir / "out.obj"));
  CHECK(bad.code == 2);
  CHECK(bad.err.find("--iterations") != std::string::npos);
}

namespace {

// One fit_rotations call on 8 float lanes: lane l gets covariance s_l and warm start r_l.
void fit8(const std::vector<detail::Mat3<float>>& s, std::vector<detail::Mat3<float>>& r, float omega) {
  float sb[9][8], rb[9][8];
  for (int l = 0; l < 8; ++l)
    for (int i = 0; i < 9; ++i) sb[i][l] = s[l].m[i], rb[i][l] = r[l].m[i];
  detail::fit_rotations<float, 8>(sb, rb, omega);
  for (int l = 0; l < 8; ++l)
    for (int i = 0; i < 9; ++i) r[l].m[i] = rb[i][l];
}

detail::Mat3<float> to_mat3(const Eigen::Matrix3d& m) {
  detail::Mat3<float> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = float(m(i, j));
  return r;
}

Eigen::Matrix3d to_eigen(const detail::Mat3<float>& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return r;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

}  // namespace

TEST_CASE(
    "refine: the rotation fit's Newton step converges to the fan's rotation, over-relaxes by omega, and "
    "stays a rotation for any finite fan") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  auto random_rotation = [&](double max_angle) {
    Eigen::Vector3d axis(u(rng), u(rng), u(rng));
    return Eigen::AngleAxisd(max_angle * std::fabs(u(rng)), axis.normalized()).toRotationMatrix();
  };
  // Fans S = R* P (P symmetric positive definite; flat: one eigenvalue ~0), warm
  // starts up to 40 degrees off: the maximizer of tr(R^T S) is R*.
  std::vector<Eigen::Matrix3d> target(8);
  std::vector<detail::Mat3<float>> s(8), r(8), r0(8);
  for (int l = 0; l < 8; ++l) {
    target[l] = random_rotation(M_PI);
    Eigen::Matrix3d q = random_rotation(M_PI);
    const Eigen::Vector3d ev(1 + u(rng) * 0.5, 0.6 + 0.3 * u(rng), l % 2 ? 1e-4 : 0.3 + 0.2 * u(rng));
    s[l] = to_mat3(target[l] * q * ev.asDiagonal() * q.transpose());
    r[l] = r0[l] = to_mat3(random_rotation(40 * M_PI / 180) * target[l]);
  }
  // Plain steps (omega = 1): Newton's convergence, from 0.7 rad to 1e-3 in 2 steps
  // (the torque step alone, H ~ tr(M) I, still leaves > 0.05 rad on the flat fans),
  // then no worse: float tr(R^T S) resolves ~sqrt(eps) ~ 3e-4 rad on a flat fan's
  // weak axes, where the step stops being accepted.
  double previous = 1e300;
  for (int step = 1; step <= 3; ++step) {
    fit8(s, r, 1.0f);
    double worst = 0;
    for (int l = 0; l < 8; ++l) worst = std::max(worst, angle_between(to_eigen(r[l]), target[l]));
    MESSAGE("Newton step " << step << ": worst angle to the fan's rotation " << worst << " rad");
    if (step == 1) CHECK(worst < 0.15);
    if (step >= 2) CHECK(worst < 1e-3);
    CHECK(worst <= previous);
    previous = worst;
  }
  // Over-relaxed: the turn from the warm start is omega times the plain one, about the same axis.
  std::vector<detail::Mat3<float>> plain = r0, relaxed = r0;
  for (int l = 0; l < 8; ++l) {  // small steps (5 degrees off), where the first order holds
    plain[l] = relaxed[l] = to_mat3(random_rotation(5 * M_PI / 180) * target[l]);
  }
  const std::vector<detail::Mat3<float>> warm = plain;
  fit8(s, plain, 1.0f);
  fit8(s, relaxed, detail::kOverRelaxation);
  for (int l = 0; l < 8; ++l) {
    const Eigen::AngleAxisd a(to_eigen(plain[l]) * to_eigen(warm[l]).transpose()),
        b(to_eigen(relaxed[l]) * to_eigen(warm[l]).transpose());
    CHECK(b.angle() == doctest::Approx(detail::kOverRelaxation * a.angle()).epsilon(0.02));
    CHECK(std::fabs(a.axis().dot(b.axis())) > 0.999);
  }
  // Any finite fan, tiny, huge, of rank 1 or 0: finite rotations out; a fan whose
  // warm start is already its rotation keeps it bit for bit.
  const double scales[] = {1e-30, 1e-12, 1, 1e12, 1e30};
  for (double scale : scales) {
    std::vector<detail::Mat3<float>> ss(8), rr(8);
    for (int l = 0; l < 8; ++l) {
      Eigen::Matrix3d m = to_eigen(s[l]);
      if (l == 1) m = m.col(0) * m.col(0).transpose() / std::max(1e-30, m.col(0).norm());  // rank 1
      if (l == 2) m.setZero();
      if (l == 3) m = -m;  // the worst warm start: tr(R^T S) < 0
      ss[l] = to_mat3(m * scale);
      rr[l] = r0[l];
    }
    fit8(ss, rr, detail::kOverRelaxation);
    for (int l = 0; l < 8; ++l) {
      const Eigen::Matrix3d m = to_eigen(rr[l]);
      CAPTURE(scale);
      CAPTURE(l);
      REQUIRE(m.allFinite());
      CHECK((m.transpose() * m - Eigen::Matrix3d::Identity()).norm() < 1e-5);
      CHECK(m.determinant() > 0.99999);
    }
    // The zero fan improves nothing: its lane keeps the warm start exactly.
    CHECK(std::memcmp(rr[2].m, r0[2].m, sizeof rr[2].m) == 0);
  }
}

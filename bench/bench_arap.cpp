// lrc-bench-arap: the runtime's as-rigid-as-possible refinement (PoseJob::iterations,
// position-only handles) beside CGAL's Surface_mesh_deformation (ORIGINAL_ARAP,
// 10 iterations) on the same ROIs and constraints, in the same run. Prints the
// mean / max relative edge-length change over the ROI's edges (edges with a free
// end; arap_reference.hpp) and the per-frame time, one thread.
//
// Cases (docs/benchmarks.md):
//   cesium-man.glb, left arm from its skin weights (read with tinygltf: the
//     vertices with weight >= 0.5 on Skeleton_arm_joint_L__4_/__3_/__2_; the handle
//     is those with weight >= 0.5 on the last, the hand), rotated rigidly by 30 and
//     60 degrees about the shoulder joint (its bind position from the inverse bind
//     matrix), about the axis perpendicular to the arm (shoulder to hand centroid)
//     and to the coordinate axis least aligned with it;
//   armadillo-14k.obj, left arm (x < -0.17, y > -0.1; handle x < -0.37), the hand
//     given a position only: targets on the swing of the hand about the fixed
//     boundary's centroid by 45, 60 and 90 degrees (reachable);
//   bars of ~2k, ~10k, ~40k ROI vertices bent 60 degrees (k = 1, the recommended k, 10).
// Every lrc row is measured on a uniform bake and a cotangent bake (lrc-bake --weights).
// CGAL gets the same region as its ROI and the fixed set plus the handle as
// control vertices (position-only handles: the handle translated, CGAL cannot
// infer a handle's rotation). Its default weights for ARAP are cotangent weights.
// Times are medians of this thread's CPU time (CLOCK_THREAD_CPUTIME_ID).
// The converged rows and the drag also run with PoseJob::acceleration = M (Anderson
// acceleration, "AA<M>" rows; --accelerate 0: none).
// Usage: lrc-bench-arap [--frames N] [--quick] [--case NAME-PART] [--no-oracle] [--no-cgal]
//                       [--accelerate M] [--meshes DIR]
#include "lrc/lrc.hpp"
#include "lrc/offline/arap_reference.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "cesium_arm.hpp"
#include "meshes_dir.hpp"
#include "tool_cli.hpp"

#if LRC_HAVE_CGAL
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>
#endif
#include <tiny_gltf.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <time.h>

using namespace lrc;
using namespace lrc::offline;
using lrc::bench::axis_angle;
using Clock = std::chrono::steady_clock;

namespace {

// This thread's CPU time: on a shared machine, time spent descheduled is not counted.
double thread_ms() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

double median_ms(int runs, const std::function<void()>& body) {
  std::vector<double> t;
  body();
  for (int r = 0; r < runs; ++r) {
    const double t0 = thread_ms();
    body();
    t.push_back(thread_ms() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

struct Target {
  std::string name;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // about the handle's pivot
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  bool position_only = false;
};

struct Case {
  std::string name;
  Mesh mesh;
  RoiSpec roi;  // one handle, pivot set
  std::vector<Target> targets;
};

const double kArmWeight = std::getenv("ARM_WEIGHT") ? std::atof(std::getenv("ARM_WEIGHT")) : 0.5;

bool cesium_case(const std::string& path, Case& c) {
  lrc::bench::CesiumArm arm;
  if (!lrc::bench::cesium_arm(path, arm, kArmWeight)) return false;
  c.name = "cesium-man left arm";
  c.mesh = std::move(arm.mesh);
  c.roi = std::move(arm.roi);
  for (double deg : {30.0, 60.0})
    c.targets.push_back({std::to_string(int(deg)) + " deg about the shoulder", axis_angle(arm.axis, deg),
                         Eigen::Vector3d::Zero(), false});
  return true;
}

bool armadillo_case(const std::string& path, Case& c) {
  if (!std::ifstream(path)) return false;
  c.name = "armadillo-14k left arm, position only";
  c.mesh = import_mesh_file(path).mesh;
  c.roi.name = "arm";
  HandleSpec h;
  h.name = "hand";
  for (uint32_t v = 0; v < c.mesh.positions.size(); ++v) {
    const Eigen::Vector3d& p = c.mesh.positions[v];
    if (p.x() < -0.17 && p.y() > -0.1) c.roi.region.push_back(v);
    if (p.x() < -0.37 && p.y() > -0.1) h.vertices.push_back(v);
  }
  c.roi.handles.push_back(h);
  // Reachable targets: the hand's pivot swung about the fixed boundary's centroid.
  const Topology topo = build_topology(c.mesh);
  const RoiRoles roles = classify_roi(c.roi, c.mesh, topo);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  size_t count = 0;
  for (uint32_t v = 0; v < c.mesh.positions.size(); ++v)
    if (roles.role[v] == RoiRoles::fixed) centroid += c.mesh.positions[v], ++count;
  centroid /= double(count);
  const Eigen::Vector3d p = roles.pivots[0];
  const struct {
    const char* name;
    Eigen::Vector3d axis;
    double deg;
  } swings[] = {{"45 deg up", Eigen::Vector3d::UnitZ(), -45},
                {"60 deg forward", Eigen::Vector3d::UnitY(), 60},
                {"90 deg up", Eigen::Vector3d::UnitZ(), -90}};
  for (const auto& s : swings) {
    const Eigen::Vector3d target = axis_angle(s.axis, s.deg) * (p - centroid) + centroid;
    c.targets.push_back({s.name, Eigen::Matrix3d::Identity(), target - p, true});
  }
  return true;
}

Case bar_case(const char* name, int segments, int rings) {
  Case c{name, make_bar(segments, rings, 0.1, 2.0), {}, {}};
  double lo = 1e300, hi = -1e300;
  for (const auto& p : c.mesh.positions) lo = std::min(lo, p.z()), hi = std::max(hi, p.z());
  c.roi.name = "roi";
  HandleSpec h;
  h.name = "handle";
  for (uint32_t v = 0; v < c.mesh.positions.size(); ++v) {
    const double f = (c.mesh.positions[v].z() - lo) / (hi - lo);
    if (f > 0.2) c.roi.region.push_back(v);
    if (f > 0.96) h.vertices.push_back(v);
  }
  h.pivot = Eigen::Vector3d(
      0, 0, lo + 0.2 * (hi - lo));  // the root of the ROI: a rigid swing of the handle about it
  c.roi.handles.push_back(h);
  c.targets.push_back({"60 deg", axis_angle(Eigen::Vector3d::UnitX(), 60), Eigen::Vector3d::Zero(), false});
  return c;
}

#if LRC_HAVE_CGAL
using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Deformation =
    CGAL::Surface_mesh_deformation<SurfaceMesh, CGAL::Default, CGAL::Default, CGAL::ORIGINAL_ARAP>;
#endif

struct Row {
  std::string what;
  EdgeDistortion d;
  double ms = 0, energy = 0;
};

void print(const Row& r) {
  std::printf("| %s | %.4f / %.3f | %.3f | %.4g |\n", r.what.c_str(), r.d.mean, r.d.max, r.ms, r.energy);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  const std::string shared = lrc::bench::take_meshes_dir(argc, argv);
  int frames = 50;
  bool quick = false, no_oracle = false, no_cgal = false;
  uint32_t accelerate = kRecommendedAcceleration;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--no-oracle"))
      no_oracle = true;  // no oracle rows (the lrc and CGAL rows only)
    else if (!std::strcmp(argv[i], "--no-cgal"))
      no_cgal = true;
    else if (!std::strcmp(argv[i], "--accelerate") && i + 1 < argc)
      accelerate = uint32_t(std::min(std::atoi(argv[++i]), int(kMaxAcceleration)));
    else if (!std::strcmp(argv[i], "--case") && i + 1 < argc)
      only = argv[++i];
  }
  std::vector<Case> cases;
  Case c;
  if (cesium_case(shared + "/cesium-man.glb", c))
    cases.push_back(std::move(c));
  else
    std::printf("(cesium-man skipped: %s/cesium-man.glb is absent)\n", shared.c_str());
  Case a;
  if (armadillo_case(shared + "/armadillo-14k.obj", a))
    cases.push_back(std::move(a));
  else
    std::printf("(armadillo-14k skipped: %s/armadillo-14k.obj is absent)\n", shared.c_str());
  cases.push_back(bar_case("bar-2k", 16, 160));
  cases.push_back(bar_case("bar-10k", 32, 400));
  if (!quick) cases.push_back(bar_case("bar-40k", 64, 800));
  const std::vector<uint32_t> ks = {1, 2, 3, 5, 10, 12, 15, 20};

  for (const Case& cs : cases) {
    if (!only.empty() && cs.name.find(only) == std::string::npos) continue;
    const Topology topo = build_topology(cs.mesh);
    // One asset per Laplacian weighting (lrc-bake --weights uniform / cotangent).
    Asset* assets[2] = {nullptr, nullptr};
    const char* weight_names[2] = {"uniform", "cotangent"};
    BakeResult baked;
    for (int w = 0; w < 2; ++w) {
      BakeOptions options;
      options.weights = w ? LaplacianWeights::cotangent : LaplacianWeights::uniform;
      baked = bake_asset(cs.mesh, {}, topo, {cs.roi}, options);
      if (load_asset(baked.bytes.data(), baked.bytes.size(), &assets[w]) != Status::ok) return 1;
    }
    Asset* asset = assets[0];
    const ArapReference oracle(cs.mesh, topo, cs.roi);
    const RoiRoles& roles = oracle.roles();
    std::printf("\n### %s: ROI %zu vertices (%zu free, %zu fixed, %zu handle)\n\n", cs.name.c_str(),
                baked.rois[0].vertices, baked.rois[0].free, baked.rois[0].fixed,
                baked.rois[0].handle_vertices);
    const bool is_bar = cs.name.rfind("bar", 0) == 0;

    const size_t ws_size =
        std::max(pose_workspace_size(assets[0], accelerate),
                 pose_workspace_size(assets[1], accelerate));  // the cotangent bake's is larger (CFAN)
    void* ws = std::aligned_alloc(64, (ws_size + 63) / 64 * 64);
    const uint32_t nr = asset_render_vertex_count(asset);
    std::vector<float> out(3 * size_t(nr)), normals(out.size());
    const uint32_t* to_vertex = asset_render_to_vertex(asset);
    auto welded = [&] {
      std::vector<Eigen::Vector3d> x = cs.mesh.positions;
      for (uint32_t r = 0; r < nr; ++r)
        x[to_vertex[r]] = Eigen::Vector3d(out[3 * r], out[3 * r + 1], out[3 * r + 2]);
      return x;
    };
    for (const Target& t : cs.targets) {
      std::printf(
          "%s, %s:\n\n| method | edge change mean / max | frame ms | ARAP energy (uniform) "
          "|\n|---|---|---|---|\n",
          cs.name.c_str(), t.name.c_str());
      std::vector<ArapHandleInput> in(1);
      in[0].linear = t.rotation;
      in[0].translation = t.translation;
      in[0].position_only = t.position_only;
      HandleTransform h;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) h.linear[3 * r + k] = float(t.rotation(r, k));
      for (int i = 0; i < 3; ++i) h.translation[i] = float(t.translation[i]);
      PoseJob job;
      job.asset = asset;
      job.handles = &h;
      job.handle_count = 1;
      job.workspace = ws;
      job.workspace_size = ws_size;
      job.output.positions = out.data();
      job.output.normals = normals.data();
      job.output.vertex_count = nr;
      auto measure = [&](const std::string& what, uint32_t k, bool position_only, float tolerance = 0,
                         uint32_t acceleration = 0) {
        h.position_only = position_only;
        job.asset = asset;
        job.iterations = k;
        job.tolerance = tolerance;
        job.acceleration = acceleration;
        Status status = Status::ok;
        Row row{what, {}, median_ms(frames, [&] { status = job.run(); }), 0};
        if (tolerance > 0) row.what += ": " + std::to_string(job.iterations_used(0)) + " iterations";
        if (status != Status::ok) std::printf("(%s: %s)\n", what.c_str(), status_message(status));
        const std::vector<Eigen::Vector3d> x = welded();
        row.d = edge_distortion(topo, roles, cs.mesh.positions, x);
        std::vector<ArapHandleInput> e = in;
        if (!position_only && t.position_only)
          e[0].position_only = false;  // the rest orientation is the handle's rotation
        row.energy = oracle.energy(x, e);
        print(row);
      };
      for (int w = 0; w < 2; ++w) {
        asset = assets[w];
        const std::string tag = std::string(" (") + weight_names[w] + ")";
        if (t.position_only && w == 0) measure("lrc today (translation only, A = I)" + tag, 0, false);
        measure((t.position_only ? "lrc one-shot, position-only (swing)" : "lrc one-shot") + tag, 0,
                t.position_only);
        for (uint32_t k : ks) {
          if (is_bar && k != 1 && k != 2 && k != kRecommendedIterations && k != 10) continue;
          measure("lrc refined k=" + std::to_string(k) + tag, k, t.position_only);
          if (accelerate && !is_bar)
            measure("AA" + std::to_string(accelerate) + " refined k=" + std::to_string(k) + tag, k,
                    t.position_only, 0, accelerate);
        }
        // Until converged (PoseJob::tolerance) under lrc-pose --refine's cap.
        for (float tolerance : {1e-2f, kRecommendedTolerance, 1e-3f, 3e-4f}) {
          char name[96];
          std::snprintf(name, sizeof name, "lrc converged, tolerance %g, cap %u", double(tolerance),
                        unsigned(kConvergeIterationCap));
          measure(name + tag, kConvergeIterationCap, t.position_only, tolerance);
          if (accelerate)
            measure("AA" + std::to_string(accelerate) + " " + name + tag, kConvergeIterationCap,
                    t.position_only, tolerance, accelerate);
        }
        job.acceleration = 0;
      }
      // A 60-frame drag to this target (rotation angle and translation ramped
      // linearly), converged each frame, cold (from the one-shot) and warm-started
      // (PoseJob::warm_start): mean iterations and CPU ms per frame, last frame's edges.
      for (int wa = 0; wa < (accelerate ? 4 : 2); ++wa)  // weights x (plain, AA)
        for (uint32_t warm : {0u, 1u}) {
          const int w = wa % 2;
          const uint32_t accel = wa / 2 ? accelerate : 0;
          job.acceleration = accel;
          asset = assets[w];
          job.asset = asset;
          job.iterations = kConvergeIterationCap;
          job.tolerance = kRecommendedTolerance;
          job.warm_start = warm;
          h.position_only = t.position_only;
          const Eigen::AngleAxisd full(t.rotation);
          uint64_t iterations = 0;
          double ms = 0;
          for (int f = 1; f <= 60; ++f) {
            const Eigen::Matrix3d r =
                Eigen::AngleAxisd(full.angle() * f / 60, full.axis()).toRotationMatrix();
            for (int i = 0; i < 3; ++i)
              for (int k = 0; k < 3; ++k) h.linear[3 * i + k] = float(r(i, k));
            for (int i = 0; i < 3; ++i) h.translation[i] = float(t.translation[i] * f / 60);
            const double t0 = thread_ms();
            const Status st = job.run();
            ms += thread_ms() - t0;
            if (st != Status::ok) std::printf("(drag frame %d: %s)\n", f, status_message(st));
            iterations += job.iterations_used(0);
          }
          Row row{(accel ? "AA" + std::to_string(accel) + " " : std::string()) + "60-frame drag, " +
                      (warm ? "warm" : "cold") + ", tolerance " +
                      std::to_string(kRecommendedTolerance).substr(0, 5) + " (" + weight_names[w] +
                      "): " + std::to_string(double(iterations) / 60).substr(0, 5) + " iterations/frame",
                  edge_distortion(topo, roles, cs.mesh.positions, welded()), ms / 60, 0};
          print(row);
        }
      job.warm_start = 0;
      job.tolerance = 0;
      job.acceleration = 0;
      for (int i = 0; i < 9; ++i) h.linear[i] = float(t.rotation(i / 3, i % 3));
      for (int i = 0; i < 3; ++i) h.translation[i] = float(t.translation[i]);
      asset = assets[0];

#if LRC_HAVE_CGAL
      if (!no_cgal) {
        SurfaceMesh sm;
        std::vector<SurfaceMesh::Vertex_index> vd;
        for (const auto& p : cs.mesh.positions)
          vd.push_back(sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z())));
        for (const Face& f : cs.mesh.faces) sm.add_face(vd[f[0]], vd[f[1]], vd[f[2]]);
        Deformation def(sm);
        std::vector<SurfaceMesh::Vertex_index> roi, control;
        for (uint32_t v = 0; v < cs.mesh.positions.size(); ++v) {
          if (roles.role[v] == RoiRoles::outside) continue;
          roi.push_back(vd[v]);
          if (roles.role[v] != RoiRoles::free) control.push_back(vd[v]);
        }
        def.insert_roi_vertices(roi.begin(), roi.end());
        def.insert_control_vertices(control.begin(), control.end());
        const auto t_pre = Clock::now();
        if (!def.preprocess()) std::printf("(CGAL preprocess failed)\n");
        const double pre_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_pre).count();
        const Eigen::Vector3d pivot = roles.pivots[0];
        auto set_targets = [&] {
          for (uint32_t v = 0; v < cs.mesh.positions.size(); ++v) {
            if (roles.role[v] != RoiRoles::handle) continue;
            const Eigen::Vector3d x = t.rotation * (cs.mesh.positions[v] - pivot) + pivot + t.translation;
            def.set_target_position(vd[v], Kernel::Point_3(x.x(), x.y(), x.z()));
          }
        };
        Row row{"CGAL ARAP x10 (cotangent)", {}, 0, 0};
        row.ms = median_ms(std::max(3, frames / 10), [&] {
          def.reset();
          set_targets();
          def.deform(10, 0.0);
        });
        std::vector<Eigen::Vector3d> x = cs.mesh.positions;
        for (uint32_t v = 0; v < x.size(); ++v) {
          const auto& p = sm.point(vd[v]);
          x[v] = Eigen::Vector3d(p.x(), p.y(), p.z());
        }
        row.d = edge_distortion(topo, roles, cs.mesh.positions, x);
        std::vector<ArapHandleInput> e = in;
        e[0].position_only = false;
        row.energy = oracle.energy(x, e);
        print(row);
        std::printf("| (CGAL preprocess, once) | | %.1f | |\n", pre_ms);
      }
#endif
      if ((!is_bar || !quick) && !no_oracle) {
        ArapOptions options;
        options.max_iterations = is_bar ? 200 : 2000;
        const auto t0 = Clock::now();
        const ArapSolution sol = oracle.solve(in, options);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        Row row{"oracle (double, uniform) " + std::to_string(sol.iterations) + " iterations" +
                    (sol.converged ? ", converged" : ""),
                edge_distortion(topo, roles, cs.mesh.positions, sol.positions), ms, sol.energy.back()};
        print(row);
        if (!is_bar) {
          const ArapReference cot(cs.mesh, topo, cs.roi, ArapWeights::cotangent);
          for (int iterations : {3, 10, 2000}) {
            ArapOptions o;
            o.max_iterations = iterations;
            const ArapSolution sc = cot.solve(in, o);
            print({"oracle (double, cotangent, from rest) " + std::to_string(sc.iterations) + " iterations" +
                       (sc.converged ? ", converged" : ""),
                   edge_distortion(topo, roles, cs.mesh.positions, sc.positions), 0, 0});
          }
          // Constrained vertices' rotations fitted too (CGAL's energy; the runtime on CFAN bakes).
          const ArapReference fitted(cs.mesh, topo, cs.roi, ArapWeights::cotangent,
                                     ConstrainedRotations::fitted);
          for (int iterations : {10, 2000}) {
            ArapOptions o;
            o.max_iterations = iterations;
            const ArapSolution sf = fitted.solve(in, o);
            print({"oracle (double, cotangent, constrained rotations fitted, from rest) " +
                       std::to_string(sf.iterations) + " iterations" + (sf.converged ? ", converged" : ""),
                   edge_distortion(topo, roles, cs.mesh.positions, sf.positions), 0, 0});
          }
        }
      }
      std::printf("\n");
    }
    std::free(ws);
    for (Asset* loaded : assets) destroy_asset(loaded);
  }
  return 0;
}

// lrc-bench-pose: per-frame cost of the runtime (weights blend, normalization,
// right-hand side, solve, normals and output) on ROIs of ~2k, ~10k and ~40k
// vertices, printed beside (a) the paper's two-factor pipeline (K_F frames, then
// positions) with Eigen's SimplicialLLT on the same ROI, measured in the same run,
// and (b) the bytes-read bound of the factor at the streaming read bandwidth
// measured in the same run. One thread. Usage: lrc-bench-pose [--frames N] [--quick]
#include "asset_impl.hpp"
#include "bench_util.hpp"
#include "cholesky_solve.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "tool_cli.hpp"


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

using namespace lrc;
using namespace lrc::offline;
using lrc::bench::median_ms;
using lrc::bench::roi_above;

namespace {

// Single-core streaming read bandwidth (bytes/s): sum a buffer far larger than the caches.
double read_bandwidth() {
  const size_t n = size_t(64) << 20;  // 64 Mi floats = 256 MiB
  std::vector<float> data(n, 1.0f);
  volatile float sink = 0;
  const double ms = median_ms(5, [&] {
    float s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (size_t i = 0; i < n; i += 4) s0 += data[i], s1 += data[i + 1], s2 += data[i + 2], s3 += data[i + 3];
    sink = s0 + s1 + s2 + s3;
  });
  (void)sink;
  return double(n * sizeof(float)) / (ms * 1e-3);
}

struct Case {
  std::string name;
  Mesh mesh;
  RoiSpec roi;
};

}  // namespace

const char* const kBenchPoseUsage = "usage: lrc-bench-pose [--frames N] [--quick] | --help | --version";

int main(int argc, char** argv) {
  int frames = 100;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--version")) return std::fputs(lrc::tools::version_line("lrc-bench-pose").c_str(), stdout), 0;
    else if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help")) return std::puts(kBenchPoseUsage), 0;
    else return std::fprintf(stderr, "lrc-bench-pose: unknown argument %s\n%s\n", argv[i], kBenchPoseUsage), 2;
  }
  std::vector<Case> cases;
  auto bar = [&](const char* name, int segments, int rings) {
    Case c{name, make_bar(segments, rings, 0.1, 2.0), {}};
    c.roi = roi_above(c.mesh, 2, 0.8, 0.04);
    cases.push_back(std::move(c));
  };
  bar("bar-2k", 16, 160);
  bar("bar-10k", 32, 400);
  if (!quick) bar("bar-40k", 64, 800);
  const std::string armadillo = std::string(LRC_SHARED_MESHES) + "/armadillo-43k.obj";
  if (!quick && std::ifstream(armadillo)) {
    Case c{"armadillo-43k", import_mesh_file(armadillo).mesh, {}};
    c.roi = roi_above(c.mesh, 1, 0.93, 0.05);  // everything but the feet; the handle is the top (ears)
    cases.push_back(std::move(c));
  } else if (!quick) {
    std::printf("(armadillo-43k skipped: %s is absent)\n", armadillo.c_str());
  }

  const double bandwidth = read_bandwidth();
  std::printf("single-core streaming read bandwidth: %.1f GB/s\n\n", bandwidth / 1e9);
  std::printf("| case | ROI vertices | free | factor nnz | asset B/ROI vertex | bake ms | lrc frame ms (1 rigid handle, linear, normalized) | lrc frame ms, no normalization | Eigen two-factor ms (no normalization) | ratio | lrc solve ms | bytes bound ms | solve / bound |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    const Topology topo = build_topology(c.mesh);
    BakeResult baked;
    const double bake_ms = median_ms(quick ? 1 : 3, [&] { baked = bake_asset(c.mesh, {}, topo, {c.roi}); });
    Asset* asset = nullptr;
    if (load_asset(baked.bytes.data(), baked.bytes.size(), &asset) != Status::ok) return 1;
    const RoiBakeStats& st = baked.rois[0];

    const size_t ws_size = pose_workspace_size(asset);
    void* ws = std::aligned_alloc(64, ws_size);  // pose_workspace_size() is a multiple of 64
    std::vector<float> out(3 * size_t(asset_render_vertex_count(asset))), normals(out.size());
    const float axis[3] = {1, 0, 0};
    HandleTransform h = transform_axis_angle(axis, 1.0f);
    h.translation[1] = -0.3f;
    PoseJob job;
    job.asset = asset;
    job.handles = &h;
    job.handle_count = 1;
    job.workspace = ws;
    job.workspace_size = ws_size;
    job.output.positions = out.data();
    job.output.normals = normals.data();
    job.output.vertex_count = asset_render_vertex_count(asset);
    const double frame_ms = median_ms(frames, [&] { job.run(); });
    job.normalize = Normalize::never;
    const double frame_raw_ms = median_ms(frames, [&] { job.run(); });

    // The solve alone, on the same factor arrays the job uses.
    const format::RoiRecord& roi = asset->rois[0];
    std::vector<float> rhs(4 * size_t(roi.free_count), 1.0f);  // the runtime's padded float rows
    float* x = static_cast<float*>(std::aligned_alloc(64, (rhs.size() * sizeof(float) + 63) / 64 * 64));
    const float* values = static_cast<const float*>(asset->factor_values);
    const double solve_ms = median_ms(frames, [&] {
      std::memcpy(x, rhs.data(), rhs.size() * sizeof(float));
      detail::cholesky_solve4(asset->factor_columns, asset->factor_rows, values, roi.free_count, x);
    });
    const double factor_bytes = double(st.factor_nonzeros) * (4 + 4) + double(roi.free_count + 1) * 4;
    const double bound_ms = 2 * factor_bytes / bandwidth * 1e3;  // both passes stream the factor

    // The paper's two-factor pipeline with Eigen on the same ROI: the offline
    // reference solver with K_F factored once (fixed transitions), then per frame
    // the constraints, both right-hand sides and both substitutions.
    const Encoding enc = encode(c.mesh, topo);
    const RoiRoles roles = classify_roi(c.roi, c.mesh, topo);
    std::vector<uint8_t> is_free(c.mesh.positions.size());
    for (size_t v = 0; v < is_free.size(); ++v) is_free[v] = roles.role[v] == RoiRoles::free;
    ReferenceSolver two_factor(topo, is_free);
    two_factor.set_transitions(enc.transitions);
    Eigen::Matrix3d a;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) a(r, k) = h.linear[3 * r + k];
    std::vector<Eigen::Matrix3d> frame_of = enc.frames;
    std::vector<Eigen::Vector3d> positions = c.mesh.positions;
    const Eigen::Vector3d pivot = roles.pivots[0], t(0, -0.3, 0);
    const double eigen_ms = median_ms(std::max(5, frames / 10), [&] {
      for (size_t v = 0; v < positions.size(); ++v)
        if (roles.role[v] == RoiRoles::handle)
          frame_of[v] = a * enc.frames[v], positions[v] = a * (c.mesh.positions[v] - pivot) + pivot + t;
      two_factor.solve(enc.coords, frame_of, positions, false);
    });

    std::printf("| %s | %zu | %zu | %zu | %.0f | %.1f | %.3f | %.3f | %.2f | %.3f | %.3f | %.3f | %.2f |\n", c.name.c_str(), st.vertices,
                st.free, st.factor_nonzeros, double(st.bytes) / double(st.vertices), bake_ms, frame_ms, frame_raw_ms, eigen_ms,
                frame_raw_ms / eigen_ms, solve_ms, bound_ms, solve_ms / bound_ms);
    std::fflush(stdout);
    std::free(x);
    std::free(ws);
    destroy_asset(asset);
  }
  std::printf("\nratio = lrc frame without normalization / Eigen two-factor frame without normalization.\n");
  return 0;
}

// lrc-bench-crowd: many instances of one asset (parallel, batched and crowds), in
// one run:
//   1. throughput: N instances (each its own workspace and output, as an engine
//      keeps them) posed per frame on 1, 2, ... threads sharing the asset
//      (tools::PoseCrowd, the same code as lrc-pose --instances N --threads T);
//   2. the batched substitution (cholesky_solve_batch.hpp, the build load_asset()
//      chose for the CPU, as the job runs it): B instances of one ROI
//      substituted in one pass over the factor (3 B right-hand sides per factor
//      entry read), each in its own vector, against B separate
//      cholesky_solve4_supernodal calls on the same factor; and in table 1,
//      "batched" rows: the crowd posed through PoseJob::solve_roi_batch (8
//      instances per pass over the factor).
// Cases: the 40k bar of lrc-bench-pose (8 instances), armadillo-43k (8 instances)
// and the cactus character (5,261 vertices, its survey ROI cactus.sel: 64 instances).
// Usage: lrc-bench-crowd [--frames N] [--threads-max T] [--quick] [--meshes DIR]
#include "asset_impl.hpp"
#include "bench_util.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "pose_crowd.hpp"
#include "meshes_dir.hpp"
#include "tool_cli.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

using namespace lrc;
using namespace lrc::offline;
using lrc::bench::median_ms;
using lrc::bench::roi_above;

namespace {

struct Case {
  std::string name;
  Mesh mesh;
  std::vector<RoiSpec> rois;
  uint32_t instances;
};

// B separate solves vs one batched pass on ROI 0 of `asset`; prints a table row.
template <int B>
void batch_row(const char* name, const Asset* asset, int frames) {
  const format::RoiRecord& roi = asset->rois[0];
  const uint32_t n = roi.free_count;
  const uint32_t* col = asset->factor_columns + roi.free_begin;
  const uint32_t* row = asset->factor_rows + roi.factor_begin;
  const float* val = static_cast<const float*>(asset->factor_values) + roi.factor_begin;
  const uint32_t* first = asset->supernode_first + roi.free_begin;  // the loader's supernode partition
  const uint32_t count = asset->supernode_count[0];
  std::vector<float*> separate(B), batched(B);  // each instance its own vector, as in its own workspace
  for (int b = 0; b < B; ++b) {
    separate[size_t(b)] = static_cast<float*>(std::aligned_alloc(64, (size_t(16) * n + 63) / 64 * 64));
    batched[size_t(b)] = static_cast<float*>(std::aligned_alloc(64, (size_t(16) * n + 63) / 64 * 64));
    for (uint32_t k = 0; k < n; ++k)
      for (int i = 0; i < 4; ++i)
        separate[size_t(b)][4 * size_t(k) + size_t(i)] = batched[size_t(b)][4 * size_t(k) + size_t(i)] =
            i < 3 ? float((k * 7 + uint32_t(b) * 13 + uint32_t(i)) % 17) * 0.01f : 0.0f;
  }
  // The right-hand sides are solved in place again and again: values stay finite
  // (each pass is a linear map), and both variants do the same arithmetic per lane.
  const double sep_ms = median_ms(frames, [&] {
    for (int b = 0; b < B; ++b) asset->solve4(col, row, val, first, count, separate[size_t(b)]);
  });
  // The build the job runs (solve_dispatch.hpp: AVX where the CPU has it), single and batched.
  const double bat_ms = median_ms(
      frames, [&] { asset->solve4_many(col, row, val, first, count, batched.data(), uint32_t(B)); });
  // Same bits? Both ran the same number of in-place solves on the same inputs.
  bool same = true;
  for (int b = 0; b < B && same; ++b)
    for (uint32_t k = 0; k < n && same; ++k)
      same = std::memcmp(&separate[size_t(b)][4 * size_t(k)], &batched[size_t(b)][4 * size_t(k)], 12) == 0;
  std::printf("| %s | %u | %d | %.3f | %.3f | %.3f | %.2fx | %s |\n", name, n, B, sep_ms, bat_ms, bat_ms / B,
              sep_ms / bat_ms, same ? "yes" : "NO");
  for (float* p : separate) std::free(p);
  for (float* p : batched) std::free(p);
}

}  // namespace

const char* const kUsage =
    "usage: lrc-bench-crowd [--frames N] [--threads-max T] [--quick] [--meshes DIR] | --help | --version";

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  const std::string meshes = lrc::bench::take_meshes_dir(argc, argv);
  int frames = 50;
  uint32_t threads_max = 2;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--threads-max") && i + 1 < argc)
      threads_max = uint32_t(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--version"))
      return std::fputs(lrc::tools::version_line("lrc-bench-crowd").c_str(), stdout), 0;
    else if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help"))
      return std::puts(kUsage), 0;
    else
      return std::fprintf(stderr, "lrc-bench-crowd: unknown argument %s\n%s\n", argv[i], kUsage), 2;
  }
  if (frames < 1 || threads_max < 1)
    return std::fprintf(stderr, "lrc-bench-crowd: --frames and --threads-max need counts >= 1\n"), 2;

  std::vector<Case> cases;
  if (std::ifstream(meshes + "/cactus.off") && std::ifstream(meshes + "/cactus.sel")) {
    Case c{"cactus-5k", import_mesh_file(meshes + "/cactus.off").mesh, {}, 64};
    c.rois.push_back(read_sel_file(meshes + "/cactus.sel", c.mesh));
    cases.push_back(std::move(c));
  } else {
    std::printf("(cactus skipped: %s/cactus.off or cactus.sel absent)\n", meshes.c_str());
  }
  if (!quick) {
    Case bar{"bar-40k", make_bar(64, 800, 0.1, 2.0), {}, 8};
    bar.rois.push_back(roi_above(bar.mesh, 2, 0.8, 0.04));
    cases.push_back(std::move(bar));
    if (std::ifstream(meshes + "/armadillo-43k.obj")) {
      Case c{"armadillo-43k", import_mesh_file(meshes + "/armadillo-43k.obj").mesh, {}, 8};
      c.rois.push_back(roi_above(c.mesh, 1, 0.93, 0.05));
      cases.push_back(std::move(c));
    }
  }

  std::printf("hardware threads: %u\n\n", std::thread::hardware_concurrency());
  std::printf(
      "| case | render vertices | ROI vertices | workspace B/ROI vertex | instances | threads | per-frame "
      "median ms (all instances) | ms per instance | speed-up vs 1 thread, unbatched |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::vector<Asset*> assets;
  for (const Case& c : cases) {
    const BakeResult baked = bake_asset(c.mesh, {}, build_topology(c.mesh), c.rois);
    Asset* asset = nullptr;
    if (load_asset(baked.bytes.data(), baked.bytes.size(), &asset) != Status::ok) return 1;
    assets.push_back(asset);
    uint64_t roi_vertices = 0;
    for (uint32_t r = 0; r < asset_roi_count(asset); ++r) {
      RoiInfo info{};
      asset_roi_info(asset, r, &info);
      roi_vertices += info.vertex_count;
    }
    std::vector<HandleTransform> handles(asset_handle_count(asset));
    const float axis[3] = {1, 0, 0};
    for (HandleTransform& h : handles) {
      h = transform_axis_angle(axis, 1.0f);
      h.translation[1] = -0.05f;
    }
    PoseJob proto;
    proto.asset = asset;
    proto.handles = handles.data();
    proto.handle_count = handles.size();
    double one_thread = 0;
    for (const bool batch : {false, true})
      for (uint32_t t = 1; t <= threads_max; ++t) {
        tools::PoseCrowd crowd(proto, c.instances, t, batch);
        Status st = Status::ok;
        const double ms = median_ms(frames, [&] { st = crowd.frame(); });
        if (st != Status::ok)
          return std::fprintf(stderr, "lrc-bench-crowd: %s: %s\n", c.name.c_str(), status_message(st)), 1;
        if (t == 1 && !batch) one_thread = ms;
        std::printf("| %s | %u | %llu | %.1f | %u | %u%s | %.3f | %.4f | %.2fx |\n", c.name.c_str(),
                    asset_render_vertex_count(asset), static_cast<unsigned long long>(roi_vertices),
                    double(pose_workspace_size(asset)) / double(roi_vertices), c.instances, t,
                    batch ? ", batched" : "", ms, ms / c.instances, one_thread / ms);
      }
  }

  std::printf(
      "\nBatched substitution (prototype): B instances of ROI 0 in one pass over the factor, one thread\n\n");
  std::printf(
      "| case | free | B | B separate solves ms | one batched pass ms | batched ms per instance | speed-up | "
      "same bits |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (size_t k = 0; k < cases.size(); ++k) {
    if (asset_is_double(assets[k])) continue;
    batch_row<1>(cases[k].name.c_str(), assets[k], frames);
    batch_row<2>(cases[k].name.c_str(), assets[k], frames);
    batch_row<4>(cases[k].name.c_str(), assets[k], frames);
    batch_row<8>(cases[k].name.c_str(), assets[k], frames);
  }
  for (Asset* a : assets) destroy_asset(a);
  return 0;
}

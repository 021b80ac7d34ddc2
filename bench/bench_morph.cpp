// lrc-bench-morph: time per in-between of the shape interpolation (Morph::at: K_F
// refilled and refactored numerically on its fixed pattern, the position factor
// reused) beside the same two systems solved from scratch with Eigen for each
// in-between (solve_reference(): AMD analysis and factorization of K_F and 2L every
// time), measured in the same run on the same interpolated forms. One thread.
// Pose pairs from ../shared/meshes, $LRC_MESHES or --meshes DIR (skipped when absent); the camel is repaired
// first. Usage: lrc-bench-morph [--steps N] [--quick] [--meshes DIR]
#include "lrc/offline/import.hpp"
#include "lrc/offline/morph.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/repair.hpp"
#include "meshes_dir.hpp"
#include "tool_cli.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace lrc::offline;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void bench_pair(const std::string& dir, const std::string& name, const std::string& file_a,
                const std::string& file_b, bool repair, int steps) {
  if (!std::ifstream(dir + "/" + file_a) || !std::ifstream(dir + "/" + file_b)) {
    std::printf("%-8s skipped: %s/%s or %s not found\n", name.c_str(), dir.c_str(), file_a.c_str(),
                file_b.c_str());
    return;
  }
  Mesh a = import_mesh_file(dir + "/" + file_a).mesh, b = import_mesh_file(dir + "/" + file_b).mesh;
  if (repair) {
    const MeshRepair plan = plan_repair(a);
    a = apply_repair(plan, a);
    b = apply_repair(plan, b);
  }
  auto t0 = Clock::now();
  Morph morph(a, b);
  const double prepare_ms = ms_since(t0);
  const Topology& topo = morph.encoding_a().topology;
  const uint32_t anchor = morph.anchors().at(0);

  (void)morph.at(0.5);  // first call allocates the numeric factor: not counted
  // Each side runs its in-betweens back to back (interleaving them would evict one
  // side's factor from the caches before every call of the other).
  double ours = 0, baseline = 0;
  for (int k = 0; k < steps; ++k) {
    t0 = Clock::now();
    const auto x = morph.at((k + 0.5) / steps);
    ours += ms_since(t0);
    if (x.size() != topo.vertex_count) std::abort();
  }
  for (int k = 0; k < steps; ++k) {
    // Baseline: the same forms, both systems analysed and factored from scratch.
    const double t = (k + 0.5) / steps;
    const auto coords = morph.coords_at(t);
    const auto transitions = morph.transitions_at(t);
    t0 = Clock::now();
    ReferenceProblem p;
    p.is_free.assign(topo.vertex_count, 1);
    p.is_free[anchor] = 0;
    p.frames.assign(topo.vertex_count, Eigen::Matrix3d::Identity());
    p.frames[anchor] = morph.encoding_a().frames[anchor];
    p.positions.assign(topo.vertex_count, Eigen::Vector3d::Zero());
    p.normalize_frames = true;
    solve_reference(topo, coords, transitions, p);
    baseline += ms_since(t0);
  }
  ours /= steps;
  baseline /= steps;
  std::printf(
      "%-8s %6zu vertices  prepare %7.1f ms  per in-between %7.1f ms  from-scratch Eigen %7.1f ms  ratio "
      "%.2f  (%.2f us/vertex)\n",
      name.c_str(), topo.vertex_count, prepare_ms, ours, baseline, ours / baseline,
      1e3 * ours / topo.vertex_count);
}

}  // namespace

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  const std::string meshes_dir = lrc::bench::take_meshes_dir(argc, argv);
  int steps = 10;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--steps") && i + 1 < argc)
      steps = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--version"))
      return std::fputs(lrc::tools::version_line("lrc-bench-morph").c_str(), stdout), 0;
    else if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help"))
      return std::puts("usage: lrc-bench-morph [--steps N] [--quick] [--meshes DIR] | --help | --version"), 0;
    else {
      std::fprintf(stderr, "usage: lrc-bench-morph [--steps N] [--quick] [--meshes DIR]\n");
      return 2;
    }
  }
  if (quick) steps = 2;
  std::printf("lrc-bench-morph: mean over %d in-betweens, one thread (ratio < 1: Morph::at is faster)\n",
              steps);
  bench_pair(meshes_dir, "finger", "finger-0.ply", "finger-1.ply", false, steps);
  bench_pair(meshes_dir, "cactus", "cactus.off", "cactus-pose-16.ply", false, steps);
  bench_pair(meshes_dir, "cat", "cat-reference.obj", "cat-pose-01.obj", false, steps);
  if (!quick) bench_pair(meshes_dir, "camel", "camel-reference.obj", "camel-pose-01.obj", true, steps);
  return 0;
}

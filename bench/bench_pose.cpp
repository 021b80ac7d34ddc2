// lrc-bench-pose: per-frame cost of the runtime (weights blend, normalization,
// right-hand side, solve, normals and output) on ROIs of ~2k, ~10k and ~40k
// vertices, printed beside (a) the paper's two-factor pipeline (K_F frames, then
// positions) with Eigen's SimplicialLLT on the same ROI, measured in the same run,
// and (b) the bytes-read bound of the factor at the streaming read bandwidth
// measured in the same run, each ROI baked with AMD and with METIS nested
// dissection. One thread. Usage: lrc-bench-pose [--frames N] [--quick] [--case NAME-PART] [--order ...]
#include "asset_impl.hpp"
#include "bench_util.hpp"
#include "cholesky_solve.hpp"
#include "solve_dispatch.hpp"
#include "lrc/lrc.hpp"
#include "lrc/offline/bake.hpp"
#include "lrc/offline/encoding.hpp"
#include "lrc/offline/import.hpp"
#include "lrc/offline/procedural.hpp"
#include "lrc/offline/reference_solver.hpp"
#include "lrc/offline/roi_spec.hpp"
#include "meshes_dir.hpp"
#include "tool_cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

using namespace lrc;
using namespace lrc::offline;
using lrc::bench::roi_above;
using lrc::format::RoiRecord;

namespace {

// The thread's CPU time (not wall time), so that being descheduled on a shared
// machine does not count; on an idle machine the two agree.
double thread_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

double median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

double median_thread_ms(int runs, const std::function<void()>& body) {
  std::vector<double> t;
  body();  // warm caches
  for (int r = 0; r < runs; ++r) {
    const double t0 = thread_ms();
    body();
    t.push_back(thread_ms() - t0);
  }
  return median(std::move(t));
}

// Timings of each body in rounds, the bodies taking turns, so that load changes
// during the run fall on every body alike. In each round a body runs once untimed
// (it finds the other bodies' data in the caches) and then a block of 10 timed
// runs, as it runs warm frame after frame in a game; the last `once` bodies, too
// slow for that (Eigen's two-factor frame, ~40x the runtime's), run once a round,
// timed. Returns, per body and round, that round's timings.
std::vector<std::vector<std::vector<double>>> interleaved_rounds_ms(
    int runs, const std::vector<std::function<void()>>& bodies, size_t once = 0) {
  constexpr int kBlock = 10;
  std::vector<std::vector<std::vector<double>>> rounds(bodies.size());
  for (int done = 0; done < runs; done += kBlock)
    for (size_t b = 0; b < bodies.size(); ++b) {
      const bool single = b + once >= bodies.size();
      if (!single) bodies[b]();  // warm caches
      std::vector<double>& t = rounds[b].emplace_back();
      for (int r = done; r < (single ? done + 1 : std::min(runs, done + kBlock)); ++r) {
        const double t0 = thread_ms();
        bodies[b]();
        t.push_back(thread_ms() - t0);
      }
    }
  return rounds;
}

// Median of `runs` timings of each body, taking turns in rounds as above.
std::vector<double> interleaved_medians_ms(int runs, const std::vector<std::function<void()>>& bodies) {
  std::vector<double> medians;
  for (const std::vector<std::vector<double>>& body : interleaved_rounds_ms(runs, bodies)) {
    std::vector<double> all;
    for (const std::vector<double>& round : body) all.insert(all.end(), round.begin(), round.end());
    medians.push_back(median(std::move(all)));
  }
  return medians;
}

// Single-core streaming read bandwidth (bytes/s): sum a buffer far larger than the caches.
double read_bandwidth() {
  const size_t n = size_t(64) << 20;  // 64 Mi floats = 256 MiB
  std::vector<float> data(n, 1.0f);
  volatile float sink = 0;
  const double ms = median_thread_ms(5, [&] {
    float s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (size_t i = 0; i < n; i += 4) s0 += data[i], s1 += data[i + 1], s2 += data[i + 2], s3 += data[i + 3];
    sink = s0 + s1 + s2 + s3;
  });
  (void)sink;
  return double(n * sizeof(float)) / (ms * 1e-3);
}

// The bytes the asset's substitution (supernodal partition as loaded) reads per pass,
// counted as the 64-byte lines it touches: the column starts, the partition, every
// value, and of the row indices only those it reads (all of a width-1 run's; the
// shared rows below the block, once, of a wider run), so the gaps between the rows
// read count only where they are shorter than a line.
double solve_bytes(const Asset& a) {
  const RoiRecord& roi = a.rois[0];
  const uint32_t* col = a.factor_columns + roi.free_begin;
  const uint32_t* first = a.supernode_first + roi.free_begin;
  const uint32_t count = a.supernode_count[0];
  const auto lines = [](uint64_t bytes) { return double((bytes + 63) / 64 * 64); };
  double bytes = lines(4 * (uint64_t(roi.free_count) + 1)) + lines(4 * (uint64_t(count) + 1)) +
                 lines(4 * uint64_t(col[roi.free_count]));
  uint64_t last_line = ~uint64_t(0), row_lines = 0;
  const auto read = [&](uint32_t t0, uint32_t t1) {  // rows [t0, t1) of the row array are read
    for (uint64_t l = uint64_t(t0) * 4 / 64; t1 > t0 && l <= (uint64_t(t1) * 4 - 1) / 64; ++l)
      if (l != last_line) ++row_lines, last_line = l;
  };
  for (uint32_t s = 0; s < count; ++s) {
    const uint32_t c0 = detail::entry_begin(first[s]), c1 = detail::entry_begin(first[s + 1]);
    if (first[s] & detail::kColumnGroup)  // width-1 runs: each column's rows below its diagonal
      for (uint32_t c = c0; c < c1; ++c) read(col[c] + 1, col[c + 1]);
    else  // a run: the rows shared below its block, the tail of its last column
      read(col[c1 - 1] + 1, col[c1]);
  }
  return bytes + 64 * double(row_lines);
}

// Widths of the factor's nested runs, uncut: "runs / columns / % of entries" per width class.
std::string width_histogram(const Asset& a) {
  const RoiRecord& roi = a.rois[0];
  const uint32_t n = roi.free_count;
  const uint32_t* col = a.factor_columns + roi.free_begin;
  std::vector<uint32_t> first(size_t(n) + 1);
  const uint32_t count = detail::find_supernodes(col, a.factor_rows + roi.factor_begin, n, n, first.data());
  const uint32_t limits[] = {1, 2, 3, 4, 8, 16, 32, 64, ~0u};
  const char* names[] = {"1", "2", "3", "4", "5-8", "9-16", "17-32", "33-64", ">64"};
  uint64_t runs[9] = {}, cols[9] = {}, entries[9] = {};
  uint32_t widest = 0;
  for (uint32_t s = 0; s < count; ++s) {
    const uint32_t w = first[s + 1] - first[s];
    widest = std::max(widest, w);
    int k = 0;
    while (w > limits[k]) ++k;
    ++runs[k], cols[k] += w, entries[k] += col[first[s + 1]] - col[first[s]];
  }
  std::string out = std::to_string(count) + " runs over " + std::to_string(n) + " columns (mean " +
                    std::to_string(double(n) / double(count)).substr(0, 4) + ", widest " +
                    std::to_string(widest) + "):";
  for (int k = 0; k < 9; ++k)
    if (runs[k]) {
      char buf[96];
      std::snprintf(buf, sizeof buf, " w %s: %llu / %llu / %.1f%%;", names[k], (unsigned long long)runs[k],
                    (unsigned long long)cols[k], 100.0 * double(entries[k]) / double(col[n]));
      out += buf;
    }
  return out;
}

struct Case {
  std::string name;
  Mesh mesh;
  RoiSpec roi;
};

// --file-order: replaces the loader's finish() tables (finish_order.hpp) by the
// identity order: welded positions and normals in the file's order, the dirty
// faces in DFCE's: finish() without the slot order. The tables the asset does
// not hold are built into the three vectors, which must outlive the asset's use.
void use_file_order(Asset& a, std::vector<float>& start_normals, std::vector<uint32_t>& face_order,
                    std::vector<uint32_t>& corners) {
  const format::Counts& c = *a.counts;
  start_normals.assign(4 * size_t(c.vertex_count), 0.0f);
  for (size_t v = 0; v < c.vertex_count; ++v) std::memcpy(&start_normals[4 * v], a.rest_normals + 3 * v, 12);
  for (size_t k = 0; k < c.dirty_vertex_count; ++k)
    std::memcpy(&start_normals[4 * size_t(a.dirty_vertices[k])], a.dirty_static + 3 * k, 12);
  face_order.resize(c.dirty_face_count);
  corners.resize(3 * size_t(c.dirty_face_count));
  for (uint32_t d = 0; d < c.dirty_face_count; ++d) {
    face_order[d] = d;
    for (int i = 0; i < 3; ++i)
      corners[3 * size_t(d) + i] = a.render_map[a.render_faces[3 * size_t(a.dirty_faces[d]) + i]];
  }
  a.finish = {a.region_map,         a.render_map,     a.rest_positions_f32,
              start_normals.data(), a.dirty_vertices, face_order.data()};
  a.dirty_corners = corners.data();
}

// --spatial: the mesh with its vertices in Morton order (21 bits per axis of the
// bounding box) and its faces sorted by their lowest corner: the data order a
// spatially coherent internal vertex order would give the frame's per-vertex and
// per-face passes (docs/benchmarks.md, "finish() in slot order").
Mesh morton_ordered(const Mesh& mesh) {
  Eigen::Vector3d lo = mesh.positions[0], hi = lo;
  for (const Eigen::Vector3d& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d scale = (hi - lo).cwiseMax(1e-300).cwiseInverse() * 2097151.0;
  const auto spread = detail::spread_bits;  // the loader's (finish_order.hpp)
  std::vector<std::pair<uint64_t, uint32_t>> key(mesh.positions.size());
  for (size_t v = 0; v < key.size(); ++v) {
    const Eigen::Vector3d q = (mesh.positions[v] - lo).cwiseProduct(scale);
    key[v] = {spread(uint64_t(q.x())) | spread(uint64_t(q.y())) << 1 | spread(uint64_t(q.z())) << 2,
              uint32_t(v)};
  }
  std::sort(key.begin(), key.end());
  Mesh out;
  std::vector<uint32_t> to_new(key.size());
  for (size_t k = 0; k < key.size(); ++k)
    to_new[key[k].second] = uint32_t(k), out.positions.push_back(mesh.positions[key[k].second]);
  out.faces = mesh.faces;
  for (Face& f : out.faces)
    for (uint32_t& i : f) i = to_new[i];
  std::stable_sort(out.faces.begin(), out.faces.end(), [](const Face& a, const Face& b) {
    return std::min({a[0], a[1], a[2]}) < std::min({b[0], b[1], b[2]});
  });
  return out;
}

// The paper's two-factor pipeline with Eigen (the offline reference solver, K_F
// factored once for fixed transitions) posing one ROI with the bench's rigid handle:
// per frame the constraints, both right-hand sides and both substitutions.
struct TwoFactorFrame {
  const Mesh& mesh;
  const RoiRoles& roles;
  Encoding enc;
  ReferenceSolver solver;
  Eigen::Matrix3d a;
  Eigen::Vector3d pivot, t;
  std::vector<Eigen::Matrix3d> frame_of;
  std::vector<Eigen::Vector3d> positions;

  TwoFactorFrame(const Mesh& m, const Topology& topo, const RoiRoles& r, const HandleTransform& h)
      : mesh(m),
        roles(r),
        enc(encode(m, topo)),
        solver(topo, free_flags(r)),
        pivot(r.pivots[0]),
        t(h.translation[0], h.translation[1], h.translation[2]),
        frame_of(enc.frames),
        positions(m.positions) {
    solver.set_transitions(enc.transitions);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) a(i, k) = h.linear[3 * i + k];
  }
  static std::vector<uint8_t> free_flags(const RoiRoles& r) {
    std::vector<uint8_t> is_free(r.role.size());
    for (size_t v = 0; v < is_free.size(); ++v) is_free[v] = r.role[v] == RoiRoles::free;
    return is_free;
  }
  void operator()() {
    for (size_t v = 0; v < positions.size(); ++v)
      if (roles.role[v] == RoiRoles::handle)
        frame_of[v] = a * enc.frames[v], positions[v] = a * (mesh.positions[v] - pivot) + pivot + t;
    solver.solve(enc.coords, frame_of, positions, false);
  }
};

}  // namespace

const char* const kBenchPoseUsage =
    "usage: lrc-bench-pose [--frames N] [--quick] [--case NAME-PART] [--order amd|nd|both] [--ungrouped] "
    "[--no-eigen] [--widths] [--spatial] [--file-order] [--baseline-rhs] [--meshes DIR] | --help | --version";

int main(int argc, char** argv) {
  lrc::tools::SplitFlagValues split(argc, argv);  // --flag=value as --flag value
  argc = split.argc(), argv = split.argv();
  const std::string meshes_dir = lrc::bench::take_meshes_dir(argc, argv);
  int frames = 100;
  bool quick = false;
  std::string only_case, order = "both";
  bool widths_sweep =
      false;  // --widths: the solve with the partition cut at 1, 2, ... columns, printed after the table
  bool ungrouped =
      false;  // --ungrouped: each order also baked without BakeOptions::group_columns, timed beside it
  bool with_eigen =
      true;  // --no-eigen: skip the two-factor baseline (e.g. for a quick run under a cache simulator)
  bool spatial = false;  // --spatial: every case's mesh in Morton order (morton_ordered)
  bool file_order =
      false;  // --file-order: a variant with finish() in the file's welded order (use_file_order)
  bool baseline_rhs =
      false;  // --baseline-rhs: a variant with the compact right-hand side's baseline build (SSE2 on x86);
              // the normalized column only: the raw frame reads the loader's sums (rhs_linear)
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--case") && i + 1 < argc)
      only_case = argv[++i];
    else if (!std::strcmp(argv[i], "--order") && i + 1 < argc)
      order = argv[++i];
    else if (!std::strcmp(argv[i], "--no-eigen"))
      with_eigen = false;
    else if (!std::strcmp(argv[i], "--ungrouped"))
      ungrouped = true;
    else if (!std::strcmp(argv[i], "--widths"))
      widths_sweep = true;
    else if (!std::strcmp(argv[i], "--spatial"))
      spatial = true;
    else if (!std::strcmp(argv[i], "--file-order"))
      file_order = true;
    else if (!std::strcmp(argv[i], "--baseline-rhs"))
      baseline_rhs = true;
    else if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--version"))
      return std::fputs(lrc::tools::version_line("lrc-bench-pose").c_str(), stdout), 0;
    else if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help"))
      return std::puts(kBenchPoseUsage), 0;
    else
      return std::fprintf(stderr, "lrc-bench-pose: unknown argument %s\n%s\n", argv[i], kBenchPoseUsage), 2;
  }
  // Each case baked with AMD and with METIS nested dissection (BakeOptions::ordering),
  // both timed in the same run; with --ungrouped each also without the column grouping.
  struct Order {
    std::string name;
    Ordering ordering;
    bool grouped;
  };
  std::vector<Order> orderings;
  if (order == "amd" || order == "both") orderings.push_back({"AMD", Ordering::amd, true});
  if (order == "nd" || order == "both") orderings.push_back({"METIS ND", Ordering::nested_dissection, true});
  if (orderings.empty())
    return std::fprintf(stderr, "lrc-bench-pose: --order takes amd, nd or both\n%s\n", kBenchPoseUsage), 2;
  if (orderings.back().ordering == Ordering::nested_dissection && !nested_dissection_available()) {
    std::printf("(METIS nested dissection rows skipped: lrc::offline was built without METIS)\n");
    orderings.pop_back();
    if (orderings.empty()) return 1;
  }
  if (ungrouped)
    for (size_t k = 0, n = orderings.size(); k < n; ++k)
      orderings.push_back({orderings[k].name + " ungrouped", orderings[k].ordering, false});
  std::vector<Case> cases;
  auto bar = [&](const char* name, int segments, int rings) {
    Case c{name, make_bar(segments, rings, 0.1, 2.0), {}};
    if (spatial) c.mesh = morton_ordered(c.mesh);
    c.roi = roi_above(c.mesh, 2, 0.8, 0.04);
    cases.push_back(std::move(c));
  };
  bar("bar-2k", 16, 160);
  bar("bar-10k", 32, 400);
  if (!quick) bar("bar-40k", 64, 800);
  const std::string armadillo = meshes_dir + "/armadillo-43k.obj";
  if (!quick && std::ifstream(armadillo)) {
    Case c{"armadillo-43k", import_mesh_file(armadillo).mesh, {}};
    if (spatial) c.mesh = morton_ordered(c.mesh);
    c.roi = roi_above(c.mesh, 1, 0.93, 0.05);  // everything but the feet; the handle is the top (ears)
    cases.push_back(std::move(c));
  } else if (!quick) {
    std::printf("(armadillo-43k skipped: %s is absent)\n", armadillo.c_str());
  }

  const double bandwidth = read_bandwidth();
  std::printf(
      "single-core streaming read bandwidth: %.1f GB/s; supernodal substitution built for %s (CSC rows: "
      "%s)\n\n",
      bandwidth / 1e9, detail::solve4_supernodal_name(detail::solve4_supernodal_for_cpu()),
      detail::kSolveSimd);
  std::printf(
      "| case | order | ROI vertices | free | factor nnz | asset B/ROI vertex | bake ms | lrc frame ms (1 "
      "rigid handle, linear, normalized) | lrc frame ms, no normalization | Eigen two-factor ms (no "
      "normalization) | ratio | ratio, normalized | lrc solve ms | bytes bound ms | solve / bound |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> widths,
      sweeps;  // per case, the width histogram and the --widths sweep, printed after the table
  const float axis[3] = {1, 0, 0};
  HandleTransform h = transform_axis_angle(axis, 1.0f);
  h.translation[1] = -0.3f;
  for (const Case& c : cases) {
    if (!only_case.empty() && c.name.find(only_case) == std::string::npos) continue;
    const Topology topo = build_topology(c.mesh);

    // The paper's two-factor pipeline with Eigen on the same ROI (TwoFactorFrame),
    // its frame timed in the same rounds as the runtime's raw frame (below).
    const RoiRoles roles = classify_roi(c.roi, c.mesh, topo);
    std::unique_ptr<TwoFactorFrame> two_factor;
    if (with_eigen) two_factor = std::make_unique<TwoFactorFrame>(c.mesh, topo, roles, h);

    // One variant per ordering, all baked first, then timed frame by frame in turn, so
    // that a change of machine load in the run falls on every variant alike.
    struct Variant {
      std::string name;
      bool csc = false;  // the column-by-column kernel (cholesky_solve4) in the job, for the A/B
      bool file_order =
          false;  // --file-order: finish() on the file's welded order (the loader's tables replaced)
      bool baseline_rhs =
          false;  // --baseline-rhs: the right-hand side's baseline build, not the one load_asset picked
      std::vector<float> start_normals;  // that variant's tables (use_file_order)
      std::vector<uint32_t> face_order, corners;
      std::vector<uint32_t>
          singletons;  // its partition: every column its own run (in groups, as the loader makes them)
      uint32_t singleton_count = 0;
      BakeResult baked;
      double bake_ms = 0;
      Asset* asset = nullptr;
      void* ws = nullptr;
      float* x = nullptr;
      std::vector<float> out, normals, rhs;
      PoseJob job;
    };
    // Per ordering two variants of the same bake: the supernodal substitution the
    // runtime uses, and the column-by-column one (every column its own run: the
    // operations of cholesky_solve4, which the solve row of that variant times);
    // with --file-order one more, the supernodal one with finish() in file order, and
    // with --baseline-rhs one with the right-hand side's baseline build (SSE2).
    const size_t per = 2 + file_order + baseline_rhs;
    std::vector<Variant> variants(per * orderings.size());
    for (size_t o = 0; o < variants.size(); ++o) {
      Variant& v = variants[o];
      const size_t kind = o % per;
      v.csc = kind == 0;
      v.file_order = file_order && kind == 2;
      v.baseline_rhs = baseline_rhs && kind == per - 1;
      v.name = orderings[o / per].name + (v.csc            ? ", CSC"
                                          : v.file_order   ? ", supernodal, finish in file order"
                                          : v.baseline_rhs ? ", supernodal, baseline right-hand side"
                                                           : ", supernodal");
      BakeOptions options;
      options.ordering = orderings[o / per].ordering;
      options.group_columns = orderings[o / per].grouped;
      if (v.csc)
        v.bake_ms = median_thread_ms(quick ? 1 : 3,
                                     [&] { v.baked = bake_asset(c.mesh, {}, topo, {c.roi}, options); });
      else
        v.baked = variants[o - kind].baked, v.bake_ms = variants[o - kind].bake_ms;
      if (load_asset(v.baked.bytes.data(), v.baked.bytes.size(), &v.asset) != Status::ok) return 1;
      if (v.file_order) use_file_order(*v.asset, v.start_normals, v.face_order, v.corners);
      if (v.baseline_rhs) v.asset->rhs_compact4 = detail::rhs_compact4_baseline;
      if (v.csc) {
        v.singletons.resize(size_t(v.asset->rois[0].free_count) + 1);
        v.singleton_count = detail::find_supernodes(v.asset->factor_columns, v.asset->factor_rows,
                                                    v.asset->rois[0].free_count, 1, v.singletons.data(),
                                                    detail::kMaxGroupColumns);
        v.asset->supernode_first = v.singletons.data();
        v.asset->supernode_count = &v.singleton_count;
      }
      const size_t ws_size = pose_workspace_size(v.asset);
      v.ws = std::aligned_alloc(64, ws_size);  // pose_workspace_size() is a multiple of 64
      v.out.resize(3 * size_t(asset_render_vertex_count(v.asset)));
      v.normals.resize(v.out.size());
      v.job.asset = v.asset;
      v.job.handles = &h;
      v.job.handle_count = 1;
      v.job.workspace = v.ws;
      v.job.workspace_size = ws_size;
      v.job.output.positions = v.out.data();
      v.job.output.normals = v.normals.data();
      v.job.output.vertex_count = asset_render_vertex_count(v.asset);
      v.rhs.assign(4 * size_t(v.asset->rois[0].free_count), 1.0f);  // the runtime's padded float rows
      v.x = static_cast<float*>(std::aligned_alloc(64, (v.rhs.size() * sizeof(float) + 63) / 64 * 64));
    }
    const auto timed = [&](const std::function<void(Variant&)>& body) {
      std::vector<std::function<void()>> bodies;
      for (Variant& v : variants) bodies.push_back([&body, &v] { body(v); });
      return interleaved_medians_ms(frames, bodies);
    };
    // Both frames in the same rounds as Eigen's two-factor frame: each variant's ratio
    // is the median over the rounds of its round's median / Eigen's frame in that round,
    // so that a change of machine speed during the run cancels out of it. The bench's
    // ratio is the raw one (Eigen's frame does not normalize); the normalized one is
    // printed beside it, since the raw frame's right-hand side has a shortcut
    // (rhs_linear: its neighbour sums are the loader's) that the normalized one has not.
    std::vector<std::function<void()>> frame_bodies;
    for (Variant& v : variants)
      frame_bodies.push_back([&v] { v.job.normalize = Normalize::automatic, v.job.run(); });
    for (Variant& v : variants)
      frame_bodies.push_back([&v] { v.job.normalize = Normalize::never, v.job.run(); });
    if (two_factor) frame_bodies.push_back([&] { (*two_factor)(); });
    const auto rounds = interleaved_rounds_ms(frames, frame_bodies, two_factor ? 1 : 0);
    std::vector<double> frame_ms, frame_raw_ms, ratio_normalized, ratio;
    for (size_t b = 0; b < 2 * variants.size(); ++b) {
      std::vector<double> all, ratios;
      for (size_t r = 0; r < rounds[b].size(); ++r) {
        all.insert(all.end(), rounds[b][r].begin(), rounds[b][r].end());
        if (two_factor) ratios.push_back(median(rounds[b][r]) / rounds.back()[r][0]);
      }
      const bool raw = b >= variants.size();
      (raw ? frame_raw_ms : frame_ms).push_back(median(std::move(all)));
      (raw ? ratio : ratio_normalized).push_back(two_factor ? median(std::move(ratios)) : std::nan(""));
    }
    double eigen_ms = std::nan("");
    if (two_factor) {
      std::vector<double> all;
      for (const std::vector<double>& round : rounds.back()) all.push_back(round[0]);
      eigen_ms = median(std::move(all));
    }
    // The solve alone, on the same factor arrays the job uses.
    const std::vector<double> solve_ms = timed([](Variant& v) {
      std::memcpy(v.x, v.rhs.data(), v.rhs.size() * sizeof(float));
      const float* val = static_cast<const float*>(v.asset->factor_values);
      if (v.csc)
        detail::cholesky_solve4(v.asset->factor_columns, v.asset->factor_rows, val,
                                v.asset->rois[0].free_count, v.x);
      else
        v.asset->solve4(v.asset->factor_columns, v.asset->factor_rows, val, v.asset->supernode_first,
                        v.asset->supernode_count[0],
                        v.x);  // the build the job runs (solve_dispatch.hpp)
    });

    if (widths_sweep)  // the supernodal variants' solve with the runs cut at each width, timed in turns
      for (size_t o = 1; o < variants.size(); o += per) {
        Variant& v = variants[o];
        const uint32_t n = v.asset->rois[0].free_count;
        const uint32_t caps[] = {1, 2, 3, 4, 6, 8};
        std::vector<std::vector<uint32_t>> parts;
        std::vector<uint32_t> counts;
        std::vector<std::function<void()>> bodies;
        for (uint32_t cap : caps) {
          if (cap > detail::kMaxRunWidth) break;
          parts.emplace_back(size_t(n) + 1);
          counts.push_back(detail::find_supernodes(v.asset->factor_columns, v.asset->factor_rows, n, cap,
                                                   parts.back().data(), detail::kMaxGroupColumns));
        }
        for (size_t k = 0; k < parts.size(); ++k)
          bodies.push_back([&v, &parts, &counts, k] {
            std::memcpy(v.x, v.rhs.data(), v.rhs.size() * sizeof(float));
            v.asset->solve4(v.asset->factor_columns, v.asset->factor_rows,
                            static_cast<const float*>(v.asset->factor_values), parts[k].data(), counts[k],
                            v.x);
          });
        const std::vector<double> ms = interleaved_medians_ms(frames, bodies);
        std::string line = c.name + ", " + orderings[o / per].name + ": solve ms with runs cut at";
        for (size_t k = 0; k < ms.size(); ++k)
          line += " " + std::to_string(caps[k]) + ": " + std::to_string(ms[k]).substr(0, 5) + ";";
        sweeps.push_back(line);
      }
    for (size_t o = 0; o < variants.size(); ++o) {
      Variant& v = variants[o];
      const RoiBakeStats& st = v.baked.rois[0];
      const double bound_ms = 2 * solve_bytes(*v.asset) / bandwidth * 1e3;  // both passes stream the factor
      if (o % per == 1)
        widths.push_back(c.name + ", " + orderings[o / per].name + ": " + width_histogram(*v.asset));
      std::printf(
          "| %s | %s | %zu | %zu | %zu | %.0f | %.1f | %.3f | %.3f | %.2f | %.3f | %.3f | %.3f | %.3f | %.2f "
          "|\n",
          c.name.c_str(), v.name.c_str(), st.vertices, st.free, st.factor_nonzeros,
          double(st.bytes) / double(st.vertices), v.bake_ms, frame_ms[o], frame_raw_ms[o], eigen_ms, ratio[o],
          ratio_normalized[o], solve_ms[o], bound_ms, solve_ms[o] / bound_ms);
      std::fflush(stdout);
      std::free(v.x);
      std::free(v.ws);
      destroy_asset(v.asset);
    }
  }
  std::printf(
      "\nratio = lrc frame without normalization / Eigen two-factor frame without normalization, timed in "
      "the same "
      "rounds (10 frames of each lrc variant, normalized and not, then one Eigen frame): the median over the "
      "rounds of "
      "each round's ratio. ratio, normalized: the normalized lrc frame over the same Eigen frame.\n");
  std::printf(
      "CSC: each column its own run (lrc solve: cholesky_solve4); supernodal: the loader's partition, runs "
      "of at most %u "
      "columns (cholesky_solve4_supernodal). bytes bound: the 64-byte lines of the factor arrays that kernel "
      "reads, twice.\n",
      detail::kMaxSupernodeWidth);
  std::printf(
      "\nNested runs (supernodes) before the cut at %u columns, by width: runs / columns / share of factor "
      "entries\n",
      detail::kMaxSupernodeWidth);
  for (const std::string& w : widths) std::printf("- %s\n", w.c_str());
  for (const std::string& w : sweeps) std::printf("- %s\n", w.c_str());
  return 0;
}

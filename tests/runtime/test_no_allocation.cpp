// The per-frame path never allocates (style.md habit 2), and a loaded asset is one
// allocation through the caller's Allocator (habit 3). Global operator new/delete
// are replaced once for the binary in tests/support/counting_allocator.cpp.
#include "lrc/offline/procedural.hpp"
#include "support/counting_allocator.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <unistd.h>

using namespace lrc;
using namespace lrc::test;

namespace {

// Two ROIs, three handles.
std::vector<offline::RoiSpec> rois_for(const offline::Mesh& bar) {
  offline::RoiSpec low;
  low.name = "low";
  offline::HandleSpec ring;
  ring.name = "ring";
  offline::RoiSpec high = roi_where(
      bar, "high", [](const Eigen::Vector3d& x) { return x.z() > 0.6; },
      [](const Eigen::Vector3d& x) { return x.z() > 0.97; });
  offline::HandleSpec side;
  side.name = "side";
  for (uint32_t v = 0; v < bar.positions.size(); ++v) {
    const Eigen::Vector3d& x = bar.positions[v];
    if (x.z() > 0.05 && x.z() < 0.5) low.region.push_back(v);
    if (x.z() > 0.05 && x.z() < 0.5 && std::fabs(x.z() - 0.27) < 0.03) ring.vertices.push_back(v);
    if (x.z() > 0.6 && std::fabs(x.z() - 0.8) < 0.03 && x.x() > 0.05) side.vertices.push_back(v);
  }
  low.handles = {ring};
  high.handles.push_back(side);
  return {low, high};
}

const Baked& asset(bool dbl) {
  static const offline::Mesh bar = offline::make_bar(12, 40, 0.1, 1.0);
  static const Baked f = bake_and_load(bar, rois_for(bar), offline::Precision::single);
  static const Baked d = bake_and_load(bar, rois_for(bar), offline::Precision::double_precision);
  return dbl ? d : f;
}

HandleTransform random_transform(std::mt19937& rng, bool rigid) {
  std::uniform_real_distribution<float> u(-1, 1);
  const float axis[3] = {u(rng), u(rng), u(rng) + 1.5f};
  const float t[3] = {0.1f * u(rng), 0.1f * u(rng), 0.1f * u(rng)};
  HandleTransform h = transform_axis_angle(axis, 2.0f * u(rng), rigid ? 1.0f : 1.0f + 0.2f * u(rng), t);
  return h;
}

struct CountingHooks {
  int allocations = 0, deallocations = 0;
  int live = 0;
  static void* allocate(size_t size, size_t alignment, void* user) {
    auto* self = static_cast<CountingHooks*>(user);
    ++self->allocations, ++self->live;
    return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
  }
  static void deallocate(void* p, void* user) {
    auto* self = static_cast<CountingHooks*>(user);
    ++self->deallocations, --self->live;
    std::free(p);
  }
  Allocator hook() {
    Allocator a;
    a.allocate = allocate;
    a.deallocate = deallocate;
    a.user = this;
    return a;
  }
};

}  // namespace

TEST_CASE("no allocation: the counting allocator sees operator new in every variant") {
  AllocationCounts after_new, after_delete;
  {
    CountingScope scope;
    int* one = new int(1);
    int* three = new int[3];
    void* aligned = ::operator new(16, std::align_val_t(64));
    void* nothrow = ::operator new(8, std::nothrow);
    void* aligned_nothrow = ::operator new[](8, std::align_val_t(128), std::nothrow);
    for (void* p : {static_cast<void*>(one), static_cast<void*>(three), aligned, nothrow, aligned_nothrow})
      asm volatile("" : : "r"(p) : "memory");  // keep the compiler from eliding the new/delete pairs
    after_new = scope.counts();
    delete one;
    delete[] three;
    ::operator delete(aligned, std::align_val_t(64));
    ::operator delete(nothrow, std::nothrow);
    ::operator delete[](aligned_nothrow, std::align_val_t(128), std::nothrow);
    after_delete = scope.counts();
  }
  CHECK(after_new.allocations == 5);
  CHECK(after_new.deallocations == 0);
  CHECK(after_delete.deallocations == 5);
  CountingScope outside;  // a new scope starts at zero
  CHECK(outside.counts().allocations == 0);
}

TEST_CASE("no allocation: PoseJob::run() allocates nothing over 100 frames") {
  for (bool dbl : {false, true}) {
    const Asset* a = asset(dbl).asset.get();
    REQUIRE(asset_roi_count(a) == 2);
    REQUIRE(asset_handle_count(a) == 3);
    const size_t ws_size = pose_workspace_size(a);
    void* ws = std::aligned_alloc(kWorkspaceAlignment, ws_size);
    std::vector<float> interleaved(6 * size_t(asset_render_vertex_count(a)));
    std::mt19937 rng(7);
    // Every frame's transforms prepared up front: nothing but run() in the scope.
    std::vector<std::vector<HandleTransform>> frames(100);
    for (size_t f = 0; f < frames.size(); ++f)
      for (uint32_t h = 0; h < asset_handle_count(a); ++h)
        frames[f].push_back(random_transform(rng, f % 3 != 0));
    for (Blend blend : {Blend::linear, Blend::rotation})
      for (Normalize normalize : {Normalize::automatic, Normalize::never, Normalize::always}) {
        PoseJob job;
        job.asset = a;
        job.handle_count = asset_handle_count(a);
        job.blend = blend;
        job.normalize = normalize;
        job.workspace = ws;
        job.workspace_size = ws_size;
        job.output.positions = interleaved.data();
        job.output.position_stride = 6 * sizeof(float);
        job.output.normals = interleaved.data() + 3;
        job.output.normal_stride = 6 * sizeof(float);
        job.output.vertex_count = asset_render_vertex_count(a);
        int failures = 0;
        AllocationCounts counts;
        {
          CountingScope scope;
          for (const auto& frame : frames) {
            job.handles = frame.data();
            failures += job.run() != Status::ok;
          }
          counts = scope.counts();
        }
        CHECK(failures == 0);
        CHECK_MESSAGE(counts.allocations == 0, std::string(dbl ? "double" : "float")
                                                   << " blend " << int(blend) << " normalize "
                                                   << int(normalize) << ": " << counts.allocations
                                                   << " allocations, " << counts.bytes << " bytes");
        CHECK(counts.deallocations == 0);
      }
    // Failing validation allocates nothing either.
    {
      PoseJob bad;
      bad.asset = a;
      Status st;
      AllocationCounts counts;
      {
        CountingScope scope;
        st = bad.run();
        counts = scope.counts();
      }
      CHECK(st == Status::invalid_argument);
      CHECK(counts.allocations == 0);
    }
    std::free(ws);
  }
}

TEST_CASE(
    "no allocation: load_asset leaves exactly one allocation through the Allocator hook, and uses nothing "
    "else") {
  for (bool dbl : {false, true}) {
    const std::vector<uint8_t>& bytes = asset(dbl).bytes;
    CountingHooks hooks;
    const Allocator hook = hooks.hook();
    Asset* a = nullptr;
    AllocationCounts global;
    {
      CountingScope scope;
      REQUIRE(load_asset(bytes.data(), bytes.size(), &a, &hook) == Status::ok);
      global = scope.counts();
    }
    CHECK(global.allocations == 0);  // the hook was used for everything
    // Exactly one allocation outlives the call (the loader may use and free scratch
    // through the same hook while it checks the factor).
    CHECK(hooks.live == 1);
    CHECK(hooks.allocations >= 1);
    CHECK(hooks.deallocations == hooks.allocations - 1);
    MESSAGE("load_asset: " << hooks.allocations << " hook allocation(s), " << hooks.deallocations
                           << " freed before returning");
    const int allocations_after_load = hooks.allocations;
    CHECK(asset_vertex_count(a) > 0);
    destroy_asset(a);
    CHECK(hooks.allocations == allocations_after_load);
    CHECK(hooks.live == 0);

    // A rejected load frees what it allocated.
    std::vector<uint8_t> bad = bytes;
    bad[bad.size() / 2] ^= 0x10;
    REQUIRE(load_asset(bad.data(), bad.size(), &a, &hook) == Status::checksum_mismatch);
    CHECK(a == nullptr);
    CHECK(hooks.live == 0);

    // An allocator that fails gives out_of_memory.
    Allocator failing;
    failing.allocate = [](size_t, size_t, void*) -> void* { return nullptr; };
    failing.deallocate = [](void*, void*) {};
    CHECK(load_asset(bytes.data(), bytes.size(), &a, &failing) == Status::out_of_memory);
    CHECK(a == nullptr);

    // load_asset_file: a temporary file buffer plus the asset, the buffer freed before return.
    char path[] = "/tmp/lrc-no-alloc-XXXXXX";
    const int fd = mkstemp(path);
    REQUIRE(fd >= 0);
    REQUIRE(write(fd, bytes.data(), bytes.size()) == ssize_t(bytes.size()));
    close(fd);
    CountingHooks file_hooks;
    const Allocator file_hook = file_hooks.hook();
    REQUIRE(load_asset_file(path, &a, &file_hook) == Status::ok);
    CHECK(file_hooks.allocations >= 2);  // the file buffer and the asset (plus any load scratch)
    CHECK(file_hooks.live == 1);
    destroy_asset(a);
    CHECK(file_hooks.live == 0);
    std::remove(path);
  }
}

TEST_CASE("no allocation: queries on a loaded asset allocate nothing") {
  const Asset* a = asset(false).asset.get();
  RoiInfo roi;
  HandleInfo handle;
  Status s1, s2;
  int32_t found, missing;
  size_t ws;
  AllocationCounts counts;
  {
    CountingScope scope;
    s1 = asset_roi_info(a, 1, &roi);
    s2 = asset_handle_info(a, 2, &handle);
    found = find_handle(a, "high/side");
    missing = find_handle(a, "high/none");
    ws = pose_workspace_size(a);
    counts = scope.counts();
  }
  CHECK(s1 == Status::ok);
  CHECK(s2 == Status::ok);
  CHECK(found == 2);
  CHECK(missing == -1);
  CHECK(ws > 0);
  CHECK(counts.allocations == 0);
}

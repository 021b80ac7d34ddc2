// Untrusted assets: every truncated prefix, random byte/bit corruptions, and
// checksum-valid but structurally inconsistent files must be rejected by
// load_asset() with the documented Status, never crash, never leak.
// (style.md habit 5 and 9: "after a successful load, Run() can trust the data".)
#include "lrc/format.hpp"
#include "lrc/offline/procedural.hpp"
#include "support/asset_edit.hpp"
#include "support/pose_buffers.hpp"
#include "support/pose_harness.hpp"

#include <doctest/doctest.h>

#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <cstddef>
#include <random>
#include <string>

using namespace lrc;
using namespace lrc::test;

namespace {

// A 2-ROI bar with 4 handles: small enough to corrupt exhaustively (~30 KB).
std::vector<offline::RoiSpec> two_rois(const offline::Mesh& m) {
  std::vector<offline::RoiSpec> rois(2);
  rois[0].name = "lower";
  rois[1].name = "upper";
  offline::HandleSpec left, right, tip, side;
  left.name = "left", right.name = "right", tip.name = "tip", side.name = "side";
  for (uint32_t v = 0; v < m.positions.size(); ++v) {
    const Eigen::Vector3d& x = m.positions[v];
    if (x.z() > 0.05 && x.z() < 0.5) {
      rois[0].region.push_back(v);
      if (std::fabs(x.z() - 0.27) < 0.03) (x.x() > 0 ? left : right).vertices.push_back(v);
    }
    if (x.z() > 0.6) {
      rois[1].region.push_back(v);
      if (x.z() > 0.97)
        tip.vertices.push_back(v);
      else if (std::fabs(x.z() - 0.8) < 0.03 && x.x() > 0.05)
        side.vertices.push_back(v);
    }
  }
  rois[0].handles = {left, right};
  rois[1].handles = {tip, side};
  return rois;
}

const Baked& baked(bool dbl) {
  static const offline::Mesh bar = offline::make_bar(8, 24, 0.1, 1.0);
  static const Baked f = bake_and_load(bar, two_rois(bar), offline::Precision::single);
  static const Baked d = bake_and_load(bar, two_rois(bar), offline::Precision::double_precision);
  return dbl ? d : f;
}

Status load(const std::vector<uint8_t>& bytes, AssetPtr* keep = nullptr) {
  Asset* a = nullptr;
  const Status s = load_asset(bytes.data(), bytes.size(), &a);
  if (s != Status::ok) {
    REQUIRE(a == nullptr);
    return s;
  }
  REQUIRE(a != nullptr);
  if (keep)
    keep->reset(a);
  else
    destroy_asset(a);
  return s;
}

// Poses an accepted asset once (random-ish handles) and checks the output is finite.
bool pose_is_finite(const Asset* a) {
  PoseBuffers b(a);
  const float axis[3] = {1, 0.3f, 0.1f}, t[3] = {0.02f, 0.01f, 0};
  for (HandleTransform& h : b.handles) h = transform_axis_angle(axis, 0.7f, 1.0f, t);
  bool finite = b.job().run() == Status::ok && b.job(Blend::rotation).run() == Status::ok;
  for (size_t k = 0; k < b.positions.size(); ++k)
    finite = finite && std::isfinite(b.positions[k]) && std::isfinite(b.normals[k]);
  return finite;
}

// A mutable view of an asset's header, section table and sections.
struct Edit : AssetEdit {
  using AssetEdit::AssetEdit;
  int entry_index(uint32_t tag) {
    return int(&entry(tag) - reinterpret_cast<format::SectionEntry*>(b.data() + sizeof(format::Header)));
  }
  template <class T>
  T* at(uint32_t tag) {
    return reinterpret_cast<T*>(b.data() + entry(tag).offset);
  }
  template <class T>
  size_t count(uint32_t tag) {
    return size_t(entry(tag).size / sizeof(T));
  }
  format::Counts& counts() { return *at<format::Counts>(format::kCounts); }
  format::RoiRecord& roi(size_t r) { return at<format::RoiRecord>(format::kRois)[r]; }
  format::HandleRecord& handle(size_t h) { return at<format::HandleRecord>(format::kHandles)[h]; }
  bool is_double() { return header().scalar_size == 8; }
  void set_scalar(uint32_t tag, size_t index, double v) {
    if (is_double())
      at<double>(tag)[index] = v;
    else
      at<float>(tag)[index] = float(v);
  }
  double scalar(uint32_t tag, size_t index) {
    return is_double() ? at<double>(tag)[index] : at<float>(tag)[index];
  }
};

std::string name_of(Status s) { return status_message(s); }
std::string kind(bool dbl) { return dbl ? "double" : "float"; }

TEST_CASE("asset load: the unmodified float and double assets load, pose, and sealing is a no-op") {
  for (bool dbl : {false, true}) {
    const Baked& b = baked(dbl);
    CHECK(asset_roi_count(b.asset.get()) == 2);
    CHECK(asset_handle_count(b.asset.get()) == 4);
    CHECK(asset_is_double(b.asset.get()) == dbl);
    Edit e(b.bytes);
    CHECK(e.seal() == b.bytes);
    AssetPtr a;
    CHECK(load(b.bytes, &a) == Status::ok);
    CHECK(pose_is_finite(a.get()));
    MESSAGE(kind(dbl) << " asset: " << b.bytes.size() << " bytes");
  }
}

TEST_CASE("asset load: every truncated prefix is rejected (corrupt: truncation)") {
  for (bool dbl : {false, true}) {
    const std::vector<uint8_t>& bytes = baked(dbl).bytes;
    size_t rejected = 0;
    for (size_t n = 0; n < bytes.size(); ++n) {
      // A fresh heap copy of exactly n bytes, so ASan sees any read past the prefix.
      std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
      Asset* a = reinterpret_cast<Asset*>(uintptr_t(1));
      const Status s = load_asset(n ? prefix.data() : nullptr, n, &a);
      if (s != Status::ok && a == nullptr) ++rejected;
      if (n == 0)
        CHECK(s == Status::invalid_argument);
      else if (s != Status::truncated)
        CHECK_MESSAGE(s == Status::truncated, "prefix of " << n << " bytes: " << name_of(s));
      if (s == Status::ok) destroy_asset(a);
    }
    CHECK(rejected == bytes.size());
  }
}

// Where a byte of the file lies: the header, the section table, or a section (by tag).
std::string region_of(const std::vector<uint8_t>& bytes, size_t at) {
  if (at < sizeof(format::Header)) return "header";
  const uint32_t sections = reinterpret_cast<const format::Header*>(bytes.data())->section_count;
  if (at < sizeof(format::Header) + sections * sizeof(format::SectionEntry)) return "section table";
  const auto* t = reinterpret_cast<const format::SectionEntry*>(bytes.data() + sizeof(format::Header));
  for (uint32_t s = 0; s < sections; ++s)
    if (at >= t[s].offset && at < t[s].offset + t[s].size)
      return std::string(reinterpret_cast<const char*>(&t[s].tag), 4);
  return "padding";
}

// An accepted asset must pose to finite output, or refuse the job with a Status
// (a per-frame guard), leaving the outputs untouched.
bool poses_finite_or_refuses(const Asset* a) {
  const float sentinel = 12345.0f;
  PoseBuffers b(a, sentinel);
  const float axis[3] = {1, 0.3f, 0.1f}, t[3] = {0.02f, 0.01f, 0};
  for (HandleTransform& h : b.handles) h = transform_axis_angle(axis, 0.7f, 1.0f, t);
  for (Blend blend : {Blend::linear, Blend::rotation}) {
    const std::vector<float> before_p = b.positions, before_n = b.normals;
    if (b.job(blend).run() != Status::ok) {
      if (b.positions != before_p || b.normals != before_n) return false;
      continue;
    }
    for (size_t k = 0; k < b.positions.size(); ++k)
      if (!std::isfinite(b.positions[k]) || !std::isfinite(b.normals[k])) return false;
  }
  return true;
}

}  // namespace

TEST_CASE(
    "asset load: 10,000 random byte and bit corruptions, resealed, are rejected or pose finitely (corrupt: "
    "random)") {
  // Each mutation is resealed (the checksum recomputed, as fuzz/fuzz_asset_load.cpp
  // does), so the structural checks behind the checksum are what is tested; only a
  // mutation of the checksum field itself is left unsealed. Mutations are spread
  // evenly over the header, the section table and every section (not by byte
  // count, which the factor and weights would dominate), so each check is reached.
  // A single changed byte can leave the asset valid (a slightly different weight or
  // factor value): then it must pose to finite output or refuse with a Status.
  std::mt19937_64 rng(0x1c0ffee);
  constexpr int kTrials = 10000;
  constexpr size_t kChecksumAt = offsetof(format::Header, checksum);
  for (bool dbl : {false, true}) {
    const std::vector<uint8_t>& bytes = baked(dbl).bytes;
    // Byte ranges to mutate: [0] the header, [1] the table, then each section.
    const uint32_t sections = reinterpret_cast<const format::Header*>(bytes.data())->section_count;
    std::vector<std::pair<size_t, size_t>> ranges = {
        {0, sizeof(format::Header)}, {sizeof(format::Header), sections * sizeof(format::SectionEntry)}};
    const auto* table = reinterpret_cast<const format::SectionEntry*>(bytes.data() + sizeof(format::Header));
    for (uint32_t s = 0; s < sections; ++s)
      ranges.emplace_back(size_t(table[s].offset), size_t(table[s].size));
    std::vector<uint8_t> m = bytes;
    std::map<Status, int> by_status;
    std::map<std::string, std::map<Status, int>> by_region;
    int bad_pose = 0, checksum_trials = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const auto& range = ranges[size_t(trial) % ranges.size()];
      const size_t at = range.first + size_t(rng() % range.second);
      const uint8_t old = m[at];
      if (trial % 2)
        m[at] = uint8_t(old ^ (1u << (rng() % 8)));  // one bit
      else
        while (m[at] == old) m[at] = uint8_t(rng());  // one byte, changed
      const bool in_checksum = at >= kChecksumAt && at < kChecksumAt + 4;
      checksum_trials += in_checksum;
      if (!in_checksum)
        reinterpret_cast<format::Header*>(m.data())->checksum =
            format::crc32(m.data() + sizeof(format::Header), m.size() - sizeof(format::Header));
      AssetPtr a;
      const Status s = load(m, &a);
      ++by_status[s];
      ++by_region[region_of(bytes, at)][s];
      if (in_checksum)
        CHECK_MESSAGE(s == Status::checksum_mismatch, "checksum byte " << at << " changed: " << name_of(s));
      if (s == Status::ok && !poses_finite_or_refuses(a.get())) {
        ++bad_pose;
        FAIL_CHECK(kind(dbl) << ": resealed corruption of byte " << at << " (" << region_of(bytes, at)
                             << ") loads and poses to non-finite output");
      }
      m[at] = old;
      std::memcpy(m.data(), bytes.data(), sizeof(format::Header));  // undo the reseal
    }
    REQUIRE(m == bytes);
    std::ostringstream report;
    report << kind(dbl) << ": " << kTrials << " resealed corruptions:";
    const auto short_name = [](Status s) {
      return s == Status::ok ? std::string("accepted") : name_of(s).substr(0, name_of(s).find(':'));
    };
    for (const auto& [s, n] : by_status) report << " " << n << " " << short_name(s) << ",";
    for (const auto& [region, counts] : by_region) {
      report << "\n  " << region << ":";
      for (const auto& [s, n] : counts) report << " " << n << " " << short_name(s) << ",";
    }
    MESSAGE(report.str());
    CHECK(bad_pose == 0);
    // The test can fail: every structural check must have caught some corruption
    // (without the reseal only the header's own checks and checksum_mismatch are reached).
    for (Status s : {Status::bad_magic, Status::unsupported_version, Status::bad_header,
                     Status::bad_section_table, Status::truncated, Status::bad_mesh, Status::bad_roi,
                     Status::bad_factor, Status::checksum_mismatch})
      CHECK_MESSAGE(by_status[s] > 0, kind(dbl) << ": no corruption reached \"" << name_of(s) << "\"");
    // Mutations outside the checksum field never fail the (recomputed) checksum.
    CHECK(by_status[Status::checksum_mismatch] == checksum_trials);
  }
}

TEST_CASE(
    "asset load: checksum-valid structural corruptions give the documented status (corrupt: structure)") {
  using namespace format;
  for (bool dbl : {false, true}) {
    const Baked& b = baked(dbl);
    const std::vector<uint8_t>& bytes = b.bytes;
    struct Case {
      const char* what;
      std::function<void(Edit&)> edit;
      Status expect;
    };
    const uint32_t nan_bits = 0x7fc00000u;
    float fnan;
    std::memcpy(&fnan, &nan_bits, 4);
    const std::vector<Case> cases = {
        // Header (checked before the checksum, but sealed anyway).
        {"bad magic", [](Edit& e) { e.header().magic[3] = 'X'; }, Status::bad_magic},
        {"version 0", [](Edit& e) { e.header().version = 0; }, Status::unsupported_version},
        {"version 2", [](Edit& e) { e.header().version = kVersion + 1; }, Status::unsupported_version},
        {"swapped byte order mark", [](Edit& e) { e.header().byte_order = 0x04030201u; },
         Status::bad_byte_order},
        {"garbage byte order mark", [](Edit& e) { e.header().byte_order = 0x01020305u; }, Status::bad_header},
        {"header_size 63", [](Edit& e) { e.header().header_size = 63; }, Status::bad_header},
        {"index_size 2", [](Edit& e) { e.header().index_size = 2; }, Status::bad_header},
        {"scalar_size 2", [](Edit& e) { e.header().scalar_size = 2; }, Status::bad_header},
        {"flags 1", [](Edit& e) { e.header().flags = 1; }, Status::bad_header},
        {"reserved byte", [](Edit& e) { e.header().reserved[7] = 1; }, Status::bad_header},
        {"wrong settings fingerprint", [](Edit& e) { e.header().settings_fingerprint ^= 1; },
         Status::bad_header},
        {"other scalar size with its fingerprint",
         [](Edit& e) {
           e.header().scalar_size = e.is_double() ? 4 : 8;
           e.header().settings_fingerprint = settings_fingerprint(e.header().scalar_size, 4);
         },
         Status::bad_section_table},
        {"file_size larger than the buffer", [](Edit& e) { e.header().file_size += 64; }, Status::truncated},
        {"file_size smaller than the buffer", [](Edit& e) { e.header().file_size -= 1; }, Status::bad_header},
        {"trailing bytes", [](Edit& e) { e.b.resize(e.b.size() + 64, 0); }, Status::bad_header},
        {"section_count below the required sections",
         [](Edit& e) { e.header().section_count = kRequiredSectionCount - 1; }, Status::bad_section_table},
        {"section_count above every known section",
         [](Edit& e) { e.header().section_count = kSectionCount + 1; }, Status::bad_section_table},
        {"section_count one more than written", [](Edit& e) { e.header().section_count += 1; },
         Status::bad_section_table},
        {"a required section's entry renamed to an unknown tag",
         [](Edit& e) { e.entry(kWeights).tag = fourcc('Z', 'Z', 'Z', 'Z'); }, Status::bad_section_table},
        // Section table.
        {"misaligned section offset", [](Edit& e) { e.entry(kRenderMap).offset += 4; },
         Status::bad_section_table},
        {"section offset past the end", [](Edit& e) { e.entry(kWeights).offset = e.b.size() + 64; },
         Status::bad_section_table},
        {"section offset inside the table", [](Edit& e) { e.entry(kCounts).offset = 0; },
         Status::bad_section_table},
        {"section size past the end", [](Edit& e) { e.entry(kRenderFaces).size = e.b.size(); },
         Status::bad_section_table},
        {"huge section size", [](Edit& e) { e.entry(kAdjacency).size = ~uint64_t(0); },
         Status::bad_section_table},
        {"section size + 4", [](Edit& e) { e.entry(kRegionMap).size += 4; }, Status::bad_section_table},
        {"section size - 4", [](Edit& e) { e.entry(kFactorRows).size -= 4; }, Status::bad_section_table},
        {"section alignment 32", [](Edit& e) { e.entry(kHandles).alignment = 32; },
         Status::bad_section_table},
        {"unknown tag", [](Edit& e) { e.entry(kWeights).tag = fourcc('X', 'X', 'X', 'X'); },
         Status::bad_section_table},
        {"duplicated tag", [](Edit& e) { e.entry(kWeights).tag = kFactorValues; }, Status::bad_section_table},
        {"overlapping sections",
         [](Edit& e) { e.entry(kHandleVertices).offset = e.entry(kRegionMap).offset; },
         Status::bad_section_table},
        {"counts section size 0", [](Edit& e) { e.entry(kCounts).size = 0; }, Status::bad_section_table},
        // Counts.
        {"vertex_count + 1",
         [](Edit& e) { e.counts().vertex_count += 1, e.counts().render_vertex_count += 1; },
         Status::bad_section_table},
        {"vertex_count 0", [](Edit& e) { e.counts().vertex_count = 0; }, Status::bad_header},
        {"face_count 0", [](Edit& e) { e.counts().face_count = 0; }, Status::bad_header},
        {"render_vertex_count < vertex_count",
         [](Edit& e) { e.counts().render_vertex_count = e.counts().vertex_count - 1; }, Status::bad_header},
        {"dirty_face_count > face_count",
         [](Edit& e) { e.counts().dirty_face_count = e.counts().face_count + 1; }, Status::bad_header},
        {"dirty_vertex_count + 1", [](Edit& e) { e.counts().dirty_vertex_count += 1; },
         Status::bad_section_table},
        {"free_total > region_vertex_total",
         [](Edit& e) { e.counts().free_total = e.counts().region_vertex_total + 1; }, Status::bad_header},
        {"handle_count < roi_count", [](Edit& e) { e.counts().handle_count = 1; }, Status::bad_header},
        {"roi_count + 1", [](Edit& e) { e.counts().roi_count += 1; }, Status::bad_section_table},
        {"factor_nonzeros + 1", [](Edit& e) { e.counts().factor_nonzeros += 1; }, Status::bad_section_table},
        {"adjacency_total + 2^62 (size overflows to the same bytes)",
         [](Edit& e) { e.counts().adjacency_total += uint64_t(1) << 62; }, Status::bad_section_table},
        {"factor_nonzeros + 2^62 (float) / 2^61 (double): sizes overflow to the same bytes",
         [](Edit& e) { e.counts().factor_nonzeros += uint64_t(1) << (e.is_double() ? 61 : 62); },
         Status::bad_section_table},
        {"weight_total + 2^62 (float: size overflows to the same bytes)",
         [](Edit& e) { e.counts().weight_total += uint64_t(1) << 62; }, Status::bad_section_table},
        // Mesh sections.
        {"NaN rest position", [](Edit& e) { e.set_scalar(kRestPositions, 7, std::nan("")); },
         Status::bad_mesh},
        {"Inf rest position", [](Edit& e) { e.set_scalar(kRestPositions, 0, HUGE_VAL); }, Status::bad_mesh},
        {"render map index out of range",
         [](Edit& e) { e.at<uint32_t>(kRenderMap)[3] = e.counts().vertex_count; }, Status::bad_mesh},
        {"render face index out of range",
         [](Edit& e) { e.at<uint32_t>(kRenderFaces)[5] = e.counts().render_vertex_count; }, Status::bad_mesh},
        {"render face index 0xffffffff", [](Edit& e) { e.at<uint32_t>(kRenderFaces)[0] = 0xffffffffu; },
         Status::bad_mesh},
        // Handles.
        {"handle name without NUL", [](Edit& e) { std::memset(e.handle(1).name, 'x', kNameCapacity); },
         Status::bad_roi},
        {"empty handle name", [](Edit& e) { e.handle(0).name[0] = 0; }, Status::bad_roi},
        {"handle roi out of range", [](Edit& e) { e.handle(0).roi = 2; }, Status::bad_roi},
        {"handle owned by the other ROI", [](Edit& e) { e.handle(3).roi = 0; }, Status::bad_roi},
        {"handle vertex_count 0", [](Edit& e) { e.handle(2).vertex_count = 0; }, Status::bad_roi},
        {"handle vertex_begin shifted", [](Edit& e) { e.handle(1).vertex_begin += 1; }, Status::bad_roi},
        {"handle vertex_count + 1", [](Edit& e) { e.handle(3).vertex_count += 1; }, Status::bad_roi},
        {"NaN pivot", [](Edit& e) { e.handle(1).pivot[2] = std::nan(""); }, Status::bad_roi},
        {"handle reserved", [](Edit& e) { e.handle(0).reserved = 1; }, Status::bad_roi},
        {"handle vertex index out of range",
         [](Edit& e) { e.at<uint32_t>(kHandleVertices)[2] = e.counts().vertex_count; }, Status::bad_roi},
        // ROI records.
        {"ROI name without NUL", [](Edit& e) { std::memset(e.roi(0).name, 'y', kNameCapacity); },
         Status::bad_roi},
        {"ROI reserved0", [](Edit& e) { e.roi(1).reserved0 = 1; }, Status::bad_roi},
        {"ROI reserved1", [](Edit& e) { e.roi(0).reserved1 = 1; }, Status::bad_roi},
        {"ROI free_count 0", [](Edit& e) { e.roi(0).free_count = 0; }, Status::bad_roi},
        {"ROI free_count > vertex_count", [](Edit& e) { e.roi(1).free_count = e.roi(1).vertex_count + 1; },
         Status::bad_roi},
        {"ROI free_count = vertex_count (no constraint)",
         [](Edit& e) { e.roi(1).free_count = e.roi(1).vertex_count; }, Status::bad_roi},
        {"ROI vertex_count + 1", [](Edit& e) { e.roi(1).vertex_count += 1; }, Status::bad_roi},
        {"ROI region_begin shifted", [](Edit& e) { e.roi(1).region_begin += 1; }, Status::bad_roi},
        {"ROI constraint_begin shifted", [](Edit& e) { e.roi(1).constraint_begin -= 1; }, Status::bad_roi},
        {"ROI free_begin shifted", [](Edit& e) { e.roi(1).free_begin += 1; }, Status::bad_roi},
        {"ROI adjacency_begin shifted", [](Edit& e) { e.roi(1).adjacency_begin += 1; }, Status::bad_roi},
        {"ROI factor_begin shifted", [](Edit& e) { e.roi(1).factor_begin -= 1; }, Status::bad_roi},
        {"ROI weight_begin shifted", [](Edit& e) { e.roi(1).weight_begin += 2; }, Status::bad_roi},
        {"ROI handle_begin shifted", [](Edit& e) { e.roi(0).handle_begin = 1; }, Status::bad_roi},
        {"ROI handle_count 0", [](Edit& e) { e.roi(0).handle_count = 0; }, Status::bad_roi},
        {"ROI handle_count + 1", [](Edit& e) { e.roi(1).handle_count += 1; }, Status::bad_roi},
        {"ROIs swapped", [](Edit& e) { std::swap(e.roi(0), e.roi(1)); }, Status::bad_roi},
        // Region map and constraint sources.
        {"region map index out of range",
         [](Edit& e) { e.at<uint32_t>(kRegionMap)[10] = e.counts().vertex_count; }, Status::bad_roi},
        {"region map index 0xffffffff",
         [](Edit& e) { e.at<uint32_t>(kRegionMap)[e.counts().region_vertex_total - 1] = 0xffffffffu; },
         Status::bad_roi},
        {"constraint source out of range",
         [](Edit& e) { e.at<uint32_t>(kConstraintSource)[0] = e.counts().handle_count; }, Status::bad_roi},
        {"constraint source: a handle of the other ROI",
         [](Edit& e) {
           const uint32_t* src = e.at<uint32_t>(kConstraintSource);
           const size_t n = e.count<uint32_t>(kConstraintSource);
           for (size_t k = 0; k < n; ++k)  // first handle-driven vertex of ROI 0 -> handle 2 (ROI 1)
             if (src[k] != kNoHandle) {
               e.at<uint32_t>(kConstraintSource)[k] = 2;
               return;
             }
         },
         Status::bad_roi},
        // Adjacency.
        {"adjacency begin not 0", [](Edit& e) { e.at<uint32_t>(kAdjacencyBegin)[0] = 1; }, Status::bad_roi},
        {"adjacency begin decreasing",
         [](Edit& e) { std::swap(e.at<uint32_t>(kAdjacencyBegin)[3], e.at<uint32_t>(kAdjacencyBegin)[4]); },
         Status::bad_roi},
        {"adjacency begin: a free vertex without neighbours",
         [](Edit& e) { e.at<uint32_t>(kAdjacencyBegin)[2] = e.at<uint32_t>(kAdjacencyBegin)[1]; },
         Status::bad_roi},
        {"adjacency: last end too large",
         [](Edit& e) { e.at<uint32_t>(kAdjacencyBegin)[e.roi(1).free_begin + 1 + e.roi(1).free_count] += 1; },
         Status::bad_roi},
        {"adjacency index out of range (ROI-local)",
         [](Edit& e) { e.at<uint32_t>(kAdjacency)[5] = e.roi(0).vertex_count; }, Status::bad_roi},
        {"adjacency index 0xffffffff",
         [](Edit& e) { e.at<uint32_t>(kAdjacency)[e.count<uint32_t>(kAdjacency) - 1] = 0xffffffffu; },
         Status::bad_roi},
        {"adjacency self loop", [](Edit& e) { e.at<uint32_t>(kAdjacency)[0] = 0; }, Status::bad_roi},
        // Factor structure.
        {"factor column start not 0", [](Edit& e) { e.at<uint32_t>(kFactorColumns)[0] = 1; },
         Status::bad_factor},
        {"factor column starts not increasing",
         [](Edit& e) {
           uint32_t* c = e.at<uint32_t>(kFactorColumns);
           c[2] = c[1];
         },
         Status::bad_factor},
        {"factor column starts decreasing",
         [](Edit& e) {
           uint32_t* c = e.at<uint32_t>(kFactorColumns);
           c[5] = c[3];
         },
         Status::bad_factor},
        {"factor last column start too large",
         [](Edit& e) { e.at<uint32_t>(kFactorColumns)[e.count<uint32_t>(kFactorColumns) - 1] += 1; },
         Status::bad_factor},
        {"factor column start huge", [](Edit& e) { e.at<uint32_t>(kFactorColumns)[3] = 0x7fffffffu; },
         Status::bad_factor},
        {"factor diagonal row wrong",
         [](Edit& e) {
           uint32_t* c = e.at<uint32_t>(kFactorColumns);
           e.at<uint32_t>(kFactorRows)[c[4]] = 5;
         },
         Status::bad_factor},
        {"factor row index out of range (= free_count)",
         [](Edit& e) {
           uint32_t* c = e.at<uint32_t>(kFactorColumns);
           uint32_t* r = e.at<uint32_t>(kFactorRows);
           for (uint32_t k = 0; k < e.roi(0).free_count; ++k)
             if (c[k + 1] - c[k] >= 2) {
               r[c[k + 1] - 1] = e.roi(0).free_count;
               return;
             }
         },
         Status::bad_factor},
        {"factor row indices not increasing",
         [](Edit& e) {
           uint32_t* c = e.at<uint32_t>(kFactorColumns);
           uint32_t* r = e.at<uint32_t>(kFactorRows);
           for (uint32_t k = 0; k < e.roi(0).free_count; ++k)
             if (c[k + 1] - c[k] >= 3) {
               std::swap(r[c[k] + 1], r[c[k] + 2]);
               return;
             }
         },
         Status::bad_factor},
        {"factor above the diagonal (row < column)",
         [](Edit& e) {
           uint32_t* c = e.at<uint32_t>(kFactorColumns);
           uint32_t* r = e.at<uint32_t>(kFactorRows);
           for (uint32_t k = 1; k < e.roi(0).free_count; ++k)
             if (c[k + 1] - c[k] >= 2) {
               r[c[k] + 1] = k - 1;
               return;
             }
         },
         Status::bad_factor},
        {"factor zero diagonal",
         [](Edit& e) { e.set_scalar(kFactorValues, e.at<uint32_t>(kFactorColumns)[6], 0.0); },
         Status::bad_factor},
        {"factor negative diagonal",
         [](Edit& e) { e.set_scalar(kFactorValues, e.at<uint32_t>(kFactorColumns)[0], -1.0); },
         Status::bad_factor},
        {"factor NaN diagonal",
         [](Edit& e) { e.set_scalar(kFactorValues, e.at<uint32_t>(kFactorColumns)[1], std::nan("")); },
         Status::bad_factor},
        {"factor NaN off-diagonal", [](Edit& e) { e.set_scalar(kFactorValues, 1, std::nan("")); },
         Status::bad_factor},
        {"factor Inf value",
         [](Edit& e) { e.set_scalar(kFactorValues, e.count<uint32_t>(kFactorRows) - 1, -HUGE_VAL); },
         Status::bad_factor},
        // Normals: baked rest normals and the dirty sets.
        {"rest normal of length 2", [](Edit& e) { e.at<float>(kRestNormals)[0] = 2.0f; }, Status::bad_mesh},
        {"rest normal NaN", [](Edit& e) { e.at<float>(kRestNormals)[4] = std::nanf(""); }, Status::bad_mesh},
        {"dirty face out of range",
         [](Edit& e) {
           e.at<uint32_t>(kDirtyFaces)[e.counts().dirty_face_count - 1] = e.counts().face_count;
         },
         Status::bad_mesh},
        {"dirty faces not increasing",
         [](Edit& e) { std::swap(e.at<uint32_t>(kDirtyFaces)[0], e.at<uint32_t>(kDirtyFaces)[1]); },
         Status::bad_mesh},
        {"dirty face replaced by a static one", [](Edit& e) { e.at<uint32_t>(kDirtyFaces)[0] = 0; },
         Status::bad_mesh},
        {"dirty vertex out of range",
         [](Edit& e) {
           e.at<uint32_t>(kDirtyVertices)[e.counts().dirty_vertex_count - 1] = e.counts().vertex_count;
         },
         Status::bad_mesh},
        {"smallest dirty vertex replaced by its predecessor (a corner left unset)",
         [](Edit& e) { e.at<uint32_t>(kDirtyVertices)[0] -= 1; }, Status::bad_mesh},
        {"dirty static sum Inf",
         [](Edit& e) { e.at<float>(kDirtyStatic)[0] = std::numeric_limits<float>::infinity(); },
         Status::bad_mesh},
        // Weights: in [0, 1] by the maximum principle (bad_roi, as lrc.hpp documents).
        {"weight 1.5", [](Edit& e) { e.set_scalar(kWeights, 3, 1.5); }, Status::bad_roi},
        {"weight -0.5", [](Edit& e) { e.set_scalar(kWeights, 0, -0.5); }, Status::bad_roi},
        {"weight NaN", [](Edit& e) { e.set_scalar(kWeights, 9, std::nan("")); }, Status::bad_roi},
    };
    for (const Case& c : cases) {
      Edit e(bytes);
      c.edit(e);
      const std::vector<uint8_t>& m = e.seal();
      REQUIRE_MESSAGE(m != bytes, std::string(c.what));
      AssetPtr a;
      const Status s = load(m, &a);
      CHECK_MESSAGE(s == c.expect, kind(dbl) << ": " << std::string(c.what) << ": got \"" << name_of(s)
                                             << "\", expected \"" << name_of(c.expect) << "\"");
      if (s == Status::ok) CHECK_MESSAGE(pose_is_finite(a.get()), std::string(c.what));
    }
    // The unsealed checksum itself.
    Edit e(bytes);
    e.at<uint32_t>(kRegionMap)[0] ^= 1;
    CHECK(load(e.b) == Status::checksum_mismatch);
    Edit e2(bytes);
    e2.header().checksum ^= 0x80000000u;
    CHECK(load(e2.b) == Status::checksum_mismatch);
  }
}

TEST_CASE("asset load: invalid arguments") {
  const std::vector<uint8_t>& bytes = baked(false).bytes;
  Asset* a = nullptr;
  CHECK(load_asset(bytes.data(), bytes.size(), nullptr) == Status::invalid_argument);
  CHECK(load_asset(nullptr, bytes.size(), &a) == Status::invalid_argument);
  CHECK(a == nullptr);
  CHECK(load_asset(bytes.data(), 0, &a) == Status::invalid_argument);
  CHECK(load_asset_file(nullptr, &a) == Status::invalid_argument);
  CHECK(load_asset_file("/nonexistent/lrc/asset.lrc", &a) == Status::io_error);
  CHECK(a == nullptr);
  destroy_asset(nullptr);
}

// ---------------------------------------------------------------------------
// Regression tests for loader weaknesses found while hardening (docs/hardening.md,
// "Findings"): overflowing count products, which the loader's count bounds refuse,
// and finite but absurd values, which its magnitude checks refuse.

namespace {

// Allocator whose block ends exactly at a PROT_NONE guard page and is zero-filled:
// any read past the allocation faults deterministically, with or without ASan.
struct GuardedAllocator {
  static void* allocate(size_t size, size_t alignment, void*) {
    const size_t page = size_t(sysconf(_SC_PAGESIZE));
    const size_t rounded = (size + alignment - 1) / alignment * alignment;
    const size_t pages = (rounded + page - 1) / page + 1;
    uint8_t* base = static_cast<uint8_t*>(
        mmap(nullptr, pages * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
    if (base == MAP_FAILED) return nullptr;
    mprotect(base + (pages - 1) * page, page, PROT_NONE);
    return base + (pages - 1) * page - rounded;  // rounded is a multiple of 64, the page end is too
  }
  static void deallocate(void*, void*) {}  // leaked on purpose: the test runs in a child process
};

// Runs fn in a forked child; returns the child's exit code, or 128 + signal.
int in_child(const std::function<int()>& fn) {
  const pid_t pid = fork();
  if (pid == 0) {
    // The test framework's crash handlers must not run (and report) in the child.
    for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) signal(sig, SIG_DFL);
    _exit(fn());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST_CASE(
    "asset load: overflowing count products must not let validation read past the sections (corrupt: "
    "overflow)") {
  // Counts::adjacency_total = real + 2^62 makes 4 * adjacency_total wrap to the
  // real ADJI size, so (without a bound on the counts) the section-size check passes and check_roi's bound
  // `adjacency_seen + adjacency_count > c.adjacency_total` does not bound the
  // reads by the section. The last ROI then claims 2^31 adjacency entries and
  // the loader scans a.adjacency far beyond the file (zero bytes there pass the
  // `>= roi.vertex_count` test), into the guard page.
  using namespace format;
  Edit e(baked(false).bytes);
  e.counts().adjacency_total += uint64_t(1) << 62;
  const RoiRecord& last = e.roi(1);
  uint32_t* begin = e.at<uint32_t>(kAdjacencyBegin) + last.free_begin + 1;
  begin[last.free_count] = 0x7fffffffu;
  // Move ADJI to the end of the file so that nothing but the (zero) tail follows it.
  SectionEntry& adj = e.entry(kAdjacency);
  std::vector<uint8_t> moved(e.b.begin() + std::ptrdiff_t(adj.offset),
                             e.b.begin() + std::ptrdiff_t(adj.offset + adj.size));
  while (e.b.size() % kSectionAlignment) e.b.push_back(0);
  const uint64_t offset = e.b.size();
  e.b.insert(e.b.end(), moved.begin(), moved.end());
  e.entry(kAdjacency).offset = offset;
  e.header().file_size = e.b.size();
  const std::vector<uint8_t> m = e.seal();
  const int code = in_child([&] {
    Allocator guarded;
    guarded.allocate = GuardedAllocator::allocate;
    guarded.deallocate = GuardedAllocator::deallocate;
    Asset* a = nullptr;
    const Status s = load_asset(m.data(), m.size(), &a, &guarded);
    return s == Status::ok ? 1 : 0;
  });
  CHECK_MESSAGE(code == 0, "load_asset on the overflowing-count asset ended with code "
                               << code << " (>= 128: killed by signal " << code - 128
                               << ", read past its allocation)");
}

TEST_CASE("asset load: an accepted asset must pose to finite output (corrupt: magnitudes)") {
  // Finite but absurd magnitudes that once passed every check and turned the pose
  // into Inf/NaN: either rejected, or accepted and posing to finite output.
  using namespace format;
  struct Case {
    const char* what;
    bool dbl;
    std::function<void(Edit&)> edit;
  };
  const std::vector<Case> cases = {
      {"double rest position 1e300 (float copy is Inf)", true,
       [](Edit& e) { e.at<double>(kRestPositions)[4] = 1e300; }},
      {"float rest position 1e30 (normals overflow)", false,
       [](Edit& e) { e.at<float>(kRestPositions)[4] = 1e30f; }},
      {"pivot 1e300 (float asset: Inf pivot)", false, [](Edit& e) { e.handle(0).pivot[0] = 1e300; }},
      {"factor diagonal 1e-40 (denormal, 1/d = Inf)", false,
       [](Edit& e) { e.at<float>(kFactorValues)[e.at<uint32_t>(kFactorColumns)[3]] = 1e-40f; }},
      {"factor off-diagonal 1e38", false,
       [](Edit& e) { e.at<float>(kFactorValues)[e.at<uint32_t>(kFactorColumns)[3] + 1] = -1e38f; }},
  };
  for (const Case& c : cases) {
    Edit e(baked(c.dbl).bytes);
    c.edit(e);
    AssetPtr a;
    const Status s = load(e.seal(), &a);
    if (s == Status::ok)
      CHECK_MESSAGE(pose_is_finite(a.get()),
                    "accepted and poses to non-finite output: " << std::string(c.what));
    else
      MESSAGE(std::string(c.what) << ": rejected with " << name_of(s));
  }
}

// Found by fuzz_asset_load: the rest-edge table's padding scalar is sized from the
// header's scalar size before parse() checks it, so a garbage scalar size could
// reserve up to 4 GB for a 632-byte file. Whatever the header says, the one
// allocation stays within a small multiple of the file.
TEST_CASE("asset load: a garbage scalar size reserves nothing for it (corrupt: header)") {
  struct Largest {
    static void* allocate(size_t size, size_t alignment, void* user) {
      size_t& largest = *static_cast<size_t*>(user);
      largest = std::max(largest, size);
      return size > (size_t(64) << 20)
                 ? nullptr
                 : std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
    }
    static void deallocate(void* p, void*) { std::free(p); }
  };
  for (bool dbl : {false, true}) {
    CAPTURE(kind(dbl));
    for (uint32_t scalar : {0u, 1u, 12u, 0x7fffffffu, 0xffffffffu}) {
      CAPTURE(scalar);
      Edit e(baked(dbl).bytes);
      e.header().scalar_size = scalar;
      e.seal();
      size_t largest = 0;
      Allocator counting;
      counting.allocate = Largest::allocate;
      counting.deallocate = Largest::deallocate;
      counting.user = &largest;
      Asset* a = nullptr;
      CHECK(load_asset(e.b.data(), e.b.size(), &a, &counting) == Status::bad_header);
      CHECK(a == nullptr);
      CHECK(largest < 4 * e.b.size() + 4096);
    }
  }
}

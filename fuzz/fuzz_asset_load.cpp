// libFuzzer target: load_asset() on arbitrary bytes; an accepted asset must pose.
// Each input is tried twice: as given (exercises the header checks and the
// checksum) and "resealed" — file_size set to the input size and the checksum
// recomputed — so that mutations reach the structural checks behind the checksum.
#include "lrc/format.hpp"
#include "lrc/lrc.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

void pose(const lrc::Asset* a, const uint8_t* data, size_t size) {
  using namespace lrc;
  const size_t ws_size = pose_workspace_size(a);
  void* ws = std::aligned_alloc(kWorkspaceAlignment, ws_size + 64);
  std::vector<float> out(6 * size_t(asset_render_vertex_count(a)) + 6);
  std::vector<HandleTransform> handles(asset_handle_count(a));
  const float axis[3] = {0.3f, 1.0f, 0.2f}, t[3] = {0.1f, 0.0f, -0.05f};
  for (size_t k = 0; k < handles.size(); ++k)  // vary the angle with the input
    handles[k] = transform_axis_angle(axis, 0.1f + float(data[k % size]) / 64.0f, 1.0f, t);
  PoseJob job;
  job.asset = a;
  job.handles = handles.data();
  job.handle_count = handles.size();
  job.workspace = ws;
  job.workspace_size = ws_size;
  job.output.positions = out.data();
  job.output.position_stride = 6 * sizeof(float);
  job.output.normals = out.data() + 3;
  job.output.normal_stride = 6 * sizeof(float);
  job.output.vertex_count = asset_render_vertex_count(a);
  if (job.run() != Status::ok) std::abort();  // a valid job on an accepted asset must run
  job.blend = Blend::rotation;
  if (job.run() != Status::ok) std::abort();
  std::free(ws);
}

void try_load(const uint8_t* data, size_t size) {
  lrc::Asset* a = nullptr;
  const lrc::Status s = lrc::load_asset(data, size, &a);
  if ((s == lrc::Status::ok) != (a != nullptr)) std::abort();
  if (!a) return;
  pose(a, data, size);
  lrc::destroy_asset(a);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Exact-size heap copy so ASan flags any read past the input.
  std::vector<uint8_t> copy(data, data + size);
  try_load(size ? copy.data() : nullptr, size);
  if (size >= sizeof(lrc::format::Header)) {
    lrc::format::Header h;
    std::memcpy(&h, copy.data(), sizeof h);
    h.file_size = size;
    h.checksum = lrc::format::crc32(copy.data() + sizeof h, size - sizeof h);
    std::memcpy(copy.data(), &h, sizeof h);
    try_load(copy.data(), size);
  }
  return 0;
}

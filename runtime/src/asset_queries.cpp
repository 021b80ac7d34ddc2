#include "asset_impl.hpp"

#include <cstring>

namespace lrc {

uint32_t asset_vertex_count(const Asset* a) { return a ? a->counts->vertex_count : 0; }
uint32_t asset_render_vertex_count(const Asset* a) { return a ? a->counts->render_vertex_count : 0; }
uint32_t asset_face_count(const Asset* a) { return a ? a->counts->face_count : 0; }
uint32_t asset_roi_count(const Asset* a) { return a ? a->counts->roi_count : 0; }
uint32_t asset_handle_count(const Asset* a) { return a ? a->counts->handle_count : 0; }
bool asset_is_double(const Asset* a) { return a && a->is_double; }
bool asset_has_edge_weights(const Asset* a) { return a && a->edge_weights; }
bool asset_has_bind_pose(const Asset* a) { return a && a->bind_positions; }
const uint32_t* asset_render_indices(const Asset* a) { return a ? a->render_faces : nullptr; }
const uint32_t* asset_render_to_vertex(const Asset* a) { return a ? a->render_map : nullptr; }
const float* asset_rest_positions(const Asset* a) { return a ? a->rest_positions_f32 : nullptr; }
uint32_t asset_uv_set_count(const Asset* a) { return a ? a->uv_set_count : 0; }
const float* asset_render_uvs(const Asset* a, uint32_t set) {
  return a && set < a->uv_set_count ? a->render_uvs + 2 * size_t(a->counts->render_vertex_count) * set
                                    : nullptr;
}
bool asset_has_tangents(const Asset* a) { return a && a->rest_tangents; }
const float* asset_rest_tangents(const Asset* a) { return a ? a->rest_tangents : nullptr; }
const uint32_t* asset_normal_groups(const Asset* a) { return a ? a->normal_group : nullptr; }

bool asset_input_digest(const Asset* a, uint64_t* digest, uint64_t* settings_digest) {
  if (!a || !a->inputs_header) return false;
  if (digest) *digest = a->inputs_header->digest;
  if (settings_digest) *settings_digest = a->inputs_header->settings_digest;
  return true;
}

uint32_t asset_input_count(const Asset* a) {
  return a && a->inputs_header ? a->inputs_header->input_count : 0;
}

Status asset_input_info(const Asset* a, uint32_t input, InputInfo* out) {
  if (!out || input >= asset_input_count(a)) return Status::invalid_argument;
  const format::InputRecord& r = a->inputs[input];
  *out = {r.name, r.role, r.size, r.digest};
  return Status::ok;
}

Status asset_roi_info(const Asset* a, uint32_t roi, RoiInfo* out) {
  if (!a || !out || roi >= a->counts->roi_count) return Status::invalid_argument;
  const format::RoiRecord& r = a->rois[roi];
  out->name = r.name;
  out->vertex_count = r.vertex_count;
  out->free_count = r.free_count;
  out->handle_begin = r.handle_begin;
  out->handle_count = r.handle_count;
  out->factor_nonzeros = a->factor_columns[r.free_begin + roi + r.free_count];
  return Status::ok;
}

Status asset_handle_info(const Asset* a, uint32_t handle, HandleInfo* out) {
  if (!a || !out || handle >= a->counts->handle_count) return Status::invalid_argument;
  const format::HandleRecord& h = a->handles[handle];
  out->name = h.name;
  out->roi = h.roi;
  out->vertex_count = h.vertex_count;
  for (int k = 0; k < 3; ++k) out->pivot[k] = static_cast<float>(h.pivot[k]);
  out->vertices = a->handle_vertices + h.vertex_begin;
  return Status::ok;
}

int32_t find_handle(const Asset* a, const char* path) {
  if (!a || !path) return -1;
  const char* slash = std::strchr(path, '/');
  if (!slash) return -1;
  const size_t roi_length = size_t(slash - path);
  for (uint32_t h = 0; h < a->counts->handle_count; ++h) {
    const char* roi_name = a->rois[a->handles[h].roi].name;
    if (std::strlen(roi_name) == roi_length && std::strncmp(roi_name, path, roi_length) == 0 &&
        std::strcmp(a->handles[h].name, slash + 1) == 0)
      return int32_t(h);
  }
  return -1;
}

}  // namespace lrc

// The C interface (lrc/lrc.h): a thin, allocation-free shim over lrc.hpp.
// Types are converted field by field, except the opaque asset handle and the
// handle-transform array, which has the C++ struct's exact layout (fixed-width
// fields, checked below) and is passed through. The static_asserts below pin the C enums and structs to the
// C++ ones so the two headers cannot drift apart silently.
#include "lrc/lrc.h"
#include "lrc/animation.hpp"
#include "lrc/lrc.hpp"

#include <cstddef>
#include <cstring>
#include <type_traits>

namespace {

using lrc::Status;

#define LRC_SAME_STATUS(c, cpp) static_assert(int(c) == int(Status::cpp), "lrc_status != lrc::Status: " #cpp)
LRC_SAME_STATUS(LRC_STATUS_OK, ok);
LRC_SAME_STATUS(LRC_STATUS_INVALID_ARGUMENT, invalid_argument);
LRC_SAME_STATUS(LRC_STATUS_OUT_OF_MEMORY, out_of_memory);
LRC_SAME_STATUS(LRC_STATUS_IO_ERROR, io_error);
LRC_SAME_STATUS(LRC_STATUS_TRUNCATED, truncated);
LRC_SAME_STATUS(LRC_STATUS_BAD_MAGIC, bad_magic);
LRC_SAME_STATUS(LRC_STATUS_UNSUPPORTED_VERSION, unsupported_version);
LRC_SAME_STATUS(LRC_STATUS_BAD_BYTE_ORDER, bad_byte_order);
LRC_SAME_STATUS(LRC_STATUS_BAD_HEADER, bad_header);
LRC_SAME_STATUS(LRC_STATUS_BAD_SECTION_TABLE, bad_section_table);
LRC_SAME_STATUS(LRC_STATUS_CHECKSUM_MISMATCH, checksum_mismatch);
LRC_SAME_STATUS(LRC_STATUS_BAD_MESH, bad_mesh);
LRC_SAME_STATUS(LRC_STATUS_BAD_ROI, bad_roi);
LRC_SAME_STATUS(LRC_STATUS_BAD_FACTOR, bad_factor);
LRC_SAME_STATUS(LRC_STATUS_WORKSPACE_TOO_SMALL, workspace_too_small);
LRC_SAME_STATUS(LRC_STATUS_OUTPUT_TOO_SMALL, output_too_small);
LRC_SAME_STATUS(LRC_STATUS_BAD_TRANSFORM, bad_transform);
LRC_SAME_STATUS(LRC_STATUS_UNSTABLE_SOLVE, unstable_solve);
LRC_SAME_STATUS(LRC_STATUS_BAD_SKELETON, bad_skeleton);
#undef LRC_SAME_STATUS
// unstable_solve is the last lrc::Status; a new one is appended (never inserted) here and in lrc.h.
static_assert(sizeof(lrc_status) == sizeof(Status), "lrc_status must be 32-bit like lrc::Status");

static_assert(int(LRC_BLEND_LINEAR) == int(lrc::Blend::linear) &&
                  int(LRC_BLEND_ROTATION) == int(lrc::Blend::rotation),
              "lrc_blend != lrc::Blend");
static_assert(int(LRC_NORMALIZE_AUTOMATIC) == int(lrc::Normalize::automatic) &&
                  int(LRC_NORMALIZE_NEVER) == int(lrc::Normalize::never) &&
                  int(LRC_NORMALIZE_ALWAYS) == int(lrc::Normalize::always),
              "lrc_normalize != lrc::Normalize");
static_assert(sizeof(lrc_blend) == 4 && sizeof(lrc_normalize) == 4, "C enums are 32-bit on supported ABIs");
static_assert(LRC_FORMAT_VERSION == lrc::kFormatVersion, "LRC_FORMAT_VERSION != lrc::kFormatVersion");
static_assert(LRC_WORKSPACE_ALIGNMENT == lrc::kWorkspaceAlignment,
              "LRC_WORKSPACE_ALIGNMENT != lrc::kWorkspaceAlignment");

#define LRC_SAME_FIELD(c, cpp, field)                                                                     \
  static_assert(offsetof(c, field) == offsetof(cpp, field) &&                                             \
                    sizeof(static_cast<c*>(nullptr)->field) == sizeof(static_cast<cpp*>(nullptr)->field), \
                #c "." #field " differs from " #cpp)
static_assert(std::is_standard_layout_v<lrc_handle_transform> &&
                  std::is_standard_layout_v<lrc::HandleTransform> &&
                  std::is_trivially_copyable_v<lrc::HandleTransform>,
              "lrc_handle_transform is passed to PoseJob as lrc::HandleTransform");
static_assert(sizeof(lrc_handle_transform) == sizeof(lrc::HandleTransform), "lrc_handle_transform size");
static_assert(alignof(lrc_handle_transform) == alignof(lrc::HandleTransform),
              "lrc_handle_transform alignment");
LRC_SAME_FIELD(lrc_handle_transform, lrc::HandleTransform, linear);
LRC_SAME_FIELD(lrc_handle_transform, lrc::HandleTransform, translation);
LRC_SAME_FIELD(lrc_handle_transform, lrc::HandleTransform, rotation_vector);
LRC_SAME_FIELD(lrc_handle_transform, lrc::HandleTransform, scale);
LRC_SAME_FIELD(lrc_handle_transform, lrc::HandleTransform, has_rotation_vector);
LRC_SAME_FIELD(lrc_handle_transform, lrc::HandleTransform, position_only);
static_assert(LRC_MAX_ITERATIONS == lrc::kMaxIterations &&
                  LRC_RECOMMENDED_ITERATIONS == lrc::kRecommendedIterations,
              "LRC_*_ITERATIONS != lrc::k*Iterations");
static_assert(LRC_RECOMMENDED_TOLERANCE == lrc::kRecommendedTolerance &&
                  LRC_CONVERGE_ITERATION_CAP == lrc::kConvergeIterationCap,
              "LRC_RECOMMENDED_TOLERANCE / LRC_CONVERGE_ITERATION_CAP differ from lrc::");
static_assert(LRC_MAX_ACCELERATION == lrc::kMaxAcceleration &&
                  LRC_RECOMMENDED_ACCELERATION == lrc::kRecommendedAcceleration,
              "LRC_*_ACCELERATION != lrc::k*Acceleration");

static_assert(sizeof(lrc_vertex_output) == sizeof(lrc::VertexOutput), "lrc_vertex_output size");
LRC_SAME_FIELD(lrc_vertex_output, lrc::VertexOutput, positions);
LRC_SAME_FIELD(lrc_vertex_output, lrc::VertexOutput, position_stride);
LRC_SAME_FIELD(lrc_vertex_output, lrc::VertexOutput, normals);
LRC_SAME_FIELD(lrc_vertex_output, lrc::VertexOutput, normal_stride);
LRC_SAME_FIELD(lrc_vertex_output, lrc::VertexOutput, vertex_count);
LRC_SAME_FIELD(lrc_vertex_output, lrc::VertexOutput, tangents);
LRC_SAME_FIELD(lrc_vertex_output, lrc::VertexOutput, tangent_stride);

static_assert(sizeof(lrc_roi_info) == sizeof(lrc::RoiInfo), "lrc_roi_info size");
LRC_SAME_FIELD(lrc_roi_info, lrc::RoiInfo, name);
LRC_SAME_FIELD(lrc_roi_info, lrc::RoiInfo, factor_nonzeros);
static_assert(sizeof(lrc_handle_info) == sizeof(lrc::HandleInfo), "lrc_handle_info size");
LRC_SAME_FIELD(lrc_handle_info, lrc::HandleInfo, pivot);
LRC_SAME_FIELD(lrc_handle_info, lrc::HandleInfo, vertices);
static_assert(sizeof(lrc_allocator) == sizeof(lrc::Allocator), "lrc_allocator size");
static_assert(sizeof(lrc_joint_local) == sizeof(lrc::JointLocal), "lrc_joint_local size");
LRC_SAME_FIELD(lrc_joint_local, lrc::JointLocal, rotation);
LRC_SAME_FIELD(lrc_joint_local, lrc::JointLocal, scale);
static_assert(sizeof(lrc_joint_twist) == sizeof(lrc::JointTwist), "lrc_joint_twist size");
LRC_SAME_FIELD(lrc_joint_twist, lrc::JointTwist, frame);
LRC_SAME_FIELD(lrc_joint_twist, lrc::JointTwist, inverse);
LRC_SAME_FIELD(lrc_joint_twist, lrc::JointTwist, angle);
static_assert(sizeof(lrc_joint_info) == sizeof(lrc::JointInfo), "lrc_joint_info size");
LRC_SAME_FIELD(lrc_joint_info, lrc::JointInfo, handle);
LRC_SAME_FIELD(lrc_joint_info, lrc::JointInfo, rest);
LRC_SAME_FIELD(lrc_joint_info, lrc::JointInfo, inverse_bind);
LRC_SAME_FIELD(lrc_joint_info, lrc::JointInfo, rest_world);
static_assert(sizeof(lrc_animation_info) == sizeof(lrc::AnimationInfo), "lrc_animation_info size");
LRC_SAME_FIELD(lrc_animation_info, lrc::AnimationInfo, duration);
LRC_SAME_FIELD(lrc_animation_info, lrc::AnimationInfo, channel_count);
#undef LRC_SAME_FIELD

lrc_status to_c(Status s) { return static_cast<lrc_status>(s); }
const lrc::Asset* from_c(const lrc_asset* a) { return reinterpret_cast<const lrc::Asset*>(a); }

// Same layout, field for field (the static_asserts above), both fixed-width.
lrc_handle_transform to_c(const lrc::HandleTransform& h) {
  lrc_handle_transform c;
  std::memcpy(&c, &h, sizeof c);
  return c;
}

}  // namespace

extern "C" {

const char* lrc_status_message(lrc_status status) { return lrc::status_message(static_cast<Status>(status)); }

lrc_status lrc_load_asset(const void* data, size_t size, lrc_asset** out, const lrc_allocator* allocator) {
  lrc::Allocator a;
  if (allocator) {
    a.allocate = allocator->allocate;
    a.deallocate = allocator->deallocate;
    a.user = allocator->user;
  }
  lrc::Asset* asset = nullptr;
  const Status s = lrc::load_asset(data, size, out ? &asset : nullptr, allocator ? &a : nullptr);
  if (out) *out = reinterpret_cast<lrc_asset*>(asset);
  return to_c(s);
}

lrc_status lrc_load_asset_file(const char* path, lrc_asset** out, const lrc_allocator* allocator) {
  lrc::Allocator a;
  if (allocator) {
    a.allocate = allocator->allocate;
    a.deallocate = allocator->deallocate;
    a.user = allocator->user;
  }
  lrc::Asset* asset = nullptr;
  const Status s = lrc::load_asset_file(path, out ? &asset : nullptr, allocator ? &a : nullptr);
  if (out) *out = reinterpret_cast<lrc_asset*>(asset);
  return to_c(s);
}

void lrc_destroy_asset(lrc_asset* asset) { lrc::destroy_asset(reinterpret_cast<lrc::Asset*>(asset)); }

uint32_t lrc_asset_vertex_count(const lrc_asset* a) { return lrc::asset_vertex_count(from_c(a)); }
uint32_t lrc_asset_render_vertex_count(const lrc_asset* a) {
  return lrc::asset_render_vertex_count(from_c(a));
}
uint32_t lrc_asset_face_count(const lrc_asset* a) { return lrc::asset_face_count(from_c(a)); }
uint32_t lrc_asset_roi_count(const lrc_asset* a) { return lrc::asset_roi_count(from_c(a)); }
uint32_t lrc_asset_handle_count(const lrc_asset* a) { return lrc::asset_handle_count(from_c(a)); }
int lrc_asset_is_double(const lrc_asset* a) { return lrc::asset_is_double(from_c(a)) ? 1 : 0; }
int lrc_asset_has_edge_weights(const lrc_asset* a) { return lrc::asset_has_edge_weights(from_c(a)) ? 1 : 0; }
int lrc_asset_has_bind_pose(const lrc_asset* a) { return lrc::asset_has_bind_pose(from_c(a)) ? 1 : 0; }
const uint32_t* lrc_asset_render_indices(const lrc_asset* a) { return lrc::asset_render_indices(from_c(a)); }
const uint32_t* lrc_asset_render_to_vertex(const lrc_asset* a) {
  return lrc::asset_render_to_vertex(from_c(a));
}
const float* lrc_asset_rest_positions(const lrc_asset* a) { return lrc::asset_rest_positions(from_c(a)); }
uint32_t lrc_asset_uv_set_count(const lrc_asset* a) { return lrc::asset_uv_set_count(from_c(a)); }
const float* lrc_asset_render_uvs(const lrc_asset* a, uint32_t set) {
  return lrc::asset_render_uvs(from_c(a), set);
}
int lrc_asset_has_tangents(const lrc_asset* a) { return lrc::asset_has_tangents(from_c(a)) ? 1 : 0; }
const float* lrc_asset_rest_tangents(const lrc_asset* a) { return lrc::asset_rest_tangents(from_c(a)); }
const uint32_t* lrc_asset_normal_groups(const lrc_asset* a) { return lrc::asset_normal_groups(from_c(a)); }

lrc_status lrc_asset_roi_info(const lrc_asset* a, uint32_t roi, lrc_roi_info* out) {
  lrc::RoiInfo info{};
  const Status s = lrc::asset_roi_info(from_c(a), roi, out ? &info : nullptr);
  if (s == Status::ok) {
    out->name = info.name;
    out->vertex_count = info.vertex_count;
    out->free_count = info.free_count;
    out->handle_begin = info.handle_begin;
    out->handle_count = info.handle_count;
    out->factor_nonzeros = info.factor_nonzeros;
  }
  return to_c(s);
}

lrc_status lrc_asset_handle_info(const lrc_asset* a, uint32_t handle, lrc_handle_info* out) {
  lrc::HandleInfo info{};
  const Status s = lrc::asset_handle_info(from_c(a), handle, out ? &info : nullptr);
  if (s == Status::ok) {
    out->name = info.name;
    out->roi = info.roi;
    out->vertex_count = info.vertex_count;
    for (int k = 0; k < 3; ++k) out->pivot[k] = info.pivot[k];
    out->vertices = info.vertices;
  }
  return to_c(s);
}

int lrc_asset_input_digest(const lrc_asset* a, uint64_t* digest, uint64_t* settings_digest) {
  return lrc::asset_input_digest(from_c(a), digest, settings_digest) ? 1 : 0;
}
uint32_t lrc_asset_input_count(const lrc_asset* a) { return lrc::asset_input_count(from_c(a)); }
lrc_status lrc_asset_input_info(const lrc_asset* a, uint32_t input, lrc_input_info* out) {
  lrc::InputInfo info{};
  const Status s = lrc::asset_input_info(from_c(a), input, out ? &info : nullptr);
  if (s == Status::ok) {
    out->name = info.name;
    out->role = info.role;
    out->size = info.size;
    out->digest = info.digest;
  }
  return to_c(s);
}

int32_t lrc_find_handle(const lrc_asset* a, const char* roi_slash_handle) {
  return lrc::find_handle(from_c(a), roi_slash_handle);
}

lrc_handle_transform lrc_transform_identity(void) { return to_c(lrc::transform_identity()); }
lrc_handle_transform lrc_transform_axis_angle(const float axis[3], float angle_radians, float scale,
                                              const float translation[3]) {
  return to_c(lrc::transform_axis_angle(axis, angle_radians, scale, translation));
}
lrc_handle_transform lrc_transform_quaternion(const float q[4], float scale, const float translation[3]) {
  return to_c(lrc::transform_quaternion(q, scale, translation));
}
lrc_handle_transform lrc_transform_matrix(const float linear[9], const float translation[3]) {
  return to_c(lrc::transform_matrix(linear, translation));
}

size_t lrc_pose_workspace_size(const lrc_asset* a) { return lrc::pose_workspace_size(from_c(a)); }
size_t lrc_pose_workspace_size_accelerated(const lrc_asset* a, uint32_t acceleration) {
  return lrc::pose_workspace_size(from_c(a), acceleration);
}

// The C job as a PoseJob; false when an enum holds a value that names no mode.
// The C vertex output as the C++ one (every field, tangents included).
static lrc::VertexOutput to_output(const lrc_vertex_output& c) {
  lrc::VertexOutput out;
  out.positions = c.positions;
  out.position_stride = c.position_stride;
  out.normals = c.normals;
  out.normal_stride = c.normal_stride;
  out.vertex_count = c.vertex_count;
  out.tangents = c.tangents;
  out.tangent_stride = c.tangent_stride;
  return out;
}

static bool to_job(const lrc_pose_job* c, lrc::PoseJob* job) {
  if (!c || !c->asset) return false;
  // The C enums may hold any 32-bit pattern: read them as integers and convert
  // only values that name a mode (converting another one to the C enum type is UB).
  uint32_t blend = 0, normalize = 0;
  std::memcpy(&blend, &c->blend, sizeof blend);
  std::memcpy(&normalize, &c->normalize, sizeof normalize);
  if (blend > uint32_t(LRC_BLEND_ROTATION) || normalize > uint32_t(LRC_NORMALIZE_ALWAYS)) return false;
  job->asset = from_c(c->asset);
  // The handle array is passed through: lrc_handle_transform and lrc::HandleTransform
  // are the same standard-layout struct (checked above); PoseJob validates every field.
  job->handles = reinterpret_cast<const lrc::HandleTransform*>(c->handles);
  job->handle_count = c->handle_count;
  job->blend = static_cast<lrc::Blend>(blend);
  job->normalize = static_cast<lrc::Normalize>(normalize);
  job->workspace = c->workspace;
  job->workspace_size = c->workspace_size;
  job->output = to_output(c->output);
  job->iterations = c->iterations;
  job->tolerance = c->tolerance;
  job->warm_start = c->warm_start;
  job->acceleration = c->acceleration;
  job->twists = reinterpret_cast<const lrc::JointTwist*>(c->twists);  // the same layout (checked above)
  job->twist_count = c->twist_count;
  return true;
}

// From lrc::PoseJob's own defaults, so the two cannot drift apart.
lrc_pose_job lrc_pose_job_default(void) {
  const lrc::PoseJob d;
  lrc_pose_job c;
  std::memset(&c, 0, sizeof c);  // the pointers null, and no indeterminate padding
  c.handle_count = d.handle_count;
  c.blend = static_cast<lrc_blend>(d.blend);
  c.normalize = static_cast<lrc_normalize>(d.normalize);
  c.workspace_size = d.workspace_size;
  c.output.position_stride = d.output.position_stride;
  c.output.normal_stride = d.output.normal_stride;
  c.output.vertex_count = d.output.vertex_count;
  c.output.tangent_stride = d.output.tangent_stride;
  c.iterations = d.iterations;
  c.tolerance = d.tolerance;
  c.warm_start = d.warm_start;
  c.acceleration = d.acceleration;
  c.twist_count = d.twist_count;
  return c;
}

uint32_t lrc_pose_iterations_used(const lrc_pose_job* c, uint32_t roi) {
  lrc::PoseJob job;
  return to_job(c, &job) ? job.iterations_used(roi) : 0;
}

lrc_status lrc_pose(const lrc_pose_job* c) {
  lrc::PoseJob job;
  return to_job(c, &job) ? to_c(job.run()) : LRC_STATUS_INVALID_ARGUMENT;
}
lrc_status lrc_pose_begin(const lrc_pose_job* c) {
  lrc::PoseJob job;
  return to_job(c, &job) ? to_c(job.begin()) : LRC_STATUS_INVALID_ARGUMENT;
}
lrc_status lrc_pose_solve_roi(const lrc_pose_job* c, uint32_t roi) {
  lrc::PoseJob job;
  return to_job(c, &job) ? to_c(job.solve_roi(roi)) : LRC_STATUS_INVALID_ARGUMENT;
}
lrc_status lrc_pose_finish(const lrc_pose_job* c) {
  lrc::PoseJob job;
  return to_job(c, &job) ? to_c(job.finish()) : LRC_STATUS_INVALID_ARGUMENT;
}
lrc_status lrc_pose_solve_roi_batch(const lrc_pose_job* c, uint32_t count, uint32_t roi) {
  if (count && !c) return LRC_STATUS_INVALID_ARGUMENT;
  lrc_status first = LRC_STATUS_OK;
  for (uint32_t base = 0; base < count; base += 8) {  // the runtime's batch width: no allocation
    lrc::PoseJob jobs[8];
    uint32_t n = 0;
    for (uint32_t i = base; i < count && i < base + 8; ++i)
      if (to_job(c + i, &jobs[n]))
        ++n;
      else if (first == LRC_STATUS_OK)
        first = LRC_STATUS_INVALID_ARGUMENT;
    const lrc_status s = to_c(lrc::PoseJob::solve_roi_batch(jobs, n, roi));
    if (first == LRC_STATUS_OK) first = s;
  }
  return first;
}

uint32_t lrc_asset_joint_count(const lrc_asset* a) { return lrc::asset_joint_count(from_c(a)); }
int32_t lrc_find_joint(const lrc_asset* a, const char* name) { return lrc::find_joint(from_c(a), name); }

// The joint structs have the same layout as the C++ ones (checked above): passed through.
lrc_status lrc_asset_joint_info(const lrc_asset* a, uint32_t joint, lrc_joint_info* out) {
  return to_c(lrc::asset_joint_info(from_c(a), joint, reinterpret_cast<lrc::JointInfo*>(out)));
}
lrc_status lrc_joint_rest_locals(const lrc_asset* a, lrc_joint_local* out, size_t count) {
  return to_c(lrc::joint_rest_locals(from_c(a), reinterpret_cast<lrc::JointLocal*>(out), count));
}
lrc_status lrc_joint_world_matrices(const lrc_asset* a, const lrc_joint_local* locals, size_t joint_count,
                                    float* world_out) {
  return to_c(lrc::joint_world_matrices(from_c(a), reinterpret_cast<const lrc::JointLocal*>(locals),
                                        joint_count, world_out));
}
lrc_status lrc_handle_transforms_from_joint_worlds(const lrc_asset* a, const float* worlds,
                                                   size_t joint_count, lrc_handle_transform* handles,
                                                   size_t handle_count) {
  return to_c(lrc::handle_transforms_from_joint_worlds(
      from_c(a), worlds, joint_count, reinterpret_cast<lrc::HandleTransform*>(handles), handle_count));
}
lrc_status lrc_handle_transforms_from_joints(const lrc_asset* a, const lrc_joint_local* locals,
                                             size_t joint_count, float* world_out,
                                             float* rotation_vectors_out, lrc_handle_transform* handles,
                                             size_t handle_count) {
  return to_c(lrc::handle_transforms_from_joints(
      from_c(a), reinterpret_cast<const lrc::JointLocal*>(locals), joint_count, world_out,
      rotation_vectors_out, reinterpret_cast<lrc::HandleTransform*>(handles), handle_count));
}
lrc_status lrc_handle_transforms_from_joints_unwrap(const lrc_asset* a, const lrc_joint_local* locals,
                                                    size_t joint_count, float* world_out,
                                                    float* rotation_vectors_out,
                                                    lrc_handle_transform* handles, size_t handle_count,
                                                    float* unwrap) {
  return to_c(lrc::handle_transforms_from_joints(
      from_c(a), reinterpret_cast<const lrc::JointLocal*>(locals), joint_count, world_out,
      rotation_vectors_out, reinterpret_cast<lrc::HandleTransform*>(handles), handle_count, unwrap));
}
int lrc_asset_has_twist(const lrc_asset* a) { return lrc::asset_has_twist(from_c(a)) ? 1 : 0; }
lrc_status lrc_handle_transforms_and_twists_from_joints(const lrc_asset* a, const lrc_joint_local* locals,
                                                        size_t joint_count, float* world_out,
                                                        float* rotation_vectors_out,
                                                        lrc_handle_transform* handles, size_t handle_count,
                                                        lrc_joint_twist* twists_out, size_t twist_count,
                                                        float* unwrap) {
  return to_c(lrc::handle_transforms_and_twists_from_joints(
      from_c(a), reinterpret_cast<const lrc::JointLocal*>(locals), joint_count, world_out,
      rotation_vectors_out, reinterpret_cast<lrc::HandleTransform*>(handles), handle_count,
      reinterpret_cast<lrc::JointTwist*>(twists_out), twist_count, unwrap));
}
uint32_t lrc_asset_animation_count(const lrc_asset* a) { return lrc::asset_animation_count(from_c(a)); }
lrc_status lrc_asset_animation_info(const lrc_asset* a, uint32_t clip, lrc_animation_info* out) {
  return to_c(lrc::asset_animation_info(from_c(a), clip, reinterpret_cast<lrc::AnimationInfo*>(out)));
}
int32_t lrc_find_animation(const lrc_asset* a, const char* name) {
  return lrc::find_animation(from_c(a), name);
}
lrc_status lrc_sample_animation(const lrc_asset* a, uint32_t clip, float time, lrc_joint_local* locals,
                                size_t joint_count) {
  return to_c(
      lrc::sample_animation(from_c(a), clip, time, reinterpret_cast<lrc::JointLocal*>(locals), joint_count));
}
size_t lrc_skin_workspace_size(const lrc_asset* a) { return lrc::skin_workspace_size(from_c(a)); }
lrc_status lrc_skin_linear_blend(const lrc_asset* a, const float* worlds, size_t joint_count, void* workspace,
                                 size_t workspace_size, const lrc_vertex_output* output) {
  if (!output) return LRC_STATUS_INVALID_ARGUMENT;
  return to_c(
      lrc::skin_linear_blend(from_c(a), worlds, joint_count, workspace, workspace_size, to_output(*output)));
}
lrc_status lrc_skin_dual_quaternion(const lrc_asset* a, const float* worlds, size_t joint_count,
                                    void* workspace, size_t workspace_size, const lrc_vertex_output* output) {
  if (!output) return LRC_STATUS_INVALID_ARGUMENT;
  return to_c(lrc::skin_dual_quaternion(from_c(a), worlds, joint_count, workspace, workspace_size,
                                        to_output(*output)));
}

}  // extern "C"

extern "C" {

uint32_t lrc_version(void) { return lrc::version(); }
const char* lrc_version_string(void) { return lrc::version_string(); }

}  // extern "C"

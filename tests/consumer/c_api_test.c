/* The C interface from pure C99: load, query, pose, and the documented failure
 * statuses. Usage: lrc_c_api_test ASSET.lrc. Last line: "N passed, M failed". */
#include "lrc/lrc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int passed = 0, failed = 0;

static void check(int ok, const char* what, int line) {
  if (ok) {
    ++passed;
  } else {
    ++failed;
    printf("FAILED (line %d): %s\n", line, what);
  }
}
#define CHECK(cond) check((cond) != 0, #cond, __LINE__)
#define CHECK_STATUS(expr, expected)                                                                         \
  do {                                                                                                       \
    lrc_status got_ = (expr);                                                                                \
    if (got_ != (expected))                                                                                  \
      printf("  %s -> %d (%s), expected %d\n", #expr, (int)got_, lrc_status_message(got_), (int)(expected)); \
    check(got_ == (expected), #expr " == " #expected, __LINE__);                                             \
  } while (0)

/* A counting allocator with manual alignment (C99 has no aligned_alloc). */
static long live_blocks = 0, total_allocations = 0;
static void* test_allocate(size_t size, size_t alignment, void* user) {
  unsigned char* raw;
  size_t address;
  (void)user;
  raw = (unsigned char*)malloc(size + alignment + sizeof(void*));
  if (!raw) return NULL;
  address = ((size_t)(raw + sizeof(void*)) + alignment - 1) / alignment * alignment;
  ((void**)address)[-1] = raw;
  ++live_blocks;
  ++total_allocations;
  return (void*)address;
}
static void test_deallocate(void* pointer, void* user) {
  (void)user;
  if (!pointer) return;
  --live_blocks;
  free(((void**)pointer)[-1]);
}
static void* failing_allocate(size_t size, size_t alignment, void* user) {
  (void)size, (void)alignment, (void)user;
  return NULL;
}

static unsigned char* read_file(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  unsigned char* bytes = NULL;
  long length;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (length = ftell(f)) > 0 && fseek(f, 0, SEEK_SET) == 0) {
    bytes = (unsigned char*)malloc((size_t)length);
    if (bytes && fread(bytes, 1, (size_t)length, f) != (size_t)length) {
      free(bytes);
      bytes = NULL;
    }
    *size = (size_t)length;
  }
  fclose(f);
  return bytes;
}

static int all_finite(const float* v, size_t n) {
  size_t k;
  for (k = 0; k < n; ++k)
    if (!(v[k] == v[k]) || fabsf(v[k]) > 1e30f) return 0;
  return 1;
}

int main(int argc, char** argv) {
  const char* path;
  unsigned char *bytes, *workspace_block;
  size_t size = 0, workspace_size, k;
  lrc_asset *asset = NULL, *from_memory = NULL;
  lrc_allocator allocator;
  uint32_t vertices, render_vertices, faces, rois, handles, r, h;
  lrc_handle_transform* transforms;
  float *positions, *normals;
  void* workspace;
  lrc_pose_job job;
  lrc_status s;

  if (argc != 2) {
    fprintf(stderr, "usage: %s ASSET.lrc\n", argv[0]);
    return 2;
  }
  path = argv[1];

  /* The release version: the packed number and the string agree, and match the
   * installed package's version when the build says which (find_package consumer). */
  {
    char text[32];
    const uint32_t v = lrc_version();
    CHECK(lrc_version_string() != NULL);
    sprintf(text, "%u.%u.%u", (unsigned)(v / 10000u), (unsigned)(v / 100u % 100u), (unsigned)(v % 100u));
    CHECK(strcmp(text, lrc_version_string()) == 0);
#ifdef LRC_EXPECTED_VERSION
    CHECK(strcmp(LRC_EXPECTED_VERSION, lrc_version_string()) == 0);
#endif
  }

  /* Status messages: every value has one, unknown values too. */
  for (k = 0; k <= (size_t)LRC_STATUS_BAD_TRANSFORM; ++k) CHECK(lrc_status_message((lrc_status)k) != NULL);
  CHECK(strcmp(lrc_status_message(LRC_STATUS_OK), "ok") == 0);
  CHECK(strcmp(lrc_status_message((lrc_status)1000), "unknown status") == 0);

  /* Loading from a file. */
  CHECK_STATUS(lrc_load_asset_file(path, NULL, NULL), LRC_STATUS_INVALID_ARGUMENT);
  asset = (lrc_asset*)&size; /* must be reset to null on failure */
  CHECK_STATUS(lrc_load_asset_file("/nonexistent/lrc/asset.lrc", &asset, NULL), LRC_STATUS_IO_ERROR);
  CHECK(asset == NULL);
  CHECK_STATUS(lrc_load_asset_file(NULL, &asset, NULL), LRC_STATUS_INVALID_ARGUMENT);
  s = lrc_load_asset_file(path, &asset, NULL);
  CHECK_STATUS(s, LRC_STATUS_OK);
  if (s != LRC_STATUS_OK || !asset) {
    printf("cannot load %s: %s\n", path, lrc_status_message(s));
    printf("%d passed, %d failed\n", passed, failed + 1);
    return 1;
  }

  /* What the bake read (INPT): lrc-bake records the mesh first, then the spec. */
  {
    const uint32_t inputs = lrc_asset_input_count(asset);
    uint64_t digest = 0, settings = 0;
    lrc_input_info info;
    uint32_t i;
    CHECK(lrc_asset_input_digest(asset, &digest, &settings) == (inputs > 0 ? 1 : 0));
    for (i = 0; i < inputs; ++i) {
      CHECK_STATUS(lrc_asset_input_info(asset, i, &info), LRC_STATUS_OK);
      CHECK(info.name != NULL && info.name[0] != '\0');
      CHECK(info.role >= 1 && info.role <= 4);
      if (i == 0) CHECK(info.role == 1);
    }
    CHECK_STATUS(lrc_asset_input_info(asset, inputs, &info), LRC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(lrc_asset_input_info(asset, 0, NULL), LRC_STATUS_INVALID_ARGUMENT);
    CHECK(lrc_asset_input_count(NULL) == 0);
  }

  /* Loading from memory through a counting allocator; bad buffers. */
  bytes = read_file(path, &size);
  CHECK(bytes != NULL && size > 64);
  allocator.allocate = test_allocate;
  allocator.deallocate = test_deallocate;
  allocator.user = NULL;
  if (bytes) {
    CHECK_STATUS(lrc_load_asset(bytes, size, &from_memory, &allocator), LRC_STATUS_OK);
    CHECK(from_memory != NULL && live_blocks == 1);
    CHECK(lrc_asset_render_vertex_count(from_memory) == lrc_asset_render_vertex_count(asset));
    lrc_destroy_asset(from_memory);
    CHECK(live_blocks == 0);
    from_memory = NULL;

    CHECK_STATUS(lrc_load_asset(NULL, size, &from_memory, NULL), LRC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(lrc_load_asset(bytes, 0, &from_memory, NULL), LRC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(lrc_load_asset(bytes, size, NULL, NULL), LRC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(lrc_load_asset(bytes, 16, &from_memory, &allocator), LRC_STATUS_TRUNCATED);
    CHECK_STATUS(lrc_load_asset(bytes, size / 2, &from_memory, &allocator), LRC_STATUS_TRUNCATED);
    CHECK_STATUS(lrc_load_asset(bytes, size - 1, &from_memory, &allocator), LRC_STATUS_TRUNCATED);
    CHECK(from_memory == NULL && live_blocks == 0);
    bytes[0] ^= 0xff;
    CHECK_STATUS(lrc_load_asset(bytes, size, &from_memory, &allocator), LRC_STATUS_BAD_MAGIC);
    bytes[0] ^= 0xff;
    bytes[size - 1] ^= 0x5a; /* a payload byte: caught by a structure check or the checksum */
    s = lrc_load_asset(bytes, size, &from_memory, &allocator);
    CHECK(s != LRC_STATUS_OK && from_memory == NULL && live_blocks == 0);
    bytes[size - 1] ^= 0x5a;
    allocator.allocate = failing_allocate;
    CHECK_STATUS(lrc_load_asset(bytes, size, &from_memory, &allocator), LRC_STATUS_OUT_OF_MEMORY);
    allocator.allocate = test_allocate;
    free(bytes);
  }

  /* Queries. */
  vertices = lrc_asset_vertex_count(asset);
  render_vertices = lrc_asset_render_vertex_count(asset);
  faces = lrc_asset_face_count(asset);
  rois = lrc_asset_roi_count(asset);
  handles = lrc_asset_handle_count(asset);
  printf("asset %s: %u vertices, %u render vertices, %u faces, %u ROIs, %u handles, %s\n", path, vertices,
         render_vertices, faces, rois, handles, lrc_asset_is_double(asset) ? "double" : "float");
  CHECK(vertices > 0 && render_vertices >= vertices && faces > 0 && rois > 0 && handles >= rois);
  CHECK(lrc_asset_vertex_count(NULL) == 0 && lrc_asset_handle_count(NULL) == 0 &&
        lrc_asset_is_double(NULL) == 0);
  CHECK(lrc_asset_render_indices(NULL) == NULL && lrc_asset_rest_positions(NULL) == NULL);
  {
    const uint32_t* indices = lrc_asset_render_indices(asset);
    const uint32_t* to_vertex = lrc_asset_render_to_vertex(asset);
    int in_range = indices && to_vertex;
    for (k = 0; in_range && k < 3u * (size_t)faces; ++k) in_range = indices[k] < render_vertices;
    for (k = 0; in_range && k < render_vertices; ++k) in_range = to_vertex[k] < vertices;
    CHECK(in_range);
    CHECK(lrc_asset_rest_positions(asset) &&
          all_finite(lrc_asset_rest_positions(asset), 3u * (size_t)vertices));
  }
  for (r = 0; r < rois; ++r) {
    lrc_roi_info info;
    CHECK_STATUS(lrc_asset_roi_info(asset, r, &info), LRC_STATUS_OK);
    CHECK(info.name && info.name[0] && info.free_count > 0 && info.free_count <= info.vertex_count);
    CHECK(info.handle_count > 0 && info.handle_begin + info.handle_count <= handles &&
          info.factor_nonzeros >= info.free_count);
    for (h = info.handle_begin; h < info.handle_begin + info.handle_count; ++h) {
      lrc_handle_info hi;
      char name[128];
      CHECK_STATUS(lrc_asset_handle_info(asset, h, &hi), LRC_STATUS_OK);
      CHECK(hi.roi == r && hi.vertex_count > 0 && hi.vertices && hi.vertices[0] < vertices);
      CHECK(all_finite(hi.pivot, 3));
      snprintf(name, sizeof name, "%s/%s", info.name, hi.name);
      CHECK(lrc_find_handle(asset, name) == (int32_t)h);
    }
  }
  {
    lrc_roi_info info;
    lrc_handle_info hi;
    CHECK_STATUS(lrc_asset_roi_info(asset, rois, &info), LRC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(lrc_asset_roi_info(NULL, 0, &info), LRC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(lrc_asset_roi_info(asset, 0, NULL), LRC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(lrc_asset_handle_info(asset, handles, &hi), LRC_STATUS_INVALID_ARGUMENT);
    CHECK(lrc_find_handle(asset, "no/such-handle") == -1);
    CHECK(lrc_find_handle(asset, "noslash") == -1);
    CHECK(lrc_find_handle(asset, NULL) == -1 && lrc_find_handle(NULL, "a/b") == -1);
  }
  { /* The skeleton API on an asset without a skeleton: empty, refused by name. */
    lrc_joint_info ji;
    lrc_joint_local jl;
    float world[16];
    memset(&jl, 0, sizeof jl);
    CHECK(lrc_asset_joint_count(asset) == 0 && lrc_find_joint(asset, "elbow") == -1);
    CHECK_STATUS(lrc_asset_joint_info(asset, 0, &ji), LRC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(lrc_joint_world_matrices(asset, &jl, 1, world), LRC_STATUS_INVALID_ARGUMENT);
    CHECK(lrc_skin_workspace_size(asset) == 0 && lrc_asset_animation_count(asset) == 0 &&
          lrc_find_animation(asset, "Walk") == -1);
  }

  /* Transform helpers. */
  {
    const float z[3] = {0, 0, 2}, t[3] = {1, 2, 3};
    const float q[4] = {0, 0, 0.70710678f, 0.70710678f};
    const float m[9] = {2, 0, 0, 0, 2, 0, 0, 0, 2};
    lrc_handle_transform id = lrc_transform_identity(), a = lrc_transform_axis_angle(z, 1.5707963f, 1.0f, t);
    lrc_handle_transform b = lrc_transform_quaternion(q, 1.0f, t), c = lrc_transform_matrix(m, NULL);
    int close = 1;
    CHECK(id.linear[0] == 1 && id.linear[1] == 0 && id.linear[4] == 1 && id.linear[8] == 1 && id.scale == 1 &&
          id.translation[0] == 0 && id.has_rotation_vector == 0);
    CHECK(fabsf(a.linear[0]) < 1e-6f && fabsf(a.linear[1] + 1) < 1e-6f && fabsf(a.linear[3] - 1) < 1e-6f);
    CHECK(a.has_rotation_vector == 1 && fabsf(a.rotation_vector[2] - 1.5707963f) < 1e-6f &&
          a.translation[2] == 3);
    for (k = 0; k < 9; ++k) close = close && fabsf(a.linear[k] - b.linear[k]) < 1e-5f;
    CHECK(close);
    CHECK(c.linear[0] == 2 && c.linear[8] == 2 && c.translation[0] == 0 && c.has_rotation_vector == 0);
  }

  /* Pose: identity first (positions = rest), then a rotated handle. */
  workspace_size = lrc_pose_workspace_size(asset);
  CHECK(workspace_size > 0 && lrc_pose_workspace_size(NULL) == 0);
  workspace_block = (unsigned char*)malloc(workspace_size + LRC_WORKSPACE_ALIGNMENT + 1);
  workspace = (void*)(((size_t)workspace_block + LRC_WORKSPACE_ALIGNMENT - 1) / LRC_WORKSPACE_ALIGNMENT *
                      LRC_WORKSPACE_ALIGNMENT);
  transforms = (lrc_handle_transform*)malloc(sizeof(lrc_handle_transform) * handles);
  positions = (float*)malloc(sizeof(float) * 3 * render_vertices);
  normals = (float*)malloc(sizeof(float) * 3 * render_vertices);
  if (!workspace_block || !transforms || !positions || !normals) {
    printf("out of memory\n");
    return 1;
  }
  for (h = 0; h < handles; ++h) transforms[h] = lrc_transform_identity();
  memset(&job, 0, sizeof job);
  job.asset = asset;
  job.handles = transforms;
  job.handle_count = handles;
  job.blend = LRC_BLEND_LINEAR;
  job.normalize = LRC_NORMALIZE_AUTOMATIC;
  job.workspace = workspace;
  job.workspace_size = workspace_size;
  job.output.positions = positions;
  job.output.position_stride = 3 * sizeof(float);
  job.output.normals = normals;
  job.output.normal_stride = 3 * sizeof(float);
  job.output.vertex_count = render_vertices;
  total_allocations = 0;
  CHECK_STATUS(lrc_pose(&job), LRC_STATUS_OK);
  {
    const float* rest = lrc_asset_rest_positions(asset);
    const uint32_t* to_vertex = lrc_asset_render_to_vertex(asset);
    float worst = 0;
    for (k = 0; k < render_vertices; ++k) {
      int c;
      for (c = 0; c < 3; ++c) {
        float d = fabsf(positions[3 * k + c] - rest[3 * to_vertex[k] + c]);
        if (!(d <= worst)) worst = d;
      }
    }
    printf("identity pose: max |x - x_rest| = %g\n", (double)worst);
    CHECK(worst < 1e-3f);
  }
  {
    const float axis[3] = {0, 0, 1};
    lrc_handle_info hi;
    const float* rest = lrc_asset_rest_positions(asset);
    float moved = 0;
    int unit_normals = 1;
    lrc_asset_handle_info(asset, 0, &hi);
    transforms[0] = lrc_transform_axis_angle(axis, 0.6f, 1.0f, NULL);
    for (job.blend = LRC_BLEND_LINEAR; job.blend <= LRC_BLEND_ROTATION;
         job.blend = (lrc_blend)(job.blend + 1)) {
      CHECK_STATUS(lrc_pose(&job), LRC_STATUS_OK);
      CHECK(all_finite(positions, 3u * render_vertices) && all_finite(normals, 3u * render_vertices));
    }
    job.blend = LRC_BLEND_LINEAR;
    { /* The split job (begin, every ROI, finish) writes lrc_pose's bytes. */
      float* expect = (float*)malloc(sizeof(float) * 3 * render_vertices);
      uint32_t r, rois = lrc_asset_roi_count(asset);
      CHECK_STATUS(lrc_pose(&job), LRC_STATUS_OK);
      memcpy(expect, positions, sizeof(float) * 3 * render_vertices);
      memset(positions, 0, sizeof(float) * 3 * render_vertices);
      CHECK_STATUS(lrc_pose_begin(&job), LRC_STATUS_OK);
      for (r = rois; r-- > 0;) CHECK_STATUS(lrc_pose_solve_roi(&job, r), LRC_STATUS_OK);
      CHECK_STATUS(lrc_pose_solve_roi(&job, rois), LRC_STATUS_INVALID_ARGUMENT);
      CHECK_STATUS(lrc_pose_finish(&job), LRC_STATUS_OK);
      CHECK(memcmp(expect, positions, sizeof(float) * 3 * render_vertices) == 0);
      CHECK_STATUS(lrc_pose_finish(&job),
                   LRC_STATUS_INVALID_ARGUMENT); /* a frame starts with lrc_pose_begin */
      free(expect);
    }
    for (k = 0; k < render_vertices; ++k) {
      float n = sqrtf(normals[3 * k] * normals[3 * k] + normals[3 * k + 1] * normals[3 * k + 1] +
                      normals[3 * k + 2] * normals[3 * k + 2]);
      unit_normals = unit_normals && fabsf(n - 1) < 1e-3f;
    }
    CHECK(unit_normals);
    /* A vertex of the handle moved unless it lies on the rotation axis through the pivot. */
    for (k = 0; k < render_vertices; ++k) {
      uint32_t v = lrc_asset_render_to_vertex(asset)[k];
      if (v == hi.vertices[hi.vertex_count - 1]) {
        float dx = positions[3 * k] - rest[3 * v], dy = positions[3 * k + 1] - rest[3 * v + 1];
        moved = sqrtf(dx * dx + dy * dy);
      }
    }
    printf("rotated handle 0 by 0.6 rad about z: a handle vertex moved %g\n", (double)moved);
    CHECK(moved > 0);
    /* Refinement and a position-only handle: fields a zero-filled job and the helpers leave at 0. */
    CHECK(transforms[0].position_only == 0);
    job.iterations = LRC_RECOMMENDED_ITERATIONS;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_OK);
    transforms[0].position_only = 1;
    transforms[0].translation[1] = 0.05f;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_OK);
    CHECK(all_finite(positions, 3u * render_vertices));
    /* To convergence within a cap: the count comes back, at most the cap. */
    job.iterations = LRC_CONVERGE_ITERATION_CAP;
    job.tolerance = LRC_RECOMMENDED_TOLERANCE;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_OK);
    CHECK(lrc_pose_iterations_used(&job, 0) >= 1 &&
          lrc_pose_iterations_used(&job, 0) <= LRC_CONVERGE_ITERATION_CAP);
    job.tolerance = -1.0f;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_INVALID_ARGUMENT);
    job.tolerance = 0;
    job.iterations = LRC_RECOMMENDED_ITERATIONS;
    transforms[0].position_only = 2;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_INVALID_ARGUMENT);
    transforms[0].position_only = 0;
    job.iterations = LRC_MAX_ITERATIONS + 1;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_INVALID_ARGUMENT);
    job.iterations = 0;
    CHECK(total_allocations == 0); /* lrc_pose never touches the allocator */
  }

  /* Bad per-frame input: the documented statuses, outputs untouched. */
  {
    lrc_pose_job bad;
    const float sentinel = 12345.0f;
    int untouched = 1;
    for (k = 0; k < 3u * render_vertices; ++k) positions[k] = sentinel;
    CHECK_STATUS(lrc_pose(NULL), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.asset = NULL;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.workspace_size = workspace_size - 1;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_WORKSPACE_TOO_SMALL);
    bad = job, bad.workspace_size = 0;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_WORKSPACE_TOO_SMALL);
    bad = job, bad.workspace = NULL;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.workspace = (unsigned char*)workspace + 1, bad.workspace_size = workspace_size - 1;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.output.vertex_count = render_vertices - 1;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_OUTPUT_TOO_SMALL);
    bad = job, bad.output.positions = NULL;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.output.position_stride = 0;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.handle_count = handles + 1;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.handles = NULL;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.blend = (lrc_blend)7;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    bad = job, bad.normalize = (lrc_normalize)3;
    CHECK_STATUS(lrc_pose(&bad), LRC_STATUS_INVALID_ARGUMENT);
    transforms[0].has_rotation_vector = 2;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_INVALID_ARGUMENT);
    transforms[0] = lrc_transform_identity();
    transforms[0].linear[4] = (float)NAN;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_BAD_TRANSFORM);
    transforms[0] = lrc_transform_identity();
    transforms[0].translation[1] = (float)INFINITY;
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_BAD_TRANSFORM);
    transforms[0] = lrc_transform_identity();
    transforms[0].linear[0] = -1; /* mirrored */
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_BAD_TRANSFORM);
    {
      const float zero[3] = {0, 0, 0};
      transforms[0] = lrc_transform_axis_angle(zero, 1.0f, 1.0f, NULL);
      CHECK_STATUS(lrc_pose(&job), LRC_STATUS_BAD_TRANSFORM);
    }
    memset(&transforms[0], 0, sizeof transforms[0]); /* zero-filled is not the identity */
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_BAD_TRANSFORM);
    for (k = 0; k < 3u * render_vertices; ++k) untouched = untouched && positions[k] == sentinel;
    CHECK(untouched);
    transforms[0] = lrc_transform_identity();
    CHECK_STATUS(lrc_pose(&job), LRC_STATUS_OK);
  }

  /* Interleaved output (position + normal in one 24-byte vertex), same result. */
  {
    float* interleaved = (float*)malloc(sizeof(float) * 6 * render_vertices);
    int same = interleaved != NULL;
    if (interleaved) {
      lrc_pose_job j = job;
      j.output.positions = interleaved;
      j.output.normals = interleaved + 3;
      j.output.position_stride = j.output.normal_stride = 6 * sizeof(float);
      CHECK_STATUS(lrc_pose(&j), LRC_STATUS_OK);
      for (k = 0; same && k < render_vertices; ++k)
        same = memcmp(interleaved + 6 * k, positions + 3 * k, 12) == 0 &&
               memcmp(interleaved + 6 * k + 3, normals + 3 * k, 12) == 0;
      free(interleaved);
    }
    CHECK(same);
  }

  free(normals);
  free(positions);
  free(transforms);
  free(workspace_block);
  lrc_destroy_asset(asset);
  lrc_destroy_asset(NULL);
  printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}

/* lrc runtime, C interface: the same runtime as lrc/lrc.hpp for engines and
 * languages that bind C. Usable from C99 and C++ (extern "C"). Every type and
 * function mirrors one in lrc.hpp (lrc_x <-> lrc::x); lrc.hpp is the reference
 * for the math, this header repeats the contracts a C caller needs.
 *
 * The runtime depends on nothing, never allocates, throws or locks on the
 * per-frame path (lrc_pose), and reports every failure as an lrc_status.
 *
 * Life of an asset (see docs/runtime.md):
 *   1. lrc-bake (offline) writes an .lrc asset.
 *   2. lrc_load_asset() / lrc_load_asset_file() check every byte of it and copy it
 *      into ONE allocation (through the optional lrc_allocator). A loaded asset is
 *      immutable: share it between any number of instances and threads.
 *   3. Each frame, per instance: fill one lrc_handle_transform per handle
 *      (lrc_asset_handle_count(), asset order; lrc_find_handle() maps names) and
 *      call lrc_pose() with a caller-owned workspace of lrc_pose_workspace_size()
 *      bytes, LRC_WORKSPACE_ALIGNMENT-aligned. One workspace per instance (or per
 *      thread): two concurrent lrc_pose() calls must not share a workspace.
 *
 * Unless a function says otherwise, an lrc_asset* argument must be a loaded,
 * non-null asset; queries given null return 0 / NULL / -1 and never crash.
 *
 * As in lrc.hpp, for every function unless its text says otherwise: only
 * lrc_load_asset(), lrc_load_asset_file() and lrc_destroy_asset() allocate or free
 * (through the lrc_allocator); everything else allocates nothing and takes no
 * lock. A loaded asset is read-only: calls on one asset may run on any threads at
 * once, as long as the caller memory each one writes (outputs, workspaces, handle
 * arrays) is its own. A call returning a status other than LRC_STATUS_OK leaves
 * its outputs as they were. Pointers a query returns live until lrc_destroy_asset().
 */
#ifndef LRC_LRC_H
#define LRC_LRC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The asset format version this runtime reads (lrc::kFormatVersion). Other
 * versions fail with LRC_STATUS_UNSUPPORTED_VERSION: rebake the asset. */
#define LRC_FORMAT_VERSION 1u
/* The runtime's release version (lrc::version()): major * 10000 + minor * 100 +
 * patch (0.1.0 -> 100); lrc_version_string(): the same as text ("0.1.0", static). */
uint32_t lrc_version(void);
const char* lrc_version_string(void);
/* Required alignment of the lrc_pose() workspace, in bytes (lrc::kWorkspaceAlignment). */
#define LRC_WORKSPACE_ALIGNMENT 64u

/* Mirrors lrc::Status value for value (checked at compile time in c_api.cpp). */
typedef enum lrc_status {
  LRC_STATUS_OK = 0,
  LRC_STATUS_INVALID_ARGUMENT =
      1, /* null pointer, zero size, count mismatch, bad enum value, misaligned workspace */
  LRC_STATUS_OUT_OF_MEMORY = 2,       /* the allocator returned null */
  LRC_STATUS_IO_ERROR = 3,            /* lrc_load_asset_file: file missing or unreadable */
  LRC_STATUS_TRUNCATED = 4,           /* the buffer ends before the header or a section does */
  LRC_STATUS_BAD_MAGIC = 5,           /* not an lrc asset */
  LRC_STATUS_UNSUPPORTED_VERSION = 6, /* format version differs from LRC_FORMAT_VERSION: rebake */
  LRC_STATUS_BAD_BYTE_ORDER = 7,      /* written on a machine of the other byte order */
  LRC_STATUS_BAD_HEADER = 8,          /* header fields inconsistent (sizes, flags, settings) */
  LRC_STATUS_BAD_SECTION_TABLE = 9, /* section missing, duplicated, misaligned, overlapping or out of range */
  LRC_STATUS_CHECKSUM_MISMATCH = 10,   /* bytes changed after baking */
  LRC_STATUS_BAD_MESH = 11,            /* face or render-map index out of range, non-finite rest data */
  LRC_STATUS_BAD_ROI = 12,             /* ROI tables inconsistent */
  LRC_STATUS_BAD_FACTOR = 13,          /* Cholesky factor malformed */
  LRC_STATUS_WORKSPACE_TOO_SMALL = 14, /* lrc_pose: workspace_size < lrc_pose_workspace_size() */
  LRC_STATUS_OUTPUT_TOO_SMALL = 15,    /* lrc_pose: output.vertex_count < lrc_asset_render_vertex_count() */
  LRC_STATUS_BAD_TRANSFORM = 16,       /* lrc_pose: NaN/Inf, singular, mirrored or absurd handle transform */
  LRC_STATUS_UNSTABLE_SOLVE = 17,  /* lrc_pose: a ROI's solve gave a non-finite or implausibly large result */
  LRC_STATUS_BAD_SKELETON = 18,    /* skeleton or skin-weight sections inconsistent */
  LRC_STATUS_MAX_ENUM = 0x7fffffff /* not a status: keeps the enum 32-bit (as in Vulkan) */
} lrc_status;

/* A short, static English description of a status; never null (unknown values
 * give "unknown status"). */
const char* lrc_status_message(lrc_status status);

/* Optional allocator for loading. allocate(size, alignment, user) must return
 * memory aligned to at least `alignment` (a power of two <= 64) or null;
 * deallocate(pointer, user) releases it. Used only while loading and by
 * lrc_destroy_asset() (the asset keeps a copy of this struct, not a pointer to
 * it), never by lrc_pose(). When the lrc_allocator pointer is null, or either
 * function is null, aligned operator new/delete are used. */
typedef struct lrc_allocator {
  void* (*allocate)(size_t size, size_t alignment, void* user);
  void (*deallocate)(void* pointer, void* user);
  void* user;
} lrc_allocator;

typedef struct lrc_asset lrc_asset; /* opaque, immutable after load */

/* Validates data[0, size) and copies it into one allocation. On success *out
 * owns the asset (release it with lrc_destroy_asset); on failure *out is set to
 * null and nothing is leaked. `data` may be freed right after the call and
 * needs no particular alignment. Safe on untrusted bytes: any corruption gives a
 * status, never a crash.
 * The one allocation also holds the tables derived from the file (about 57 times
 * its size at most); besides it the call makes two temporary allocations, three
 * for an asset with normal groups, freed before it returns (lrc.hpp load_asset).
 * Returns LRC_STATUS_INVALID_ARGUMENT when out is null (nothing written), data
 * is null or size is 0; LRC_STATUS_OUT_OF_MEMORY; or a format error
 * (LRC_STATUS_TRUNCATED ... LRC_STATUS_BAD_FACTOR, LRC_STATUS_BAD_SKELETON for the
 * skeleton, skin, bind-pose and animation sections). */
lrc_status lrc_load_asset(const void* data, size_t size, lrc_asset** out, const lrc_allocator* allocator);
/* Reads the whole file at `path` (NUL-terminated, fopen encoding) and calls
 * lrc_load_asset(). The temporary file buffer also goes through `allocator`.
 * Adds LRC_STATUS_IO_ERROR (missing, unreadable, a directory) and
 * LRC_STATUS_TRUNCATED (empty file); LRC_STATUS_INVALID_ARGUMENT for a null path. */
lrc_status lrc_load_asset_file(const char* path, lrc_asset** out, const lrc_allocator* allocator);
/* Releases an asset through the allocator it was loaded with. Null is fine. No
 * lrc_pose() on it may be running. */
void lrc_destroy_asset(lrc_asset* asset);

/* Counts (0 for a null asset). */
uint32_t lrc_asset_vertex_count(const lrc_asset* asset); /* welded (topological) vertices */
uint32_t lrc_asset_render_vertex_count(
    const lrc_asset* asset);                           /* render vertices (>= welded when split at seams) */
uint32_t lrc_asset_face_count(const lrc_asset* asset); /* triangles */
uint32_t lrc_asset_roi_count(const lrc_asset* asset);
uint32_t lrc_asset_handle_count(const lrc_asset* asset); /* over all ROIs, in asset order */
int lrc_asset_is_double(const lrc_asset* asset);         /* 1 when baked with --precision double, else 0 */
int lrc_asset_has_edge_weights(const lrc_asset* asset);  /* 1 when baked with --weights cotangent, else 0 */
int lrc_asset_has_bind_pose(
    const lrc_asset* asset); /* 1 when a skinned bake kept the bind pose (BIND), else 0 */

/* Arrays owned by the asset, valid until lrc_destroy_asset (null for a null asset). */
/* 3 * lrc_asset_face_count() render-vertex indices, counter-clockwise. */
const uint32_t* lrc_asset_render_indices(const lrc_asset* asset);
/* Render vertex r -> welded vertex; lrc_asset_render_vertex_count() entries. */
const uint32_t* lrc_asset_render_to_vertex(const lrc_asset* asset);
/* Rest positions of the welded vertices, xyz; 3 * lrc_asset_vertex_count() floats
 * (double assets are converted once at load time). */
const float* lrc_asset_rest_positions(const lrc_asset* asset);
/* Render attributes (mirror lrc::asset_uv_set_count and the others): UV sets (0
 * when none); set s as 2 floats per render vertex (null for s out of range);
 * 1 when the asset has rest tangents (4 floats per render vertex, w = +-1);
 * normal group per render vertex, or null when smooth over every welded vertex. */
uint32_t lrc_asset_uv_set_count(const lrc_asset* asset);
const float* lrc_asset_render_uvs(const lrc_asset* asset, uint32_t set);
int lrc_asset_has_tangents(const lrc_asset* asset);
const float* lrc_asset_rest_tangents(const lrc_asset* asset);
const uint32_t* lrc_asset_normal_groups(const lrc_asset* asset);

typedef struct lrc_roi_info {
  const char* name;      /* NUL-terminated, lives as long as the asset */
  uint32_t vertex_count; /* region vertices (free + fixed + handle) */
  uint32_t free_count;   /* unknowns of the solve */
  uint32_t handle_begin; /* first handle of this ROI in asset order */
  uint32_t handle_count;
  uint64_t factor_nonzeros;
} lrc_roi_info;

typedef struct lrc_handle_info {
  const char* name; /* NUL-terminated, lives as long as the asset */
  uint32_t roi;     /* owning ROI */
  uint32_t vertex_count;
  float pivot[3];           /* p in x_h = A (x_h_rest - p) + p + t */
  const uint32_t* vertices; /* vertex_count welded vertex indices, owned by the asset */
} lrc_handle_info;

/* Fill *out for ROI `roi` < lrc_asset_roi_count() / handle `handle` <
 * lrc_asset_handle_count(). LRC_STATUS_INVALID_ARGUMENT (out untouched) for a
 * null asset or out, or an index out of range. */
lrc_status lrc_asset_roi_info(const lrc_asset* asset, uint32_t roi, lrc_roi_info* out);
lrc_status lrc_asset_handle_info(const lrc_asset* asset, uint32_t handle, lrc_handle_info* out);
/* "roi/handle" -> handle index in asset order, or -1 when absent (or either
 * argument is null). Linear in the handle count: look names up once, not per frame. */
int32_t lrc_find_handle(const lrc_asset* asset, const char* roi_slash_handle);

/* What the bake read (the INPT section, docs/format.md "Inputs"; mirrors
 * lrc::asset_input_digest, asset_input_count and asset_input_info): every input
 * file with its size and FNV-1a 64 digest, and one digest over all of them and the
 * bake settings. An asset baked in memory has no INPT: 0 inputs, and
 * lrc_asset_input_digest returns 0. */
typedef struct lrc_input_info {
  const char* name; /* the file's last path component (at most 47 bytes); lives as long as the asset */
  uint32_t role;    /* 1 mesh, 2 buffer (a .gltf's external buffer), 3 spec, 4 selection */
  uint64_t size;    /* bytes */
  uint64_t digest;  /* FNV-1a 64 of the file's bytes */
} lrc_input_info;
/* 1 and each digest written where its pointer is non-null; 0 (nothing written)
 * without INPT or for a null asset. */
int lrc_asset_input_digest(const lrc_asset* asset, uint64_t* digest, uint64_t* settings_digest);
uint32_t lrc_asset_input_count(const lrc_asset* asset); /* 0 without INPT or for a null asset */
/* Fills *out for input `input` < lrc_asset_input_count(); LRC_STATUS_INVALID_ARGUMENT
 * (out untouched) for a null asset or out, or `input` out of range. */
lrc_status lrc_asset_input_info(const lrc_asset* asset, uint32_t input, lrc_input_info* out);

/* One handle's transform for this frame. Same size and field offsets as
 * lrc::HandleTransform (checked in c_api.cpp).
 * Frames: F_h = A F_h_rest. Positions: x_h = A (x_h_rest - pivot) + pivot + translation.
 * rotation_vector (axis * angle, radians) is read only by LRC_BLEND_ROTATION and
 * only when has_rotation_vector is 1: it lets one step rotate by more than 180
 * degrees. Prefer the helpers below, which keep linear, rotation_vector and scale
 * consistent; a zero-filled struct is NOT the identity (A = 0 is singular): start
 * from lrc_transform_identity(). */
typedef struct lrc_handle_transform {
  /* A, 3x3 row-major: linear[3 * row + column]. The 4x4 joint matrices of the
   * skeleton calls below are column-major (m[4 * column + row]); the joint helpers
   * write A row-major from them. */
  float linear[9];
  float translation[3];
  float rotation_vector[3];
  /* Informational, never read by lrc_pose (A alone is the transform): the uniform
   * scale the helpers folded into A (the `scale` argument; the cube root of det(A)
   * from the joint helpers; 1 from lrc_transform_identity and lrc_transform_matrix).
   * Kept so that the struct's size and offsets, the C ABI, stay as they are. */
  float scale;
  uint8_t has_rotation_vector; /* 0 or 1; any other value makes lrc_pose() fail with
                                  LRC_STATUS_INVALID_ARGUMENT */
  /* 0 or 1 (other values: LRC_STATUS_INVALID_ARGUMENT). 1: only the position is
   * given (linear and rotation_vector ignored); the handle keeps its rest shape,
   * its pivot goes to pivot + translation and its rotation is inferred (see
   * lrc::HandleTransform::position_only). The helpers set it to 0. */
  uint8_t position_only;
} lrc_handle_transform;

/* A = I, no translation, scale 1, no rotation vector. The helpers are pure
 * functions of their arguments (any thread, no allocation). */
lrc_handle_transform lrc_transform_identity(void);
/* A = scale * R(axis, angle); axis need not be unit length. A zero, null or
 * non-finite axis yields NaN fields, so lrc_pose() reports LRC_STATUS_BAD_TRANSFORM
 * (there is no finer status for it).
 * translation may be null (zero). */
lrc_handle_transform lrc_transform_axis_angle(const float axis[3], float angle_radians, float scale,
                                              const float translation[3]);
/* Quaternion (x, y, z, w), normalized inside; a null, zero, NaN or Inf quaternion
 * yields NaN fields, so lrc_pose() reports LRC_STATUS_BAD_TRANSFORM (never a silent
 * identity). translation may be null. */
lrc_handle_transform lrc_transform_quaternion(const float quaternion_xyzw[4], float scale,
                                              const float translation[3]);
/* Any 3x3 linear map, row-major (non-null); LRC_BLEND_ROTATION takes its polar
 * rotation (<= 180 degrees). translation may be null. */
lrc_handle_transform lrc_transform_matrix(const float linear_row_major[9], const float translation[3]);

typedef enum lrc_blend {
  /* The paper's method: M_i = I + sum_k s_ik (A_k - I), then nearest-rotation
   * normalization when every A is a rotation (LRC_NORMALIZE_AUTOMATIC). */
  LRC_BLEND_LINEAR = 0,
  /* Rotation-aware: M_i = exp(sum_k s_ik log R_k) times the blended stretch.
   * Even bends at large angles, accepts > 180 degrees via rotation_vector. */
  LRC_BLEND_ROTATION = 1,
  LRC_BLEND_MAX_ENUM = 0x7fffffff /* not a mode: keeps the enum 32-bit; any other value fails */
} lrc_blend;

typedef enum lrc_normalize {
  LRC_NORMALIZE_AUTOMATIC = 0,        /* polar-normalize in LRC_BLEND_LINEAR when every A is a rotation */
  LRC_NORMALIZE_NEVER = 1,            /* keep the raw linear frames */
  LRC_NORMALIZE_ALWAYS = 2,           /* polar-normalize every vertex transform */
  LRC_NORMALIZE_MAX_ENUM = 0x7fffffff /* not a mode: keeps the enum 32-bit; any other value fails */
} lrc_normalize;

/* Bytes of workspace lrc_pose() needs for `asset`; fixed per asset (allocate it
 * once per instance at spawn time). 0 for a null asset. Equal to
 * lrc::pose_workspace_size() and already a multiple of LRC_WORKSPACE_ALIGNMENT
 * (no rounding needed before an aligned allocation). */
size_t lrc_pose_workspace_size(const lrc_asset* asset);
/* The workspace of a job with acceleration m (lrc::pose_workspace_size(asset, m)):
 * m = 0 gives lrc_pose_workspace_size(asset); 0 for a null asset or
 * m > LRC_MAX_ACCELERATION. */
size_t lrc_pose_workspace_size_accelerated(const lrc_asset* asset, uint32_t acceleration);

/* Output vertex buffer, interleaved or separate. Render vertex r's position goes
 * to (char*)positions + r * position_stride (3 floats); same for normals (unit
 * length, area-weighted). Strides are in bytes and must be >= 12: set them
 * explicitly (a zero-initialized struct fails with LRC_STATUS_INVALID_ARGUMENT).
 * normals may be null (normal_stride then ignored). vertex_count is the capacity
 * in render vertices, >= lrc_asset_render_vertex_count(). tangents (opt-in:
 * null, the zero-initialized value, computes none) takes 4 floats per render
 * vertex (xyz, w handedness), tangent_stride >= 16, and only on an asset with
 * tangents (lrc_asset_has_tangents), else LRC_STATUS_INVALID_ARGUMENT. Same
 * layout as lrc::VertexOutput. */
typedef struct lrc_vertex_output {
  float* positions;
  size_t position_stride;
  float* normals;
  size_t normal_stride;
  size_t vertex_count;
  float* tangents;
  size_t tangent_stride;
} lrc_vertex_output;

/* The per-frame job (mirrors lrc::PoseJob). A zero-filled job is not a usable
 * starting point (its output strides are 0, which lrc_pose refuses): start from
 * lrc_pose_job_default(), then set the asset, handles, workspace and outputs. */
/* One joint's twist (mirrors lrc::JointTwist; docs/skins.md "Twist"): 3x4 row-major
 * affine maps. Written by lrc_handle_transforms_and_twists_from_joints, applied by
 * lrc_pose_finish after the solve on an asset with twist fields. */
typedef struct lrc_joint_twist {
  float whole[12];   /* C_j: the whole twists of the joint's chain */
  float frame[12];   /* Z_j: the bone frame, z along the bone */
  float inverse[12]; /* Z_j^-1 */
  float angle;       /* theta_j, radians, |angle| <= 1e3 */
} lrc_joint_twist;

typedef struct lrc_pose_job {
  const lrc_asset* asset; /* non-null */
  const lrc_handle_transform*
      handles;         /* handle_count entries, asset order; may be null only when handle_count is 0 */
  size_t handle_count; /* must equal lrc_asset_handle_count() */
  lrc_blend blend;
  lrc_normalize normalize;
  void* workspace; /* LRC_WORKSPACE_ALIGNMENT-aligned, caller-owned scratch; contents on return unspecified */
  size_t workspace_size; /* >= lrc_pose_workspace_size(asset) */
  lrc_vertex_output output;
  /* As-rigid-as-possible refinement iterations after the LRC solve (0: the
   * paper's one-shot result, bit for bit; at most LRC_MAX_ITERATIONS, else
   * LRC_STATUS_INVALID_ARGUMENT). Default 0. */
  uint32_t iterations;
  /* Refinement until converged (lrc::PoseJob::tolerance): 0 runs exactly
   * `iterations`; above 0 `iterations` is the cap and each ROI stops at the first
   * iteration that lowered its ARAP energy by less than tolerance times its value.
   * Finite and >= 0, else LRC_STATUS_INVALID_ARGUMENT. Default 0. */
  float tolerance;
  /* 0 or 1 (lrc::PoseJob::warm_start): refine from the workspace's last refined
   * solution of each ROI instead of the one-shot solve. Default 0. */
  uint32_t warm_start;
  /* Anderson acceleration of the refinement (lrc::PoseJob::acceleration): 0 or a
   * history of 1 to LRC_MAX_ACCELERATION iterations (else
   * LRC_STATUS_INVALID_ARGUMENT); above 0 the workspace must hold
   * lrc_pose_workspace_size_accelerated(asset, acceleration). Default 0. */
  uint32_t acceleration;
  /* Per-joint twists applied after the solve (lrc::PoseJob::twists): NULL (the
   * default, twist_count 0) or lrc_asset_joint_count() records, each checked
   * (LRC_STATUS_BAD_TRANSFORM for a value not finite, an entry beyond 1e18, a
   * determinant <= 0 or |angle| > 1e3). Ignored on an asset without twist fields. */
  const lrc_joint_twist* twists;
  size_t twist_count;
} lrc_pose_job;

/* A job with lrc::PoseJob's defaults: null asset, handles, workspace and output
 * pointers, counts and sizes 0, LRC_BLEND_LINEAR, LRC_NORMALIZE_AUTOMATIC, output
 * strides 12 (positions, normals) and 16 (tangents), iterations, tolerance,
 * warm_start and acceleration 0. */
lrc_pose_job lrc_pose_job_default(void);

#define LRC_MAX_ITERATIONS 1000u
#define LRC_RECOMMENDED_ITERATIONS 3u
#define LRC_RECOMMENDED_TOLERANCE 3e-3f
#define LRC_CONVERGE_ITERATION_CAP 50u
#define LRC_MAX_ACCELERATION 8u
#define LRC_RECOMMENDED_ACCELERATION 5u

/* The refinement iterations ROI `roi` ran this frame (lrc::PoseJob::iterations_used):
 * valid from lrc_pose_solve_roi(job, roi) (or lrc_pose()) until the next
 * lrc_pose_begin(); 0 for an idle ROI, a one-shot job, a null job or `roi` out of range. */
uint32_t lrc_pose_iterations_used(const lrc_pose_job* job, uint32_t roi);

/* Poses one instance: per ROI blends the handle transforms into per-vertex frames,
 * solves for positions with the ROI's Cholesky factor, then writes every render
 * vertex (vertices outside all ROIs get their rest positions) and normals.
 * No allocation, no locks; reentrant for distinct workspaces and outputs.
 * Returns LRC_STATUS_OK, or, with the outputs left untouched:
 *   LRC_STATUS_INVALID_ARGUMENT   null job/asset/workspace/positions, handle_count
 *                                 mismatch, null handles, has_rotation_vector not
 *                                 0/1, bad blend/normalize value, misaligned
 *                                 workspace, stride < 12;
 *   LRC_STATUS_WORKSPACE_TOO_SMALL workspace_size < lrc_pose_workspace_size();
 *   LRC_STATUS_OUTPUT_TOO_SMALL    output.vertex_count < render vertex count;
 *   LRC_STATUS_BAD_TRANSFORM       a handle transform with NaN/Inf, |A_ij| > 1e4,
 *                                  |t| > 1e7, det(A) <= 0 or near-singular,
 *                                  uniform scale |A|_F/sqrt(3) < 1e-7 (the same
 *                                  rule for every helper; see lrc.hpp);
 *   LRC_STATUS_UNSTABLE_SOLVE      a ROI's solve was non-finite or beyond the
 *                                  bound a genuine factor obeys.
 * When several arguments are wrong, which of these statuses is returned is
 * unspecified. */
lrc_status lrc_pose(const lrc_pose_job* job);

/* The split job (lrc::PoseJob::begin/solve_roi/finish): lrc_pose() as
 * 1 + lrc_asset_roi_count() + 1 tasks on one workspace, bit for bit the same.
 *   lrc_pose_begin      validates the job (lrc_pose()'s statuses) and marks every
 *                       ROI pending in the workspace;
 *   lrc_pose_solve_roi  ROI `roi`'s solve in its own slice of the workspace
 *                       (nothing when all its handles are at rest);
 *   lrc_pose_finish     refuses unless lrc_pose_begin succeeded and every ROI's
 *                       lrc_pose_solve_roi returned LRC_STATUS_OK since; then
 *                       writes positions and normals (the only step that does).
 * lrc_pose_begin happens-before every lrc_pose_solve_roi, and those happen-before
 * lrc_pose_finish (the caller's job system orders them; no locks, no allocation).
 * May run at the same time: lrc_pose_solve_roi of DISTINCT ROIs of one job (one
 * workspace), and any calls on distinct workspaces and outputs sharing one asset.
 * The job (and its handles) must not change between begin and finish.
 * Errors: LRC_STATUS_INVALID_ARGUMENT for a roi out of range, a call without a
 * successful lrc_pose_begin, a ROI solved twice in a frame, or lrc_pose_finish
 * with a ROI not solved; lrc_pose_finish returns a failed ROI's status
 * (LRC_STATUS_UNSTABLE_SOLVE) when one failed. On any error the outputs are
 * untouched. After a successful lrc_pose_finish the next frame starts with
 * lrc_pose_begin. */
lrc_status lrc_pose_begin(const lrc_pose_job* job);
lrc_status lrc_pose_solve_roi(const lrc_pose_job* job, uint32_t roi);
lrc_status lrc_pose_finish(const lrc_pose_job* job);

/* The batch job (lrc::PoseJob::solve_roi_batch): lrc_pose_solve_roi(&jobs[i], roi)
 * for each of `count` jobs of one asset (each begun, distinct workspaces), the
 * same bits, with float assets' substitution done for up to 8 jobs per pass over
 * the ROI's factor. Returns the first failing job's status, or LRC_STATUS_OK. */
lrc_status lrc_pose_solve_roi_batch(const lrc_pose_job* jobs, uint32_t count, uint32_t roi);
/* ---- Skeleton of a skinned asset (mirrors lrc.hpp; docs/runtime.md "Skeleton") ----
 * Matrices are 4x4 floats, column-major (m[4 * column + row]), in the rest positions'
 * world space. Allocation-free; on an error the handles and vertex outputs are untouched. */
typedef struct lrc_joint_local {
  float translation[3];
  float rotation[4]; /* quaternion x, y, z, w; normalized inside */
  float scale[3];
} lrc_joint_local;

typedef struct lrc_joint_info {
  const char* name;       /* NUL-terminated, lives as long as the asset */
  int32_t parent;         /* -1 for a root, else a smaller index */
  int32_t handle;         /* the handle the joint drives, -1 when none */
  lrc_joint_local rest;   /* rest local transform */
  float inverse_bind[16]; /* column-major */
  float rest_world[16];   /* column-major */
} lrc_joint_info;

/* On an asset without a skeleton the queries give 0 or -1 and the other calls
 * LRC_STATUS_INVALID_ARGUMENT; null pointers and a count other than the asset's
 * (joints, handles) are LRC_STATUS_INVALID_ARGUMENT too. */
uint32_t lrc_asset_joint_count(const lrc_asset* asset); /* 0 without a skeleton; parents before children */
/* Fills *out for joint < lrc_asset_joint_count() (out untouched on an error). */
lrc_status lrc_asset_joint_info(const lrc_asset* asset, uint32_t joint, lrc_joint_info* out);
int32_t lrc_find_joint(const lrc_asset* asset, const char* name); /* exact name; -1 when absent */
/* Every joint's rest local transform into out[0, count); count must be the joint count. */
lrc_status lrc_joint_rest_locals(const lrc_asset* asset, lrc_joint_local* out, size_t count);
/* Forward kinematics: 16 floats per joint into world_out (LRC_STATUS_BAD_TRANSFORM, and
   identity matrices, when a world matrix overflows float). */
lrc_status lrc_joint_world_matrices(const lrc_asset* asset, const lrc_joint_local* locals, size_t joint_count,
                                    float* world_out);
/* D = W_j W_j_rest^-1 per driven handle; principal rotation vectors (<= 180 degrees). */
lrc_status lrc_handle_transforms_from_joint_worlds(const lrc_asset* asset, const float* joint_worlds,
                                                   size_t joint_count, lrc_handle_transform* handles,
                                                   size_t handle_count);
/* Forward kinematics plus handle transforms whose rotation vectors go beyond 180 degrees
 * when the motion does; 16 floats per joint into world_out, 3 into rotation_vectors_out.
 * Each joint is read as the rotation nearest rest (the quaternion's sign is ignored). */
lrc_status lrc_handle_transforms_from_joints(const lrc_asset* asset, const lrc_joint_local* locals,
                                             size_t joint_count, float* world_out,
                                             float* rotation_vectors_out, lrc_handle_transform* handles,
                                             size_t handle_count);
/* The same with a caller-owned unwrap state, 3 floats per joint (zero-filled at a clip's
 * start; read, then overwritten each frame): each joint is read as the rotation nearest
 * its state, so a clip that turns a joint past 180 degrees in small steps keeps turning
 * (lrc.hpp handle_transforms_from_joints). NULL: as lrc_handle_transforms_from_joints. */
lrc_status lrc_handle_transforms_from_joints_unwrap(const lrc_asset* asset, const lrc_joint_local* locals,
                                                    size_t joint_count, float* world_out,
                                                    float* rotation_vectors_out,
                                                    lrc_handle_transform* handles, size_t handle_count,
                                                    float* unwrap);
/* 1 when the asset has twist fields (TWST): use the call below and lrc_pose_job.twists. */
int lrc_asset_has_twist(const lrc_asset* asset);
/* lrc_handle_transforms_from_joints_unwrap with each joint's twist about its bone split
 * off (lrc.hpp handle_transforms_and_twists_from_joints): the handles from the swing-only
 * skeleton, world_out the full pose, twist_count (= the joint count) records into
 * twists_out. Without twist fields: the handles of lrc_handle_transforms_from_joints_unwrap
 * and identity twists. unwrap may be NULL. */
lrc_status lrc_handle_transforms_and_twists_from_joints(const lrc_asset* asset, const lrc_joint_local* locals,
                                                        size_t joint_count, float* world_out,
                                                        float* rotation_vectors_out,
                                                        lrc_handle_transform* handles, size_t handle_count,
                                                        lrc_joint_twist* twists_out, size_t twist_count,
                                                        float* unwrap);
/* Linear blend skinning for comparison; workspace of lrc_skin_workspace_size() bytes,
 * LRC_WORKSPACE_ALIGNMENT-aligned (0: the asset has no skin weights). */
size_t lrc_skin_workspace_size(const lrc_asset* asset);
lrc_status lrc_skin_linear_blend(const lrc_asset* asset, const float* joint_worlds, size_t joint_count,
                                 void* workspace, size_t workspace_size, const lrc_vertex_output* output);
/* Dual quaternion skinning (antipodality fixed per vertex), same inputs and workspace as
 * lrc_skin_linear_blend (lrc.hpp skin_dual_quaternion). */
lrc_status lrc_skin_dual_quaternion(const lrc_asset* asset, const float* joint_worlds, size_t joint_count,
                                    void* workspace, size_t workspace_size, const lrc_vertex_output* output);

/* Animation clips (mirrors lrc/animation.hpp). A bad ANIM section fails the load
 * with LRC_STATUS_BAD_SKELETON. lrc_asset_animation_info: LRC_STATUS_INVALID_ARGUMENT
 * for a clip out of range or a null out; lrc_find_animation: -1 when absent;
 * lrc_sample_animation: LRC_STATUS_INVALID_ARGUMENT for a bad clip, count or null
 * pointer, LRC_STATUS_BAD_TRANSFORM for a non-finite time. */
typedef struct lrc_animation_info {
  const char* name;
  float duration; /* seconds */
  uint32_t channel_count;
} lrc_animation_info;
uint32_t lrc_asset_animation_count(const lrc_asset* asset);
lrc_status lrc_asset_animation_info(const lrc_asset* asset, uint32_t clip, lrc_animation_info* out);
int32_t lrc_find_animation(const lrc_asset* asset, const char* name);
/* Overwrites the clip's animated channels of locals (lrc_asset_joint_count() entries) at time seconds. */
lrc_status lrc_sample_animation(const lrc_asset* asset, uint32_t clip, float time, lrc_joint_local* locals,
                                size_t joint_count);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LRC_LRC_H */

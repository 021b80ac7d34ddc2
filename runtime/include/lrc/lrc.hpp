// lrc runtime: per-frame detail-preserving handle deformation with Linear
// Rotation-invariant Coordinates (Lipman, Sorkine, Levin, Cohen-Or 2005).
//
// This header is the manual. The runtime depends on nothing but the C++ standard
// library headers <cstddef>/<cstdint>, builds with -fno-exceptions -fno-rtti, and
// never allocates, throws or locks on the per-frame path.
//
// Life of an asset:
//   1. lrc-bake (offline) writes an .lrc asset: the mesh, and per region of
//      interest (ROI) the Cholesky factor of its free-vertex Laplacian and one
//      harmonic weight field per gameplay handle (docs/format.md).
//   2. load_asset() checks every byte of it (header, section table, checksum,
//      counts, factor structure) and copies it, with the tables derived from it,
//      into ONE allocation made through the caller's Allocator. After a
//      successful load every job can trust it.
//      A loaded Asset is immutable: share it between any number of instances
//      and threads.
//   3. Each frame, per instance: fill one HandleTransform per handle of the asset
//      (asset_handle_count(), in asset order; find_handle() maps names), then
//      run a PoseJob with a caller-owned workspace of pose_workspace_size() bytes.
//      It writes positions and normals of every render vertex.
//
// Failure tiers: bad data and bad per-frame input return a Status (never a
// crash); misuse that no data can cause (e.g. a null Asset where the contract
// says non-null) is also reported as Status::invalid_argument.
//
// What holds for every function below unless its own text says otherwise:
//   * Allocation: only load_asset(), load_asset_file() and destroy_asset()
//     allocate or free memory (through the Allocator). Every other function
//     allocates nothing, throws nothing and takes no lock.
//   * Threads: a loaded Asset is read-only, so any number of calls that take a
//     const Asset* may run at the same time on any threads. Caller memory a call
//     writes (outputs, workspaces, handle arrays, unwrap state) must not be read
//     or written by another call meanwhile.
//   * Errors: a call that returns a Status other than ok leaves its outputs as
//     they were. A null asset makes a query return 0, false, null or -1, and a
//     call that returns a Status returns Status::invalid_argument.
//   * Lifetime: pointers a query returns (names, arrays) point into the asset and
//     stay valid until destroy_asset().
#pragma once

#include <cstddef>
#include <cstdint>

namespace lrc {

// The asset format version this runtime reads. Older or newer assets are rejected
// with Status::unsupported_version: rebake them with the matching lrc-bake.
constexpr uint32_t kFormatVersion = 1;

// The runtime's release version (the CMake project version, e.g. 0.1.0), packed as
// major * 10000 + minor * 100 + patch (0.1.0 -> 100), and as text ("0.1.0"; static,
// never null). Distinct from kFormatVersion: a release may keep the asset format.
uint32_t version();
const char* version_string();

enum class Status : int32_t {
  ok = 0,
  invalid_argument,     // null pointer, zero size, count mismatch in a call
  out_of_memory,        // the Allocator returned null
  io_error,             // load_asset_file: file missing or unreadable
  truncated,            // the buffer ends before the header or a section does
  bad_magic,            // not an lrc asset
  unsupported_version,  // format version differs from kFormatVersion: rebake
  bad_byte_order,       // written on a machine of the other byte order
  bad_header,           // header fields inconsistent (sizes, flags, settings)
  bad_section_table,    // section missing, duplicated, misaligned, overlapping or out of range
  checksum_mismatch,    // bytes changed after baking
  bad_mesh,             // face or render-map index out of range, non-finite rest data
  bad_roi,              // ROI tables inconsistent (vertex maps, adjacency, handles, weights)
  bad_factor,  // Cholesky factor not strictly lower triangular with positive diagonal, or indices out of
               // range
  workspace_too_small,  // PoseJob: workspace smaller than pose_workspace_size()
  output_too_small,     // PoseJob: output vertex count below asset_render_vertex_count()
  bad_transform,        // PoseJob: NaN/Inf or singular/absurd handle transform; outputs untouched
  unstable_solve,  // PoseJob: a ROI's solve gave a non-finite or implausibly large result; outputs untouched
  bad_skeleton,    // skeleton, skin-weight, bind-pose or animation sections inconsistent (names, parents,
                   // transforms, influences, clips, channels, keys); the one load status of all four
};

// A short, static English description of a status ("checksum mismatch: ..."); never
// null ("unknown status" for a value outside the enum).
const char* status_message(Status status);

// Optional allocator hook for load_asset(). allocate must return memory aligned
// to at least `alignment` (a power of two <= 64) or null; deallocate(pointer, user)
// releases it. Called only by load_asset(), load_asset_file() and destroy_asset(),
// on the calling thread (the asset keeps a copy of this struct). When no allocator
// is given, or either function is null, aligned operator new/delete are used.
struct Allocator {
  void* (*allocate)(size_t size, size_t alignment, void* user) = nullptr;
  void (*deallocate)(void* pointer, void* user) = nullptr;
  void* user = nullptr;
};

struct Asset;  // opaque, immutable after load

// Validates `data[0, size)` and copies it into one allocation, which also holds
// the tables derived from it (about 57 times the file at most, sized from its
// counts). On success *out owns the asset (release with destroy_asset); on failure
// *out is null and nothing is leaked. `data` needs no alignment and may be freed
// right after the call. Safe on untrusted bytes: any corruption gives a Status,
// never a crash or a read outside `data`.
// Besides the asset, the call makes two temporary allocations, three for an asset
// with normal groups, each freed before it returns: the factor check's and dirty
// marks' scratch (max(24 * (largest free_count + 1), vertex_count + 64) bytes), the
// normal groups' check (4 bytes a group), and the sorts of finish()'s vertex order
// (16 * max(vertex_count, dirty_face_count) + 4 * vertex_count bytes).
// Returns ok; invalid_argument when `out` is null (nothing written), `data` is null
// or `size` is 0; out_of_memory when the allocator returns null; bad_header for a
// size over the loader's limit (1 TiB; SIZE_MAX / 64 on 32-bit targets) or bad
// header fields; else the first failed check: truncated, bad_magic,
// unsupported_version, bad_byte_order, bad_section_table, checksum_mismatch,
// bad_mesh, bad_roi, bad_factor, bad_skeleton (docs/format.md, "What the loader
// checks"). Thread-safe: loads on distinct threads share nothing but the allocator.
Status load_asset(const void* data, size_t size, Asset** out, const Allocator* allocator = nullptr);
// Reads the whole file at `path` (NUL-terminated, as fopen takes it) into a
// temporary buffer from the allocator and calls load_asset() on it. Adds io_error
// (missing, unreadable, a directory) and truncated (an empty file) to
// load_asset()'s statuses; invalid_argument for a null `path` or `out`.
Status load_asset_file(const char* path, Asset** out, const Allocator* allocator = nullptr);
// Releases the asset through the allocator it was loaded with. Null is fine. No
// job, query or skinning call on the asset may be running or run after it.
void destroy_asset(Asset* asset);

// Asset queries. A null asset gives 0 (counts), false or null (arrays), as in lrc.h.
uint32_t asset_vertex_count(const Asset* asset);  // welded (topological) vertices
uint32_t asset_render_vertex_count(
    const Asset* asset);                        // vertices of the render mesh (>= welded when split at seams)
uint32_t asset_face_count(const Asset* asset);  // triangles
uint32_t asset_roi_count(const Asset* asset);
uint32_t asset_handle_count(const Asset* asset);  // over all ROIs, in asset order
bool asset_is_double(const Asset* asset);         // baked with --precision double
bool asset_has_edge_weights(const Asset* asset);  // baked with --weights cotangent (EWGT section)
bool asset_has_bind_pose(
    const Asset* asset);  // a skinned bake with its bind pose (BIND): skin_linear_blend is exact LBS

// Render topology: 3 * asset_face_count() render-vertex indices, CCW.
const uint32_t* asset_render_indices(const Asset* asset);
// Render vertex r -> welded vertex (asset_render_vertex_count() entries).
const uint32_t* asset_render_to_vertex(const Asset* asset);
// Rest positions of the welded vertices, xyz (asset_vertex_count() * 3 floats;
// for double assets converted once at load time).
const float* asset_rest_positions(const Asset* asset);

// Render attributes (optional: baked when the source file has them).
// UV sets: 0 when none. asset_render_uvs(asset, s) points at set s, 2 floats (u, v,
// as the file stores them) per render vertex; null for s >= asset_uv_set_count().
uint32_t asset_uv_set_count(const Asset* asset);
const float* asset_render_uvs(const Asset* asset, uint32_t set);
// Rest tangents (glTF TANGENT): 4 floats per render vertex, unit xyz orthogonal to
// the rest normal, w = +1 or -1 (handedness: bitangent = w * cross(normal, tangent)).
// Null when the asset has none; then VertexOutput::tangents must stay null.
bool asset_has_tangents(const Asset* asset);
const float* asset_rest_tangents(const Asset* asset);
// Normal groups (render vertices sharing one normal): asset_render_vertex_count()
// entries, or null when every welded vertex is one group (smooth shading).
const uint32_t* asset_normal_groups(const Asset* asset);

// What the bake read (the INPT section, docs/format.md "Inputs"; lrc-bake writes it):
// every input file (the mesh, a glTF's external buffers, the spec or selection) with
// its size and FNV-1a 64 digest (lrc::format::fnv1a64 of its bytes), and one digest
// over all of them and the bake settings, which changes whenever an input or a
// setting does. 0 inputs and false when the asset has no INPT (an in-memory bake).
struct InputInfo {
  const char* name;  // the file's last path component (at most 47 bytes); lives as long as the asset
  uint32_t role;     // lrc::format::InputRole: 1 mesh, 2 buffer, 3 spec, 4 selection
  uint64_t size;     // bytes
  uint64_t digest;   // fnv1a64 of the file's bytes
};
// The asset's input digest and settings digest: true, each written where its
// pointer is non-null; false (nothing written) without INPT or for a null asset.
bool asset_input_digest(const Asset* asset, uint64_t* digest, uint64_t* settings_digest);
uint32_t asset_input_count(const Asset* asset);  // 0 without INPT
// Fills *out for input `input` < asset_input_count(); invalid_argument (out
// untouched) for a null asset or `out`, or `input` out of range.
Status asset_input_info(const Asset* asset, uint32_t input, InputInfo* out);

struct RoiInfo {
  const char* name;       // NUL-terminated, lives as long as the asset
  uint32_t vertex_count;  // region vertices (free + fixed + handle)
  uint32_t free_count;    // unknowns of the solve
  uint32_t handle_begin;  // first handle of this ROI in asset order
  uint32_t handle_count;
  uint64_t factor_nonzeros;
};
struct HandleInfo {
  const char* name;  // NUL-terminated, lives as long as the asset
  uint32_t roi;      // owning ROI
  uint32_t vertex_count;
  float pivot[3];            // p in x_h = A (x_h_rest - p) + p + t
  const uint32_t* vertices;  // vertex_count welded vertex indices of the handle, owned by the asset
};
// Fills *out for ROI `roi` < asset_roi_count() (its handles are handle_begin ..
// handle_begin + handle_count - 1 in asset order). Returns ok, or invalid_argument
// (out untouched) for a null asset or `out`, or `roi` out of range.
Status asset_roi_info(const Asset* asset, uint32_t roi, RoiInfo* out);
// Fills *out for handle `handle` < asset_handle_count(); the pivot is rounded to
// float from the file's double. Returns ok, or invalid_argument (out untouched) for
// a null asset or `out`, or `handle` out of range.
Status asset_handle_info(const Asset* asset, uint32_t handle, HandleInfo* out);
// "roi/handle" -> handle index in asset order, or -1 when absent, without a slash,
// or for a null asset or name. Linear in the handle count: look names up once at
// load time, not per frame.
int32_t find_handle(const Asset* asset, const char* roi_slash_handle);

// One gameplay handle's transform for this frame.
// Frames: F_h = A F_h_rest. Positions: x_h = A (x_h_rest - pivot) + pivot + translation.
// `rotation_vector` (axis * angle in radians) is consulted only by Blend::rotation
// and only when `has_rotation_vector` is 1: it lets one step rotate by more than
// 180 degrees (a matrix cannot say 315 degrees). The helpers below keep A and the
// rotation vector consistent. Same layout as the C lrc_handle_transform (the C
// API passes an array of those straight through).
//
// What PoseJob accepts (one rule, whichever helper or field filled the struct;
// otherwise Status::bad_transform): every value finite; |A_ij| <= 1e4;
// |translation_i| <= 1e7; |rotation_vector_i| <= 1e3 when it is used;
// det(A) > 1e-9 |A|_F^3 (no mirror, not near-singular for its size); and the
// uniform scale |A|_F / sqrt(3) >= 1e-7. has_rotation_vector other than 0 or 1 is
// Status::invalid_argument.
// The default value is the identity (A = I, no translation, no rotation vector).
struct HandleTransform {
  // A, 3x3 row-major: linear[3 * row + column]. Unlike the 4x4 joint matrices of
  // the skeleton API below, which are column-major (m[4 * column + row]); the
  // joint helpers (handle_transforms_from_joint_worlds ...) write A row-major.
  float linear[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  float translation[3] = {0, 0, 0};
  float rotation_vector[3] = {0, 0, 0};
  // Informational, never read: PoseJob takes the transform from `linear` alone.
  // The helpers record the uniform scale they folded into A (transform_axis_angle's
  // and transform_quaternion's `scale`, the cube root of det(A) from the joint
  // helpers; 1 from transform_identity and transform_matrix) for a caller that
  // wants it back without a decomposition. It stays because removing it would
  // change the size and offsets of the C lrc_handle_transform (the C ABI).
  float scale = 1.0f;
  uint8_t has_rotation_vector = 0;  // 0 or 1 (fixed width: the C struct is the same)
  // 0 or 1 (else Status::invalid_argument). 1: only the position is given:
  // `linear` and `rotation_vector` are ignored (and not checked), the handle keeps
  // its rest shape rigidly and its pivot goes to pivot + translation. Its rotation
  // is inferred: for the LRC solve, the swing that carries the direction from the
  // ROI's fixed-boundary centroid to the pivot onto the direction to the target;
  // then, each refinement iteration (PoseJob::iterations), the best rotation about
  // the pivot fitting the handle's one-ring. Use it with iterations > 0.
  uint8_t position_only = 0;
};

// The helpers are pure functions of their arguments (any thread, no allocation).
HandleTransform transform_identity();  // A = I, no translation: HandleTransform()
// A = scale * R(axis, angle); axis need not be unit length. A zero, null or
// non-finite axis gives NaN fields, so PoseJob reports bad_transform (Status has
// no finer value: check the axis before the call to tell the cases apart).
// Sets the rotation vector (has_rotation_vector = 1); translation may be null (zero).
HandleTransform transform_axis_angle(const float axis[3], float angle_radians, float scale = 1.0f,
                                     const float translation[3] = nullptr);
// Quaternion (x, y, z, w), normalized inside. A null, zero, NaN or Inf quaternion
// gives NaN fields, so PoseJob reports bad_transform (never a silent identity).
// As transform_axis_angle of its axis and angle, taken the shorter way round.
HandleTransform transform_quaternion(const float quaternion_xyzw[4], float scale = 1.0f,
                                     const float translation[3] = nullptr);
// Any 3x3 linear map, row-major (non-null), copied into A; translation may be null
// (zero). Blend::rotation takes its polar rotation (<= 180 degrees). Whether PoseJob
// accepts it is the rule above.
HandleTransform transform_matrix(const float linear_row_major[9], const float translation[3] = nullptr);

enum class Blend : uint32_t {
  // The paper's method: per-vertex frame transform M_i = I + sum_k s_ik (A_k - I),
  // followed by nearest-rotation normalization when every handle's A is a rotation.
  linear = 0,
  // Rotation-aware: M_i = exp(sum_k s_ik log R_k) times the linearly blended
  // stretch. Spreads a bend evenly (no kink at large angles), takes > 180 degrees.
  rotation = 1,
};

enum class Normalize : uint32_t {
  automatic = 0,  // polar-normalize in Blend::linear when every A is a rotation (the paper's Sec. 4)
  never = 1,      // keep the raw linear frames (the pipeline is then linear in A and t)
  always = 2,     // polar-normalize every vertex transform
};

// PoseJob::iterations: at most this many; the recommended count is kRecommendedIterations.
constexpr uint32_t kMaxIterations = 1000;
constexpr uint32_t kRecommendedIterations = 3;
// Refinement to convergence (PoseJob::tolerance): the recommended tolerance, and
// the iteration cap lrc-pose --refine runs it under (docs/runtime.md).
constexpr float kRecommendedTolerance = 3e-3f;
constexpr uint32_t kConvergeIterationCap = 50;
// PoseJob::acceleration: the largest history, and the one measured (benchmarks.md).
constexpr uint32_t kMaxAcceleration = 8;
constexpr uint32_t kRecommendedAcceleration = 5;

// Bytes of caller workspace a PoseJob on `asset` needs (independent of the frame;
// 0 for a null asset): per ROI vertex its displacement and frame transform (52
// bytes for float assets, 96 for double; the welded positions and normals that
// finish() needs reuse the transforms' bytes), plus a little per handle and ROI. Already a multiple of
// kWorkspaceAlignment: pass it to an aligned allocator as is, no rounding needed.
size_t pose_workspace_size(const Asset* asset);
// The same with PoseJob::acceleration = m (m = 0: the size above): per ROI also
// (2 m + 3) displacement rows of its free vertices, the frame transforms of all its
// vertices, a rotation per handle and (m + 1) m doubles (float: 16 (2 m + 3) bytes
// per free vertex and 36 per ROI vertex; m = 5: 244 a vertex against 52). 0 for a
// null asset or m > kMaxAcceleration.
size_t pose_workspace_size(const Asset* asset, uint32_t acceleration);
constexpr size_t kWorkspaceAlignment = 64;

// Output vertex buffer: interleaved or separate, `stride` in bytes (>= 12).
// Render vertex r's position goes to (char*)positions + r * position_stride.
// normals may be null (then normal_stride is ignored). Normals are area-weighted
// per normal group: hard edges and flat-shaded faces of the source stay so; an
// asset with authored normals (ANRM) gets them instead, turned by the deformation
// (docs/runtime.md "Authored normals"), recomputed ones only where none was authored.
// tangents (opt-in, null by default: then nothing is computed for them) takes 4
// floats per render vertex (xyz, w = the rest handedness), stride >= 16; only for
// an asset with tangents (asset_has_tangents(), else Status::invalid_argument).
// Each is the rest tangent rotated by its vertex's solved frame rotation (the
// polar rotation of M_i), then made orthogonal to the posed normal (Gram-Schmidt).
struct VertexOutput {
  float* positions = nullptr;
  size_t position_stride = 3 * sizeof(float);
  float* normals = nullptr;
  size_t normal_stride = 3 * sizeof(float);
  size_t vertex_count = 0;  // capacity in render vertices, >= asset_render_vertex_count()
  float* tangents = nullptr;
  size_t tangent_stride = 4 * sizeof(float);
};

// One joint's twist for PoseJob::twists (handle_transforms_and_twists_from_joints()
// writes them; lrc.hpp "Skeleton" and docs/skins.md "Twist"). 3x4 matrices are
// row-major affine maps (m[4 * row + column], column 3 the translation). For an
// asset with twist fields (asset_has_twist()), finish() moves each welded vertex v
// after the solve by `whole` of its base joint, then by the fraction g of each of
// its entries' joints (k increasing): p = frame R_z(g angle) inverse p.
struct JointTwist {
  float whole[12];    // C_j: the whole twists of j's chain, so that W_j = C_j W'_j (W' the swing-only pose)
  float frame[12];    // Z_j: the bone frame in world space, its z axis along the bone (identity: no twist)
  float inverse[12];  // Z_j^-1
  float angle;        // theta_j, radians: the twist about the bone, continuous past 180 degrees
};

// The per-frame job: const inputs, mutable outputs, caller-owned workspace.
// run() validates (validate()), then per ROI blends the handle transforms into
// per-vertex transforms M_i = I + sum_k s_ik (A_k - I) (s: the baked harmonic
// weights), normalizes, builds the position right-hand side and runs forward/back
// substitution with the ROI's Cholesky factor, and checks the result (finite and
// within a bound a genuine factor cannot exceed, else Status::unstable_solve);
// everything is computed in the workspace. Only then does it write every render
// vertex (positions outside all ROIs are the rest positions) and area-weighted
// normals. No allocation, no exceptions. On any error the outputs are left untouched.
struct PoseJob {
  const Asset* asset = nullptr;
  const HandleTransform* handles = nullptr;  // asset_handle_count() entries
  size_t handle_count = 0;
  Blend blend = Blend::linear;
  Normalize normalize = Normalize::automatic;
  void* workspace = nullptr;  // kWorkspaceAlignment-aligned
  size_t workspace_size = 0;
  VertexOutput output;
  // As-rigid-as-possible refinement (docs/math-notes.md, "Refinement"): after the LRC solve, this
  // many local/global iterations on the ROI's baked factor (0: the paper's
  // one-shot result, bit for bit; at most kMaxIterations). Each iteration fits a
  // rotation to every free vertex's edge fan, refits position-only handles,
  // rebuilds the right-hand side and substitutes again (docs/runtime.md).
  uint32_t iterations = 0;
  // Refinement until converged: 0 (the default) runs exactly `iterations`. Above
  // 0, `iterations` is the cap and a ROI stops refining at the first iteration
  // that lowered its ARAP energy (docs/math-notes.md, "Refinement"; over the free vertices' edge
  // fans, at the rotations that gave the positions) by less than tolerance times
  // its value, or raised it; the positions are then those of the last completed
  // iteration, bit for bit what `iterations` = iterations_used(roi) with tolerance
  // 0 gives. Measuring the energy costs about a tenth of an iteration, and the
  // stop is decided in an iteration's local step, before its solve.
  // kRecommendedTolerance (3e-3) with a cap of kConvergeIterationCap is what
  // `lrc-pose --refine` runs. Finite and >= 0, else Status::invalid_argument.
  float tolerance = 0;
  // Warm start across frames: 0 (the default) or 1 (else Status::invalid_argument).
  // With 1 and iterations > 0, a ROI whose last solve on this workspace was refined
  // successfully (same asset, same instance: the caller keeps one workspace per
  // instance) skips the one-shot solve and refines from that solution: its positions,
  // and a position-only handle's fitted rotation; the rotation fit starts from this
  // frame's blended frames. A ROI without such a solve (the workspace's first frame,
  // after an idle frame, a failed solve or a one-shot frame) is solved as with 0.
  // For frames close to the last (a drag, an animation), this needs fewer iterations
  // to the same tolerance (docs/benchmarks.md); the result then depends on the frames
  // before, not only on this frame's handles.
  uint32_t warm_start = 0;
  // Anderson acceleration of the refinement: 0 (the default) runs the over-relaxed
  // alternation above, bit for bit. m in 1..kMaxAcceleration runs AA(m) on the plain
  // one (docs/runtime.md, math-notes.md): the free positions are mixed with the last
  // m iterations' to the least residual; a mix whose energy (at rotations fitted to
  // it) is not below the last accepted one, or with a tolerance not by that fraction,
  // is replaced by the plain iterate (one more local step), so the accepted energies
  // do not rise and the tolerance stop is read there. Opt-in: fewer iterations to a
  // tolerance, about equal time at a fixed count (docs/benchmarks.md). Needs the
  // workspace of pose_workspace_size(asset, m), else Status::workspace_too_small;
  // above kMaxAcceleration, Status::invalid_argument.
  uint32_t acceleration = 0;
  // Twists after the solve (docs/skins.md "Twist"): null (the default) gives the
  // solve's positions as they are, bit for bit. Else twist_count records, one per
  // joint (asset_joint_count(), else Status::invalid_argument; null needs 0), as
  // handle_transforms_and_twists_from_joints() writes them beside the swing-only
  // handles. On an asset with twist fields (asset_has_twist()) finish() applies them
  // to the welded positions before the normals are made; without, they are checked
  // and ignored. Each record: every value finite, matrix entries within 1e18,
  // the 3x3 parts' determinants > 0 and |angle| <= 1e3, else Status::bad_transform.
  const JointTwist* twists = nullptr;
  size_t twist_count = 0;

  // The refinement iterations ROI `roi` ran in this frame (those whose solve
  // completed: at most `iterations`), from solve_roi(roi) (or run()) until the next
  // begin(); 0 after a successful begin() until the ROI's solve, for an idle ROI or
  // a one-shot job; 0 for `roi` out of range or a job without a usable workspace.
  // Before the workspace's first begin() its value is unspecified.
  uint32_t iterations_used(uint32_t roi) const;

  Status validate() const;
  // The single job: begin(), solve_roi(r) for every ROI in order, finish() (the
  // first error stops it and is returned).
  Status run() const;

  // The split job, for an engine's job system: the same frame as run(), bit for
  // bit, as 1 + asset_roi_count() + 1 tasks on one workspace:
  //   begin()        validate(), then marks every ROI pending in the workspace;
  //   solve_roi(r)   ROI r's solve (or nothing, when all its handles are at rest),
  //                  in ROI r's own slice of the workspace; records its Status there;
  //   finish()       refuses unless begin() ran and every ROI's solve_roi() returned
  //                  ok since; then the welded positions, normals and the scatter to
  //                  `output`, the only step that writes the outputs.
  // Ordering: begin() happens-before every solve_roi(), and every solve_roi()
  // happens-before finish() (the job system's dependencies give this; the runtime
  // takes no lock and allocates nothing). What may run at the same time:
  //   * solve_roi() of DISTINCT ROIs of one instance (one job, one workspace), on
  //     any threads; never two calls with the same ROI, and never begin()/finish()
  //     of that workspace alongside anything else on it;
  //   * any calls of jobs on distinct workspaces and outputs, sharing one Asset
  //     and (read-only) one handle array.
  // The job's fields (and the handle array's contents) must not change between
  // begin() and finish(). Errors: begin() returns what validate() returns; a
  // refused begin() makes solve_roi() and finish() refuse (invalid_argument) until
  // the next successful begin(). solve_roi(r) returns invalid_argument for r out of
  // range, without a begin() or when r was already solved this frame, and
  // unstable_solve when its guard fails. finish() returns invalid_argument when a
  // ROI was not solved (or without begin()), the failed ROI's Status (the lowest
  // failing ROI) when one failed, output_too_small / invalid_argument for a bad
  // `output`; on every error the outputs are untouched. After a successful
  // finish() the next frame starts with begin() again (a second finish() refuses).
  Status begin() const;
  Status solve_roi(uint32_t roi) const;
  Status finish() const;

  // The batch job: jobs[i].solve_roi(roi) for every i, with the same bits and the
  // same Status recorded in each workspace, but for float assets the substitution
  // of up to 8 jobs is one pass over ROI roi's factor (each factor entry read once
  // for their 3 x 8 right-hand sides; docs/benchmarks.md). For crowds: instances of
  // one asset, each with its own job, handles, modes and workspace (begun), none
  // in the batch twice. Refinement iterations (PoseJob::iterations) then run per
  // job; double assets are solved one job after the other. Returns the first
  // failing job's Status (invalid_argument for a job of another asset, not begun
  // or with ROI roi already solved; that job's workspace is left as it was), or ok.
  // May run beside solve_roi()/solve_roi_batch() of other ROIs of the same jobs.
  static Status solve_roi_batch(const PoseJob* jobs, uint32_t count, uint32_t roi);
};

// ---- Skeleton of a skinned asset (docs/runtime.md "Skeleton") ----
// A skinned bake keeps the character's skeleton (the optional SKEL section) and
// the skin weights of every welded vertex (SKIN). World space is the space of the
// rest positions (what a viewer displays); joint world matrices live in it.
// Matrices in this API are 4x4, column-major as glTF and most engines store them
// (m[4 * column + row]; the translation is m[12..14]), affine; HandleTransform's
// 3x3 `linear` is row-major.
// Every call below takes a loaded asset; on an asset without a skeleton the
// queries give 0 or -1 and the other calls Status::invalid_argument. All are
// allocation-free and thread-safe on one asset (see the top of this header); on an
// error they write nothing, except where a call says what it leaves in world_out.

// A joint's local transform: world = parent_world * T * R * S (glTF node order).
struct JointLocal {
  float translation[3] = {0, 0, 0};
  float rotation[4] = {0, 0, 0, 1};  // quaternion x, y, z, w; normalized inside
  float scale[3] = {1, 1, 1};
};

struct JointInfo {
  const char* name;        // NUL-terminated, lives as long as the asset
  int32_t parent;          // -1 for a root; always smaller than the joint's own index
  int32_t handle;          // the handle the joint drives (asset order), -1 when none
  JointLocal rest;         // the rest local transform
  float inverse_bind[16];  // the skin's inverse bind matrix (column-major), for the engine's own skinning
  float rest_world[16];    // rest world matrix (column-major)
};

// Joint count (0 for an asset without skeleton or a null asset). Joints are in
// parent-before-child order.
uint32_t asset_joint_count(const Asset* asset);
// Fills *out for joint `joint` < asset_joint_count(): name, parent, driven handle,
// rest local transform (rounded to float from the file's double) and the inverse
// bind and rest world matrices (column-major). Returns ok, or invalid_argument (out
// untouched) for a null asset or `out`, an asset without skeleton, or `joint` out
// of range.
Status asset_joint_info(const Asset* asset, uint32_t joint, JointInfo* out);
// Joint index by (exact, case-sensitive) name, or -1 when absent, for a null asset
// or name, or an asset without skeleton. Linear in the joint count.
int32_t find_joint(const Asset* asset, const char* name);
// The fixed world matrix above the skeleton's roots (column-major; identity when
// the skin has no non-joint ancestors) into out[0..15]. Returns ok, or
// invalid_argument (out untouched) for a null asset or `out`, or an asset without
// skeleton.
Status asset_skeleton_above_roots(const Asset* asset, float out[16]);
// The rest local transform of every joint into out[0, count) (rounded to float):
// the starting point for sample_animation() or for joint edits. Returns ok, or
// invalid_argument (out untouched) for a null asset or `out`, an asset without
// skeleton, or `count` other than asset_joint_count().
Status joint_rest_locals(const Asset* asset, JointLocal* out, size_t count);

// Forward kinematics: `locals` (asset_joint_count() entries) -> joint world
// matrices, 16 floats per joint (column-major), computed in double from the
// stored hierarchy and above_roots. Returns invalid_argument for a null pointer,
// an asset without skeleton or `joint_count` other than asset_joint_count();
// bad_transform (world_out untouched) for a local with a non-finite value, a zero
// quaternion or a scale not in (0, 1e4]; and bad_transform for a world matrix that
// overflows float (a chain of large scales: 1e4 over 10 joints is 1e40), world_out
// then holding identity matrices, never a non-finite value.
Status joint_world_matrices(const Asset* asset, const JointLocal* locals, size_t joint_count,
                            float* world_out);

// Handle transforms from the engine's joint world matrices (16 floats per joint,
// column-major): for each handle driven by joint j, D = W_j * W_j_rest^-1,
// A = D's linear part, translation = D(pivot) - pivot, and the rotation vector of
// D's rotation with angle in [0, 180] degrees (has_rotation_vector = 1), and
// `scale` the cube root of det(A). Handles no joint drives are left as they are.
// A matrix cannot tell 270 degrees from -90: for twists beyond 180 use
// handle_transforms_from_joints. Returns invalid_argument for a null pointer, an
// asset without skeleton, `joint_count` other than asset_joint_count() or
// `handle_count` other than asset_handle_count(); bad_transform for a driving
// joint's matrix with a value not finite or beyond 1e7, or mirrored or singular
// (handles untouched).
Status handle_transforms_from_joint_worlds(const Asset* asset, const float* joint_worlds, size_t joint_count,
                                           HandleTransform* handles, size_t handle_count);

// Forward kinematics and handle transforms from joint local transforms, with
// rotation vectors that go beyond 180 degrees. Writes the joint world matrices
// (16 floats per joint) and, per joint, the world rotation vector of its delta
// D_j = W_j W_j_rest^-1 (3 floats per joint), then the driven handles as above.
// The local rotation vector of joint j: its local delta q_rest^-1 q (the rotation
// applied after the rest rotation) as the rotation vector, among theta n + 2 pi k n,
// nearest the joint's entry of `unwrap`; the quaternion's sign is ignored (a clip's
// keys and the rest rotation may lie on opposite hemispheres). `unwrap` is
// caller-owned state, 3 floats per joint (the local rotation vectors, radians, in
// the joint's rest frame), read and then overwritten with this frame's vectors:
// carry it from frame to frame so that a joint the motion turns past 180 degrees
// (in steps below 180) keeps turning. Zero-filled it is the rest pose: a joint is
// read as the rotation nearest rest. Null is the same as zeros every frame
// (stateless: every joint within 180 degrees of rest). A caller that means a turn
// past 180 degrees in one step writes it there (axis * angle, the axis in the
// joint's frame, as a joint edit q_rest * R(axis, angle) means it). Reset it
// (zeros) when a clip starts over or jumps; an entry not finite or beyond 1e3 is
// Status::bad_transform. In world axes that is c_j = R(W_j_rest) * local vector,
// carried by the parent's delta: the estimate r_p + R(D_p) c_j, with r_p the
// parent's vector (zero above a root). The stored vector is the rotation vector of
// D_j's rotation (so it agrees with A exactly) nearest that estimate, among
// theta n + 2 pi k n. Exact for twists about one axis along the chain; for mixed
// bends within 180 degrees it is the principal vector.
// Returns invalid_argument for a null asset, locals, handles, world_out or
// rotation_vectors_out, an asset without skeleton, or a count other than the
// asset's; bad_transform as joint_world_matrices() for the locals (world_out as it
// says), and for a world matrix handle_transforms_from_joint_worlds() would refuse
// or an `unwrap` entry not finite or beyond 1e3 (world_out then holds the forward
// kinematics). On every error the handles and `unwrap` are untouched.
Status handle_transforms_from_joints(const Asset* asset, const JointLocal* locals, size_t joint_count,
                                     float* world_out, float* rotation_vectors_out, HandleTransform* handles,
                                     size_t handle_count, float* unwrap = nullptr);

// True when the asset carries twist fields (the optional TWST section, written by
// a skinned bake): its joints' twists about their bones are applied after the solve
// (PoseJob::twists) instead of through it. False for a null asset.
bool asset_has_twist(const Asset* asset);

// handle_transforms_from_joints() with each joint's rotation split into swing and
// twist (docs/skins.md "Twist"), for an asset with twist fields: per split joint j
// (one with a twist child c), u_j = S_j t_c normalized (S_j its local scale, t_c
// the child's local translation), the twist angle theta_j of its unwrapped local
// delta about u_j (continuous past 360 degrees: the unwrap state carries it), and
// the swing s_j = d_j R(u_j, theta_j)^-1. The handles and rotation_vectors_out are
// those of the swing-only skeleton (local rotations q_rest s_j; translations and
// scales as given); world_out is the full pose's forward kinematics (what LBS, DQS
// and the engine's own skinning need), bit for bit joint_world_matrices(). `unwrap`
// as handle_transforms_from_joints() (it holds the full local vectors). twists_out
// (twist_count = asset_joint_count() records) gets per joint Y_j = W_parent T_j
// R(q_rest s_j), the twist map Tw_j = Y_j R(u_j, theta_j) Y_j^-1, C_j = Tw_j
// C_parent (identity above a root) and Z_j = Y_j B_j (B_j orthonormal, z = u_j);
// records of unsplit joints have the identity frame and angle 0. On an asset
// without twist fields it is handle_transforms_from_joints() (the same bits) and
// every record is the identity (twists that do nothing). Errors: as
// handle_transforms_from_joints(), plus invalid_argument for a null twists_out or
// a twist_count other than the joint count, and bad_transform when the swing-only
// skeleton's forward kinematics fails (world_out then holds the full pose); on
// every error handles and `unwrap` are untouched and twists_out holds identity
// records (untouched on invalid_argument).
Status handle_transforms_and_twists_from_joints(const Asset* asset, const JointLocal* locals,
                                                size_t joint_count, float* world_out,
                                                float* rotation_vectors_out, HandleTransform* handles,
                                                size_t handle_count, JointTwist* twists_out,
                                                size_t twist_count, float* unwrap = nullptr);

// Linear blend skinning, the engines' classic method, for comparison: with the
// asset's bind pose (BIND, written by every skinned bake; asset_has_bind_pose()),
// exact glTF skinning x = sum_j w_j W_j IB_j x_bind, n = normalize(sum_j w_j A_j
// n_bind) (A_j the linear part of W_j IB_j, n_bind the bind pose's normals), from
// the joint world matrices W_j, the inverse binds IB_j and the skin weights (SKIN).
// Without BIND (a skinned asset may lack it), of the rest positions: x = sum_j w_j
// D_j x_rest with D_j = W_j W_j_rest^-1, which is LBS only when the rest pose is
// the bind pose. An asset with normal groups (hard edges, flat-shaded glTF primitives)
// gets per render vertex its group's rest normal turned by the blended
// rest-to-pose deltas D_j, as an engine skins an authored per-corner normal, so flat
// stays flat; where the asset has an authored normal (ANRM) that normal takes the
// group's place. Needs skin_workspace_size() bytes of 64-aligned
// workspace; writes every render vertex. Returns invalid_argument when the asset
// has no skin weights, for a null asset, joint_worlds, workspace or
// output.positions, a misaligned workspace, a stride below 12 or `joint_count`
// other than asset_joint_count(); workspace_too_small; output_too_small (the
// output's vertex_count below asset_render_vertex_count()); bad_transform for a
// joint matrix with a value not finite or beyond 1e7, or mirrored or singular.
// Outputs untouched on every error. skin_workspace_size(): the bytes it needs, a
// multiple of kWorkspaceAlignment (0 for a null asset or one without skin weights).
size_t skin_workspace_size(const Asset* asset);
Status skin_linear_blend(const Asset* asset, const float* joint_worlds, size_t joint_count, void* workspace,
                         size_t workspace_size, const VertexOutput& output);

// Dual quaternion skinning (Kavan et al. 2008), the engines' answer to LBS's candy
// wrapper and a far-LOD fallback: the same inputs, contract and workspace as
// skin_linear_blend (skin_workspace_size() bytes, 64-aligned; every render vertex
// written; nothing written on an error). Per joint its skinning matrix (W_j IB_j on
// the bind pose, D_j on the rest pose without BIND) as a unit dual quaternion of its
// rotation (the linear part over the cube root of its determinant) and translation,
// plus that uniform scale. Per vertex the joints' dual quaternions, each on the
// hemisphere of the vertex's strongest joint (antipodality: the shorter arc), blended
// by the skin weights and normalized; the position is that rigid motion applied to
// the bind position scaled by the blended uniform scale, so a vertex on one joint
// moves exactly as under LBS, and at rest or under one rigid motion of the whole
// skeleton DQS equals LBS. Non-uniform scale and shear of a joint are not
// represented (its rotation part is then approximate). Normals: the bind normal
// turned by the blended rotation (normal groups: the group's rest normal turned by
// the blend of the rest-to-pose deltas, as skin_linear_blend does; an authored
// normal in the group's place where the asset has one).
Status skin_dual_quaternion(const Asset* asset, const float* joint_worlds, size_t joint_count,
                            void* workspace, size_t workspace_size, const VertexOutput& output);

}  // namespace lrc

// What lrc-pose and lrc-pose-gltf share: their pose flags parsed into one options
// struct, the pose built from them on a loaded asset (joint edits, a clip, handle
// edits), and the job run (one instance, a crowd, or a classic skinning). Each tool's
// main() adds its outputs. Errors throw CliError; main() reports it (report_error).
#pragma once

#include "lrc/lrc.hpp"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace lrc::tools {

// A command-line failure: a message that starts with "usage" exits 2, any other 1.
struct CliError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail(const std::string& message);  // throws CliError
// Prints "TOOL: message" to stderr (capped at 16 KB) and returns the exit status.
int report_error(const char* tool, const std::string& message);
// A name or value from the command line as a message quotes it: at most 64 bytes.
std::string shown(const std::string& s);

struct JointEdit {
  std::string name;
  double axis[3] = {0, 0, 1};
  double degrees = 0;
  bool has_rotation = false;
};

struct HandleEdit {
  std::string name;  // ROI/HANDLE
  double linear[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double axis[3] = {0, 0, 1};
  double degrees = 0;
  bool axis_angle = false, absolute_def = false, free_rotation = false;
  double scale = 1;
  double translate[3] = {0, 0, 0};
};

struct PoseOptions {
  std::string asset_path, out_path, source_path, source_mesh;
  std::vector<HandleEdit> edits;
  std::vector<JointEdit> joint_edits;
  bool blend_given = false;
  bool lbs = false, dqs = false;  // a classic skinning (dqs: dual quaternion), not lrc
  bool twist = true;              // --twist on|off: the twist stage on an asset with twist fields
  std::string animation;
  double animation_time = 0;
  bool time_given = false;
  Blend blend = Blend::linear;
  Normalize normalize = Normalize::automatic;
  int repeat = 0, instances = 1, threads = 1;
  bool batch = false;
  uint32_t iterations = 0;
  float tolerance = 0;
  std::vector<std::string> inputs;  // every file read (--def, the asset, the source), which -o must not name
  bool single() const { return instances == 1 && threads == 1 && !batch; }
};

struct PoseTool {
  const char* name;      // "lrc-pose": --version and messages
  const char* usage;     // --help and usage errors
  const char* required;  // the message when the asset or -o is missing
};

// Parses the command line (after SplitFlagValues). False when --help or --version
// was printed (exit 0). Refuses an -o that names an input.
bool parse_pose_options(int argc, char** argv, const PoseTool& tool, PoseOptions& o);

struct AssetDeleter {
  void operator()(Asset* a) const { destroy_asset(a); }
};
using AssetPtr = std::unique_ptr<Asset, AssetDeleter>;
AssetPtr load_pose_asset(const PoseOptions& o);

// The pose: the handles' transforms and, for a skinned asset, the joints' world matrices.
struct Pose {
  std::vector<HandleTransform> transforms;
  std::vector<float> joint_worlds;  // 16 a joint, column-major
  Blend blend = Blend::linear;      // o.blend, or rotation when joints drive the handles
  std::vector<JointTwist> twists;   // one a joint with the twist stage (PoseJob::twists), else empty
};
Pose build_pose(const Asset* asset, const PoseOptions& o);

struct FreeDeleter {
  void operator()(void* p) const;
};

// The posed render vertices and the job that posed them (its workspace owned here).
struct Posed {
  std::vector<float> positions, normals, tangents;  // tangents: only when asked for and baked
  std::unique_ptr<void, FreeDeleter> workspace;
  PoseJob job;
};

// Poses `o.repeat` times (at least once) as the flags say, prints the refinement's
// iterations and, with --repeat, the per-frame median. `want_tangents`: a glTF output.
void run_pose(const Asset* asset, const PoseOptions& o, const Pose& pose, bool want_tangents, Posed& posed);

}  // namespace lrc::tools

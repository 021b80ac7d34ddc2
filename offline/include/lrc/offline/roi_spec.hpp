// Regions of interest and their gameplay handles (docs/roi-spec.md): the JSON
// spec beside a mesh, and the deformation benchmark's per-vertex .sel format.
#pragma once

#include "lrc/offline/mesh.hpp"
#include "lrc/offline/topology.hpp"

#include <optional>
#include <string>
#include <vector>

namespace lrc::offline {

struct HandleSpec {
  std::string name;
  std::vector<uint32_t> vertices;        // sorted, unique
  std::optional<Eigen::Vector3d> pivot;  // default: centroid of the handle's rest positions
};

struct RoiSpec {
  std::string name;
  std::vector<uint32_t> region;  // sorted, unique: the vertices that may move (handles included)
  std::vector<HandleSpec> handles;
};

// Parses and resolves a JSON spec against the mesh. Throws Error naming the
// problem and where ("spec.json: rois[0].handles[1].select: sphere selects no vertex").
// `rig`: the mesh's skin (ImportedMesh::rig), for {"joint": ...} selections; without
// one (or empty) such a selection is an error naming the joint.
// `handles`: SpecHandles::optional lets a ROI list no handle (`lrc-bake --rig skin
// --spec`: the skin's joints give them, rig_rois_from_skin()).
enum class SpecHandles { required, optional };
std::vector<RoiSpec> parse_roi_spec(const std::string& json_text, const Mesh& mesh, const Topology& topology,
                                    const std::string& source_name = "spec", const Rig* rig = nullptr,
                                    SpecHandles handles = SpecHandles::required);
std::vector<RoiSpec> read_roi_spec_file(const std::string& path, const Mesh& mesh, const Topology& topology,
                                        const Rig* rig = nullptr,
                                        SpecHandles handles = SpecHandles::required);

// The survey benchmark's .sel: '#' comments, then one integer per vertex
// (0 fixed, 1 region, 2 handle). One ROI "roi" (labels 1 and 2) with one handle
// "handle" (label 2) whose pivot is the origin, as the .def matrices expect.
RoiSpec parse_sel(const std::string& text, const Mesh& mesh, const std::string& source_name = "sel");
RoiSpec read_sel_file(const std::string& path, const Mesh& mesh);

// What every vertex of the mesh is for one ROI (lrc-math.md §4).
struct RoiRoles {
  enum Role : uint8_t { outside = 0, free = 1, fixed = 2, handle = 3 };
  std::vector<uint8_t> role;            // per mesh vertex
  std::vector<int32_t> handle_of;       // per mesh vertex: handle index within the ROI, or -1
  std::vector<Eigen::Vector3d> pivots;  // per handle (defaults resolved)
  std::vector<std::string> warnings;    // e.g. a handle vertex on the fixed boundary
  size_t free_count = 0, fixed_count = 0, handle_vertex_count = 0;
};

// Fixed set = region vertices with a neighbour outside the region (for .sel, the
// region's neighbours labelled 0 are outside, so the same rule applies). A vertex
// both fixed and handle is a handle (warning). Throws Error for an empty handle,
// a handle vertex outside its region, a vertex in two handles, no free vertex, or a
// free component with no constrained neighbour (the system would be singular).
RoiRoles classify_roi(const RoiSpec& roi, const Mesh& mesh, const Topology& topology);

}  // namespace lrc::offline

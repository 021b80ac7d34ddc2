// Topology repair for pose sets: a plan decided once from a reference mesh's
// connectivity and applied index-for-index to every pose of that connectivity, so
// the repaired poses still satisfy same_connectivity() (docs/morph.md, "Repair").
//
//   const MeshRepair plan = plan_repair(a);     // from A's faces (and A's positions
//   Mesh a2 = apply_repair(plan, a);            //  only to orient closed components)
//   Mesh b2 = apply_repair(plan, b);            // throws Error unless B has A's faces
//
// The plan never moves a vertex and never adds a triangle. In order:
//   0. with RepairOptions::weld_exact_duplicates, welds each used vertex whose position
//      (and, given a rig, skin influences and bind position) is bit-identical to a
//      lower one's onto the lowest such vertex; the welded vertex stays, unused;
//   1. drops faces with a repeated vertex index (zero area by construction), and with
//      RepairOptions::drop_zero_area_faces those validate_mesh() finds of zero area;
//   2. duplicates (faces with the same three vertices): each group keeps one face or
//      none, whichever leaves its three edges with fewer edges of 3+ faces, then
//      fewer boundary edges, counting the edges' faces outside every duplicate
//      group (ties keep one). An oppositely oriented pair glued to the surface on
//      one or two edges is a zero-volume fin and goes entirely; a surface triangle
//      written twice keeps one copy;
//   3. orients each component (faces connected through edges with exactly two
//      faces) consistently, by a breadth-first walk from its lowest face: a closed
//      component (no boundary edge) is turned to positive signed volume in the
//      reference pose, an open one keeps the orientation of most of its faces
//      (ties: its lowest face's);
//   4. splits vertices: faces are glued at a vertex across an edge with two
//      consistently oriented faces, and across an edge of 3+ faces in pairs of
//      opposite direction (same component first, then by face index); each fan of
//      glued faces beyond the one holding the vertex's lowest face gets a new vertex
//      (a copy of the old one's position in every pose). This splits bowtie
//      vertices, detaches the extra sheets of non-manifold edges and cuts a
//      non-orientable component open where its orientation conflicts (a Moebius
//      strip one triangle wide becomes a band).
// What it cannot fix (an edge whose fans stay connected elsewhere, so it still has
// 3+ faces or two faces running it the same way; zero-area faces of the reference)
// is listed in `remaining`; boundary loops are reported but kept (lrc handles open
// fans). Deterministic: everything is decided in index order.
#pragma once

#include "lrc/offline/mesh.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lrc::offline {

// What plan_repair() may do beyond its default steps (lrc-morph uses the defaults;
// lrc-bake --repair turns both on).
struct RepairOptions {
  bool weld_exact_duplicates = false;
  bool drop_zero_area_faces = false;
  // With weld_exact_duplicates: a skinned mesh's rig (may be null); vertices weld
  // only when their influences and bind positions are identical too.
  const Rig* rig = nullptr;
};

// lrc-bake --repair's options: both steps on, welding through the import's rig.
RepairOptions bake_repair_options(const ImportedMesh& imported);

struct MeshRepair {
  // What the plan was made for; apply_repair() checks a pose against these.
  size_t original_vertex_count = 0;
  std::vector<Face> original_faces;

  // The repaired connectivity. Repaired vertex k copies original vertex
  // source_vertex[k]; the first original_vertex_count entries are the identity, split
  // vertices are appended (ordered by original vertex, then by fan).
  std::vector<Face> faces;
  std::vector<uint32_t> source_vertex;
  // Repaired face f is original face source_face[f], reversed when flipped[f] != 0
  // (same vertices, two of them swapped), then with split vertices renumbered.
  std::vector<uint32_t> source_face;
  std::vector<uint8_t> flipped;

  // Counts of what was done.
  size_t welded_vertices = 0;        // vertices welded onto a lower exact duplicate
  size_t repeated_vertex_faces = 0;  // dropped: a face naming one vertex twice (after welding)
  size_t zero_area_faces = 0;        // dropped: zero area by validate_mesh()'s rule
  size_t duplicate_groups = 0;       // groups of 2+ faces with the same three vertices
  size_t duplicate_faces_dropped = 0;
  size_t flipped_faces = 0;          // re-oriented (including whole closed components)
  size_t split_vertices = 0;         // original vertices that were split
  size_t new_vertices = 0;           // vertices appended by the splits
  size_t detached_edges = 0;         // edges of 3+ faces whose extra faces were detached
  size_t cut_edges = 0;              // 2-face edges left inconsistent (non-orientable), not glued
  size_t unreferenced_vertices = 0;  // vertices no longer used by a face (dropped faces); kept
  size_t boundary_edges = 0;         // after the repair
  size_t boundary_loops = 0;

  // One line per kind of fix that was applied ("dropped 28 duplicated faces ..."),
  // naming the first few faces and vertices by their original indices (new vertices
  // by their repaired index: "19856 -> 21890"); empty when the mesh needed nothing.
  std::vector<std::string> actions;
  // Notes on what is left that lrc accepts (boundary loops, unreferenced vertices).
  std::vector<std::string> notes;
  // validate_mesh() of the repaired reference: the problems the plan could not fix,
  // each naming a face, edge or vertex in the repaired mesh's indices.
  std::vector<std::string> remaining;

  bool changed() const { return !actions.empty(); }
};

// Plans the repair of `reference`. Uses its face list, and its positions only for
// the sign of a closed component's volume (and, with the options, for welding and
// face areas). Throws Error naming the face when a face index is out of range.
MeshRepair plan_repair(const Mesh& reference, const RepairOptions& options = {});

// The repaired pose: positions copied through source_vertex, faces = plan.faces.
// Throws Error when the pose's vertex count or face list differs from the one the
// plan was made for (naming the first differing face).
Mesh apply_repair(const MeshRepair& plan, const Mesh& pose);

// The plan applied to a whole import (the reference it was planned from): the mesh
// as above; render faces follow their mesh faces (dropped, flipped alike); a render
// vertex whose corners now lie on different repaired vertices is split, the copies
// appended with its UVs, tangent and glTF source; normal groups are renumbered so
// that none spans two repaired vertices; a split vertex's copies get its skin
// influences and bind position. Every render vertex maps to a repaired vertex.
ImportedMesh apply_repair(const MeshRepair& plan, const ImportedMesh& imported);

}  // namespace lrc::offline

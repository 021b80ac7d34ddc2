#include "lrc/lrc.hpp"

namespace lrc {

const char* status_message(Status status) {
  switch (status) {
    case Status::ok:
      return "ok";
    case Status::invalid_argument:
      return "invalid argument: null pointer, zero size or count mismatch";
    case Status::out_of_memory:
      return "out of memory: the allocator returned null";
    case Status::io_error:
      return "i/o error: the file is missing or unreadable";
    case Status::truncated:
      return "truncated: the buffer ends before the header or a section does";
    case Status::bad_magic:
      return "bad magic: not an lrc asset";
    case Status::unsupported_version:
      return "unsupported format version: rebake the asset with the matching lrc-bake";
    case Status::bad_byte_order:
      return "bad byte order: the asset was written for the other byte order";
    case Status::bad_header:
      return "bad header: inconsistent sizes, flags or settings";
    case Status::bad_section_table:
      return "bad section table: a section is missing, duplicated, misaligned, overlapping or out of range";
    case Status::checksum_mismatch:
      return "checksum mismatch: the asset changed after baking";
    case Status::bad_mesh:
      return "bad mesh data: an index is out of range or rest data is not finite";
    case Status::bad_roi:
      return "bad ROI data: vertex maps, adjacency, handles or weights are inconsistent";
    case Status::bad_factor:
      return "bad Cholesky factor or edge weights: not strictly lower triangular, indices out of range, a "
             "pivot outside its proved bounds, or an edge weight outside (0, 1e6] or spread past 1e7";
    case Status::workspace_too_small:
      return "workspace too small: see pose_workspace_size()";
    case Status::output_too_small:
      return "output too small: fewer vertices than asset_render_vertex_count()";
    case Status::bad_transform:
      return "bad handle transform: NaN/Inf, singular, mirrored, or outside the accepted scale range";
    case Status::unstable_solve:
      return "unstable solve: a ROI's result was non-finite or implausibly far from the rest pose (the "
             "asset's factor is not a Laplacian factor)";
    case Status::bad_skeleton:
      return "bad skeleton: joint names, parents, rest transforms, handle links or skin influences are "
             "inconsistent";
  }
  return "unknown status";
}

}  // namespace lrc

// The golden asset's pinned pose, runtime-only: where tests/data keeps the asset and
// its posed positions, the pinned edit, and the pose file's reader and writer. Shared
// by tests/portable/test_golden_pose.cpp (which every build runs, cross builds under
// qemu included) and, through golden_bar.hpp, by the baker-side golden test and
// tests/tools/regenerate_golden.cpp.
#pragma once

#include "lrc/lrc.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lrc::test::golden {

std::string asset_path();  // tests/data/golden-bar-v1.lrc
std::string pose_path();   // tests/data/golden-bar-v1-pose.txt: the posed render positions

// Poses `asset` with the pinned edit (the handle turned 0.5 rad about x, linear
// blend, normalized) into 3 floats per render vertex; returns the job's Status.
Status pose_bar(const Asset* asset, std::vector<float>* positions);

// The pose file: '#' comment lines, then one "x y z" line per render vertex
// (%.9g, so a float survives the round trip exactly).
std::string format_pose(const std::vector<float>& positions);
// Parses a pose file; false (and *error says where) on a malformed one.
bool parse_pose(const std::string& text, std::vector<float>* positions, std::string* error);

std::vector<uint8_t> read_file(const std::string& path);  // empty when unreadable

}  // namespace lrc::test::golden

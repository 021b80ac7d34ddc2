// The golden asset's recipe (a 6 x 9 bar with one ROI and one handle) and its
// pinned pose, shared by tests/runtime/test_golden_asset.cpp (which only reads
// tests/data) and tests/tools/regenerate_golden.cpp (the one writer: a separate
// step, never part of a test run).
#pragma once

#include "lrc/lrc.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace lrc::test::golden {

std::string asset_path();  // tests/data/golden-bar-v1.lrc
std::string pose_path();   // tests/data/golden-bar-v1-pose.txt: the posed render positions

// Today's baker on the golden bar.
std::vector<uint8_t> bake_bar();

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

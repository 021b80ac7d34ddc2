#pragma once
// The order the baker numbers a ROI's free vertices in, refined for the runtime's
// substitution: the same elimination tree, hence the same fill and factor (up to
// rounding), with columns of equal shape next to each other.
#include <Eigen/SparseCore>

#include <vector>

namespace lrc::offline {

// `lap`: the free-vertex Laplacian (its pattern is what counts), in the natural order;
// `order`: a fill-reducing elimination order of it, perm[new] = old; `degree`: per
// vertex (natural order) its number of mesh neighbours. Returns another
// order of the same kind that is a topological order of `order`'s elimination tree
// (children before parents), keeps every nested run of columns (a supernode, as the
// runtime's find_supernodes() finds them) whole, and puts columns of one shape after
// each other wherever the tree allows: single columns with the same number of rows
// below the diagonal and the same degree, runs of one width with the same rows below them.
std::vector<int> group_equal_columns(const Eigen::SparseMatrix<double>& lap, const std::vector<int>& order,
                                     const std::vector<int>& degree);

}  // namespace lrc::offline

/**
 * @file mtReferenceTree.h
 * @brief The reference matrix tree build for tests: serial, recursive, obviously correct.
 *
 * It builds the same tree as mtMatrixTreeBuilder by plain recursion: the start level's cells
 * list the primitives that meet them (mtVisitStartCells; their ancestors are inner nodes), a
 * node's primitives are those of its parent that its box lists (mtSeparatingAxesMeetNode per
 * child, where the builder's mtChildOverlapMask tests all children at once; the membership rule
 * of mtMatrixTreeBuilder::LevelMembership), a node is split by the same rule (mtShouldSplit),
 * general kd-trees choose the same split positions (mtChooseSplit). What it
 * does not share with the builder is everything the builder's passes do to get there: sorting,
 * scans, segments, pair order, block and directory allocation, entries. The result is a map from
 * (level, node index) to the node, which tests compare with a built tree's storage.
 *
 * Also here: exact box/triangle and box/tetrahedron overlap by the separating axis theorem
 * evaluated with exact predicates (mtOrient3d, mtOrient2d), for property tests.
 */
#ifndef mtReferenceTree_h
#define mtReferenceTree_h

#include "mtMatrixTree.h"

#include <array>
#include <map>
#include <vector>

namespace mt
{
namespace test
{
struct ReferenceNode
{
  bool Leaf = false;
  std::vector<mt_i32> Items; // a leaf's primitives, increasing
  double Split = 0.0;        // general kd-trees: an inner node's split position
};

using NodeId = std::array<mt_i32, 4>; // level, i, j, k
using ReferenceTree = std::map<NodeId, ReferenceNode>;

/** Builds the reference tree over the primitives (global coordinates, as for
 * mtMatrixTreeBuilder::Build) on the layout, budget, height and margins of `built` (a tree
 * built from the same input), so both decide with the same parameters. */
ReferenceTree BuildReferenceTree(const std::vector<double>& vertices, int verticesPerPrimitive,
  const mtMatrixTree& built, const mtMatrixTreeSettings& settings);

/** Every existing node of a built tree, read back from its storage. */
ReferenceTree ReadTree(const mtMatrixTree& tree);

/** Exact: whether the closed box meets the triangle / tetrahedron (no rounding anywhere); for
 * tetrahedra with `open`, whether the tetrahedron reaches into the open box. */
bool ExactBoxTriangleOverlap(
  const double lo[3], const double hi[3], const double* v0, const double* v1, const double* v2);
bool ExactBoxTetrahedronOverlap(const double lo[3], const double hi[3], const double* v0,
  const double* v1, const double* v2, const double* v3, bool open = false);
/** What a node lists (mtMembership): triangles that meet the closed box, tetrahedra that reach
 * into the open box. */
bool ExactBoxPrimitiveOverlap(
  const double lo[3], const double hi[3], const double* vertices, int verticesPerPrimitive);
} // namespace test
} // namespace mt

#endif

/**
 * @file mtPieceRouting.h
 * @brief Where vtkMatrixTreePProbeFilter sends a point (a grid of bins over the pieces, and the
 *        bins each piece's cells cover), and the piece put in global id order for the locator.
 */
#ifndef mtPieceRouting_h
#define mtPieceRouting_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <cstddef>
#include <string>
#include <vector>

class vtkUnstructuredGrid;

namespace mt
{
namespace pieces
{
// The routing grid: Resolution^3 bins over the union of the pieces' bounds. Bin() is a monotone
// function of each coordinate (a subtraction and a product by a positive number, each rounded,
// then a floor), so a point inside a cell's bounding box falls in a bin that box covers.
struct RoutingGrid
{
  int Resolution = 32;
  double Low[3] = { 0, 0, 0 };
  double High[3] = { 0, 0, 0 };
  double Scale[3] = { 0, 0, 0 };

  int Axis(double x, int a) const
  {
    const double t = (x - this->Low[a]) * this->Scale[a];
    // !(t > 0) also takes NaN to bin 0 (the points are checked finite; this is a guard).
    return !(t > 0) ? 0 : (t >= this->Resolution ? this->Resolution - 1 : static_cast<int>(t));
  }
  std::size_t Bin(const double p[3]) const
  {
    return (static_cast<std::size_t>(this->Axis(p[2], 2)) * this->Resolution +
             this->Axis(p[1], 1)) *
      this->Resolution +
      this->Axis(p[0], 0);
  }
  std::size_t Bins() const
  {
    return static_cast<std::size_t>(this->Resolution) * this->Resolution * this->Resolution;
  }
};

inline bool InBox(const double* box, const double p[3])
{
  // Closed box; false for NaN coordinates.
  return p[0] >= box[0] && p[0] <= box[1] && p[1] >= box[2] && p[1] <= box[3] && p[2] >= box[4] &&
    p[2] <= box[5];
}

// The bounding box of cell c's points (a piece may also hold points no cell uses).
void CellBounds(vtkUnstructuredGrid* piece, vtkIdType c, double low[3], double high[3]);

// The bins a piece's cells cover, one bit each.
std::vector<unsigned char> OccupiedBins(vtkUnstructuredGrid* piece, const RoutingGrid& grid);

// The piece with its cells in global id order, so that the locator's tie rule, smallest local
// id, names the smallest global id; and, when the points carry global ids, its points in that
// order too, so that the locator's split of a cell that is not a tetrahedron (through its
// smallest point id) is the split the whole mesh gets, also for faces that are not planar.
// The piece itself when both are in order already.
vtkSmartPointer<vtkUnstructuredGrid> SortedByGlobalId(vtkUnstructuredGrid* piece,
  const std::vector<long long>& globalIds, std::vector<long long>& sorted);

// The global ids of a piece's cells as integers, or why there are none.
std::string ReadGlobalIds(
  vtkUnstructuredGrid* piece, const char* arrayName, int ranks, std::vector<long long>& globalIds);

} // namespace pieces
} // namespace mt

#endif

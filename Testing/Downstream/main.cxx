// Links MatrixTree::Core from an install prefix and uses it: the OpenCL context, the shared
// host/device arithmetic and the exact predicates. Exit code 0 means every check held.
#include "mtExactPredicates.h"
#include "mtShared.h"
#include "vtkMatrixTreeOpenCLContext.h"

#include <iostream>

int main()
{
  vtkMatrixTreeOpenCLContext* context = vtkMatrixTreeOpenCLContext::GetDefault();
  std::cout << "OpenCL: " << context->GetDescription() << "\n";

  const mt::f64::mtLevel level = { { 0.25, 0.25, 0.25 }, { 4.0, 4.0, 4.0 }, { 8, 8, 8 },
    { 3, 3, 3 } };
  const double p[3] = { 0.3, 1.0, 1.99 };
  mt_i32 ijk[3];
  const int status = mt::f64::mtLevelCellIndex(&level, p, ijk);

  const double a[3] = { 0, 0, 0 }, b[3] = { 1, 0, 0 }, c[3] = { 0, 1, 0 }, d[3] = { 0, 0, 1 };
  const int orientation = mtTetrahedronOrientation(a, b, c, d);

  const bool ok = status == MT_OK && ijk[0] == 1 && ijk[1] == 4 && ijk[2] == 7 &&
    orientation == 1 && context->IsUsable();
  std::cout << (ok ? "downstream checks passed" : "downstream checks FAILED") << "\n";
  return ok ? 0 : 1;
}

/**
 * @file mtTestSupport.h
 * @brief Small helpers shared by the GoogleTest suites.
 */
#ifndef mtTestSupport_h
#define mtTestSupport_h

#include "vtkCommand.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkDataSet;

namespace mt
{
namespace test
{
/** Where tests write their files (build tree: Testing/Temporary). */
std::string OutputDirectory();

/** The committed image baselines (source tree: Testing/Baselines). */
std::string BaselineDirectory();

/**
 * Records the error and warning events of the VTK objects it watches, so tests can assert that
 * bad input gave an error (and what it said) instead of a crash or silence.
 */
class ErrorRecorder : public vtkCommand
{
public:
  static ErrorRecorder* New() { return new ErrorRecorder; }
  void Execute(vtkObject*, unsigned long event, void* data) override;

  /** Watch `object`'s ErrorEvent and WarningEvent. */
  void Watch(vtkObject* object);

  int GetNumberOfErrors() const { return this->Errors; }
  int GetNumberOfWarnings() const { return this->Warnings; }
  const std::string& GetLastError() const { return this->LastError; }
  const std::string& GetLastWarning() const { return this->LastWarning; }
  void Clear();

private:
  int Errors = 0;
  int Warnings = 0;
  std::string LastError;
  std::string LastWarning;
};
/** A mesh with one fault that every entry point must refuse with a clear error (and no read
 * out of bounds): a point id out of range, a cell with the wrong number of ids, a short data
 * array. `Says` is part of the error that must name the fault. Each has good cells first. */
struct BadMesh
{
  std::string Name;
  vtkSmartPointer<vtkDataSet> Data;
  std::string Says;
};
/** Tetrahedral unstructured grids (with point scalars, so mappers get as far as the mesh). */
std::vector<BadMesh> BadTetrahedralMeshes();
/** Polygonal surfaces. */
std::vector<BadMesh> BadSurfaces();
} // namespace test
} // namespace mt

#endif

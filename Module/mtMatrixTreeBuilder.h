/**
 * @file mtMatrixTreeBuilder.h
 * @brief Builds a matrix tree over triangles or tetrahedra, in OpenCL or on the host.
 *
 * The build is the poster's pipeline (DESIGN.md section 3) run level by level for adaptive
 * depth; see mtMatrixTreeBuilder.cxx for the passes. The same passes run as OpenCL kernels or
 * as vtkSMPTools loops on the host: both call the per-item functions of mtSharedBuild.h, so the
 * two backends build the same tree. Scans, compaction and the sort are mtOpenCLPrimitives on the
 * device.
 *
 * A builder keeps its working arrays between builds: rebuilding the same topology with moved
 * points (a deforming mesh) reuses them and allocates nothing new unless the tree grows.
 *
 * Not wrapped for Python; include it only from C++ sources.
 */
#ifndef mtMatrixTreeBuilder_h
#define mtMatrixTreeBuilder_h

#include "mtMatrixTree.h"
#include "vtkMatrixTreeCoreModule.h" // for export macro

#include <cstddef>
#include <memory>

class mtOpenCLDevice;

class VTKMATRIXTREECORE_EXPORT mtMatrixTreeBuilder
{
public:
  enum class Backend
  {
    Host,  // vtkSMPTools over the host's cores, in double
    OpenCL // the device given to SetDevice, in double when it has fp64, else in float
  };

  mtMatrixTreeBuilder();
  ~mtMatrixTreeBuilder();
  mtMatrixTreeBuilder(const mtMatrixTreeBuilder&) = delete;
  mtMatrixTreeBuilder& operator=(const mtMatrixTreeBuilder&) = delete;

  /** The device for Backend::OpenCL (not owned; it outlives the builder). */
  void SetDevice(mtOpenCLDevice* device);

  /**
   * Builds `tree` over `numberOfPrimitives` primitives of `verticesPerPrimitive` (3 or 4)
   * points each, given as global coordinates (x, y, z per point, primitive after primitive).
   * Throws std::invalid_argument for bad input (non-finite coordinates: the first offending
   * primitive is named; no primitives), std::runtime_error for resource limits, and
   * mtOpenCLError for OpenCL failures.
   */
  void Build(const double* vertices, std::size_t numberOfPrimitives, int verticesPerPrimitive,
    const mtMatrixTreeSettings& settings, Backend backend, mtMatrixTree& tree);

  /** Working arrays (host vectors or device buffers) allocated by the last Build(): zero when
   * a rebuild fits in what earlier builds allocated. */
  int GetNumberOfAllocations() const;

  /** Frees the working arrays. */
  void ReleaseWorkingMemory();

  /** The automatic leaf budget and height for an input (what 0 in the settings means). */
  static int AutomaticLeafBudget(int verticesPerPrimitive);
  static int AutomaticHeight(const double* vertices, std::size_t numberOfPrimitives,
    int verticesPerPrimitive, int kind, const double bounds[6]);

  /** The margin (in cells of each level) that node boxes are enlarged by: the relative margin
   * plus an absolute one that covers the rounding of local coordinates (float when float
   * queries are on, double otherwise) and of the overlap tests. */
  static double LevelMargin(const mtMatrixTree& tree, int level, const mtMatrixTreeSettings& s);

private:
  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif

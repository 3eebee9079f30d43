/**
 * @file mtBenchBuild.h
 * @brief The report's build section: build time, leaf items per cell and bytes of every mesh
 * against VTK's locators; deforming meshes rebuilt every frame (per-frame table); one-shot
 * probes (build + locate + interpolate) against vtkProbeFilter, in this process and with VTK's
 * own wheel (pip install vtk) in its own.
 */
#ifndef mtBenchBuild_h
#define mtBenchBuild_h

#include "mtBenchReport.h"

#include <ostream>
#include <vector>

class vtkPolyData;
class vtkUnstructuredGrid;

/** Writes the sections to `md` (Markdown). `channel` is the 1M-tetrahedra channel and
 * `sphere` the 1M-triangle sphere of the report (smaller ones with --quick). */
void mtBuildBenchmarks(const mtBenchOptions& options, vtkUnstructuredGrid* channel,
  vtkPolyData* sphere, std::ostream& log, std::ostream& md);

/** A structured grid of the RTAnalytic source (40^3 points, 296,595 tetrahedra; 10^3 with
 * quick) split into tetrahedra by vtkDataSetTriangleFilter, as it is (its faces on the tree's
 * node planes) or scaled by 1.37 and moved (faces off them). */
vtkSmartPointer<vtkUnstructuredGrid> mtRTAnalyticTetrahedra(bool quick, bool shifted);

/** side x side rays (3 doubles of origin and of direction each) from a pinhole camera on the
 * diagonal of the surface's bounds, looking at their center, each 2 radii past it long (t in
 * [0, 1]): the per-frame section's rays, and BenchRays'. */
void mtPinholeCameraRays(
  vtkPolyData* surface, int side, std::vector<double>& org, std::vector<double>& dir);

#endif

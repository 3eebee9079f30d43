/**
 * @file mtBenchOpen3D.h
 * @brief Open3D's RaycastingScene (Embree inside, the peer many Python users reach for) on our
 * rays, in its own process and Python (Testing/Benchmarks/open3d_raycast.py): BenchRays' and the
 * report's Open3D rows. Tests and CI never use it.
 */
#ifndef mtBenchOpen3D_h
#define mtBenchOpen3D_h

#include <string>
#include <vector>

class vtkPolyData;

/** The Python to run Open3D with: MATRIXTREE_OPEN3D_PYTHON, else the venv
 * Testing/Benchmarks/open3d_venv.sh makes (~/.cache/matrixtree-open3d) when it exists, else
 * empty (no Open3D rows). */
std::string mtOpen3DPython();

/** Casts the rays (org, dir: 3 n doubles each, hits in t in [0, tMax] count) with Open3D under
 * `python`: the mesh and the rays go in files, the first hits come back. build: adding the
 * triangles and the first query (when Open3D builds its BVH), best of `repeat`; trace: best of
 * `repeat` casts of all rays. cells: the triangle hit or -1; t: its parameter (tMax for none).
 * False, with `why`, when it could not run. */
bool mtOpen3DTrace(const std::string& python, vtkPolyData* surface, const std::vector<double>& org,
  const std::vector<double>& dir, double tMax, int repeat, double& build, double& trace,
  std::vector<long long>& cells, std::vector<double>& t, std::string& why);

#endif

#include "mtBenchOpen3D.h"

#include "mtBenchFormat.h"

#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtksys/SystemTools.hxx"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <unistd.h>

std::string mtOpen3DPython()
{
  return mt::bench::PeerPython("MATRIXTREE_OPEN3D_PYTHON", "matrixtree-open3d");
}

bool mtOpen3DTrace(const std::string& python, vtkPolyData* surface, const std::vector<double>& org,
  const std::vector<double>& dir, double tMax, int repeat, double& build, double& trace,
  std::vector<long long>& cells, std::vector<double>& t, std::string& why)
{
  // The files go to a folder of this process in the temporary directory, removed at the end.
  const char* tmp = std::getenv("TMPDIR");
  const std::string folder = std::string(tmp && *tmp ? tmp : "/tmp") + "/matrixtree-open3d-" +
    std::to_string(static_cast<long long>(getpid()));
  vtksys::SystemTools::MakeDirectory(folder);
  struct Cleanup
  {
    std::string Folder;
    ~Cleanup() { vtksys::SystemTools::RemoveADirectory(this->Folder); }
  } cleanup{ folder };
  auto write = [&](const std::string& name, const void* data, std::size_t bytes)
  {
    std::ofstream out(folder + "/" + name, std::ios::binary);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    return static_cast<bool>(out);
  };
  std::vector<double> vertices(3 * surface->GetNumberOfPoints());
  for (vtkIdType p = 0; p < surface->GetNumberOfPoints(); ++p)
  {
    surface->GetPoint(p, vertices.data() + 3 * p);
  }
  std::vector<int> triangles;
  triangles.reserve(3 * surface->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < surface->GetNumberOfCells(); ++c)
  {
    surface->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != 3)
    {
      why = "Open3D needs triangles (cell " + std::to_string(c) + " has " +
        std::to_string(ids->GetNumberOfIds()) + " points)";
      return false;
    }
    for (int k = 0; k < 3; ++k)
    {
      triangles.push_back(static_cast<int>(ids->GetId(k)));
    }
  }
  const std::size_t n = org.size() / 3;
  std::vector<double> rays(6 * n);
  for (std::size_t i = 0; i < n; ++i)
  {
    std::copy(org.begin() + 3 * i, org.begin() + 3 * i + 3, rays.begin() + 6 * i);
    std::copy(dir.begin() + 3 * i, dir.begin() + 3 * i + 3, rays.begin() + 6 * i + 3);
  }
  if (!write("vertices.f64", vertices.data(), vertices.size() * sizeof(double)) ||
    !write("triangles.i32", triangles.data(), triangles.size() * sizeof(int)) ||
    !write("rays.f64", rays.data(), rays.size() * sizeof(double)))
  {
    why = "cannot write " + folder;
    return false;
  }
  const std::string script =
    std::string(MATRIXTREE_SOURCE_DIR) + "/Testing/Benchmarks/open3d_raycast.py";
  const std::string command = "\"" + python + "\" \"" + script + "\" \"" + folder + "\" " +
    std::to_string(repeat) + " > \"" + folder + "/timings.json\"";
  if (std::system(command.c_str()) != 0)
  {
    why = command + " failed";
    return false;
  }
  std::ifstream timings(folder + "/timings.json");
  std::string line;
  std::getline(timings, line);
  if (std::sscanf(line.c_str(), "{\"build\": %lf, \"trace\": %lf", &build, &trace) != 2)
  {
    why = "unexpected output of open3d_raycast.py: " + line;
    return false;
  }
  cells.assign(n, -1);
  t.assign(n, tMax);
  std::ifstream answers(folder + "/ids.i64", std::ios::binary);
  answers.read(reinterpret_cast<char*>(cells.data()), static_cast<std::streamsize>(8 * n));
  std::ifstream distances(folder + "/t.f64", std::ios::binary);
  distances.read(reinterpret_cast<char*>(t.data()), static_cast<std::streamsize>(8 * n));
  if (!answers || !distances)
  {
    why = "open3d_raycast.py wrote no answers to " + folder;
    return false;
  }
  // Open3D casts unbounded rays: a hit past tMax is none.
  for (std::size_t i = 0; i < n; ++i)
  {
    if (cells[i] >= 0 && !(t[i] <= tMax))
    {
      cells[i] = -1;
      t[i] = tMax;
    }
  }
  return true;
}

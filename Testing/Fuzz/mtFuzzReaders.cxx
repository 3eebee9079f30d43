// libFuzzer target: bytes -> a file of each mesh format the CLI reads (.ply, .stl, .obj, .vtk,
// .vtu, .vtp; byte 0 picks it) -> mtReadDataSet, the CLI's reader (with its structure checks
// before VTK's readers and mtCheckMesh after). It must return a mesh or throw mtCliError: never
// crash, hang or read out of bounds.
#include "mtCliSupport.h"
#include "vtkDataSet.h"
#include "vtkObject.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  vtkObject::GlobalWarningDisplayOff();
  if (size == 0)
  {
    return 0;
  }
  // MT_FUZZ_FORMATS (e.g. "ply,stl,obj") limits the formats; byte 0 picks among them.
  static const std::vector<std::string> formats = []
  {
    const char* wanted = std::getenv("MT_FUZZ_FORMATS");
    std::vector<std::string> all = { "ply", "stl", "obj", "vtk", "vtu", "vtp" }, some;
    for (const std::string& f : all)
    {
      if (!wanted ||
        std::string(",").append(wanted).append(",").find("," + f + ",") != std::string::npos)
      {
        some.push_back(f);
      }
    }
    return some.empty() ? all : some;
  }();
  const std::string file =
    "/tmp/mtFuzzReaders-" + std::to_string(getpid()) + "." + formats[data[0] % formats.size()];
  {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try
  {
    vtkSmartPointer<vtkDataSet> mesh = mtReadDataSet(file);
    mesh->GetNumberOfCells();
  }
  catch (const mtCliError&)
  {
  }
  std::remove(file.c_str());
  return 0;
}

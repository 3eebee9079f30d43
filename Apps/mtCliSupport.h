/**
 * @file mtCliSupport.h
 * @brief What the matrixtree subcommands share: readers and writers chosen by file extension,
 *        a PNG writer, argument parsing with clear errors, and a progress bar on stderr.
 *
 * The library mtCliSupport (with mtChildProcessRead) that both `matrixtree` and the benchmark
 * report `matrixtree-bench` link.
 */
#ifndef mtCliSupport_h
#define mtCliSupport_h

#include "vtkCommand.h"
#include "vtkSmartPointer.h"

#include <array>
#include <ostream>
#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataObject;
class vtkDataSet;
class vtkPolyData;
class vtkRenderWindow;
class vtkUnstructuredGrid;

/** A command-line failure: what to tell the user and the exit code (2: bad arguments, 1: the
 * work failed). */
struct mtCliError
{
  int Code;
  std::string Message;
};

/** Reads a mesh by extension: .vtu .vtp .vtk .stl .ply .obj. Throws mtCliError (code 1) when
 * the file is missing, the extension unknown, VTK reports an error or the result is empty. */
vtkSmartPointer<vtkDataSet> mtReadDataSet(const std::string& file);

/** Reads points: a .csv of x,y,z rows (an optional header line is skipped) or the points of
 * any mesh file above. Throws mtCliError. */
vtkSmartPointer<vtkPolyData> mtReadPoints(const std::string& file);

/** Writes by extension: .vtp/.vtu/.vtk (the dataset's own type where it fits) or .csv (one row
 * per point: id, x, y, z and every point array's components). Throws mtCliError. */
void mtWriteDataSet(vtkDataSet* data, const std::string& file);

/** Writes the color buffer of a window that has just been rendered as an RGB PNG, with the
 * checks of mtWriteDataSet (the directory exists, VTK reports no error, the file is there
 * afterwards; a failed write leaves no file). Throws mtCliError (code 1). */
void mtWritePng(vtkRenderWindow* window, const std::string& file);

/** The points and point arrays of `data` as CSV rows. */
void mtWriteCsv(vtkDataSet* data, std::ostream& out);

/** The same to the standard output; throws mtCliError when it cannot be written. */
void mtWriteCsvToStandardOutput(vtkDataSet* data);

/** "x,y,z" (or more components) into numbers; throws mtCliError (code 2) naming `option`. */
std::vector<double> mtParseNumbers(
  const std::string& text, std::size_t count, const std::string& option);
long long mtParseCount(
  const std::string& text, long long lo, long long hi, const std::string& option);

/** The value after option `args[i]`; throws mtCliError (code 2) when there is none. */
const std::string& mtOptionValue(const std::vector<std::string>& args, std::size_t& i);

/** A progress bar on stderr for one algorithm's ProgressEvent: "label [#####.....]  50%". */
class mtProgressBar : public vtkCommand
{
public:
  static mtProgressBar* New() { return new mtProgressBar; }
  void Watch(vtkAlgorithm* algorithm, const std::string& label);
  void Execute(vtkObject* caller, unsigned long event, void* data) override;
  void Finish();

private:
  std::string Label;
  int Shown = -1;
};

#endif

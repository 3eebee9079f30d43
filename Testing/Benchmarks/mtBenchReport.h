/**
 * @file mtBenchReport.h
 * @brief The speed-against-error report (docs/benchmarks.md): scenes x methods x settings.
 *
 * Runs the generated scenes (and any meshes the caller read from files) through
 * vtkMatrixTreeLocator (each tree kind, precision and backend) and VTK's locators
 * (vtkStaticCellLocator, vtkCellTreeLocator, vtkCellLocator, vtkModifiedBSPTree, and vtkOBBTree
 * for rays; serially and over all cores), measures build time, bytes, point-location and ray
 * throughput and the error of each against exact references, sweeps the error axes, and writes
 * a Markdown report, a CSV and PNG plots (VTK charts: run under xvfb-run for the plots).
 */
#ifndef mtBenchReport_h
#define mtBenchReport_h

#include "vtkDataSet.h"
#include "vtkSmartPointer.h"

#include <ostream>
#include <string>
#include <utility>
#include <vector>

struct mtBenchOptions
{
  std::string OutputDirectory = "docs"; // benchmarks.md, benchmarks.csv, plots/
  std::string Command;                  // the command line, for the report's first line
  bool Quick = false;                   // tiny sizes: a smoke test of the whole report
  std::vector<std::string> Files;       // extra scenes, as given (the caller reads them)
  std::vector<std::pair<std::string, vtkSmartPointer<vtkDataSet>>> Meshes; // what they hold
  long long Points = 1000000;      // point queries per scene for our locator
  long long PeerPoints = 200000;   // at most, for each VTK peer (rates are per query)
  double PeerSeconds = 1.0;        // time box of each VTK peer's queries
  bool SkipRendering = false;      // --no-render: leave out the mappers' section
  std::vector<std::string> Scenes; // --scenes: only the scenes whose names begin so, tables only
};

/** Runs the report; returns 0 on success. Progress goes to `log`. */
int mtRunBenchmarkReport(const mtBenchOptions& options, std::ostream& log);

/** Parses `bench` arguments (--out DIR, --quick, --points N, --peer-points N, --no-render,
 * --scenes NAME[,NAME...], files...);
 * returns false with a message on bad arguments. */
bool mtParseBenchArguments(
  const std::vector<std::string>& args, mtBenchOptions& options, std::string& error);

#endif

/**
 * @file mtBenchPlot.h
 * @brief Scatter plots for the benchmark report, drawn with VTK's charts and written as PNG.
 */
#ifndef mtBenchPlot_h
#define mtBenchPlot_h

#include <string>
#include <vector>

struct mtPlotSeries
{
  std::string Name;
  std::vector<double> X, Y;
  unsigned char Color[3] = { 0, 0, 0 };
  int Marker = 2; // vtkPlotPoints marker style
};

/** Draws the series offscreen (needs an X display: run under xvfb-run) and writes `file`.
 * Returns false, with `error` set, when no display is available or writing fails. */
bool mtWriteScatterPlot(const std::string& file, const std::string& title,
  const std::string& xLabel, const std::string& yLabel, const std::vector<mtPlotSeries>& series,
  bool logX, bool logY, std::string& error);

#endif

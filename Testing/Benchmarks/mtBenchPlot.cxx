#include "mtBenchPlot.h"

#include "mtImageComparison.h"

#include "vtkAxis.h"
#include "vtkChartLegend.h"
#include "vtkChartXY.h"
#include "vtkContextScene.h"
#include "vtkContextView.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPen.h"
#include "vtkPlotPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTable.h"
#include "vtkTextProperty.h"

#include <cstdlib>

bool mtWriteScatterPlot(const std::string& file, const std::string& title,
  const std::string& xLabel, const std::string& yLabel, const std::vector<mtPlotSeries>& series,
  bool logX, bool logY, std::string& error)
{
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display)
  {
    error = "no X display for VTK's offscreen charts (run the benchmark under xvfb-run)";
    return false;
  }
  vtkNew<vtkContextView> view;
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(1000, 640);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(16);
  chart->SetShowLegend(true);
  chart->GetLegend()->GetLabelProperties()->SetFontSize(11);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(xLabel);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(yLabel);
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(logX);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(logY);
  std::vector<vtkSmartPointer<vtkTable>> tables;
  for (const mtPlotSeries& s : series)
  {
    if (s.X.empty())
    {
      continue;
    }
    auto table = vtkSmartPointer<vtkTable>::New();
    vtkNew<vtkDoubleArray> x, y;
    x->SetName((s.Name + " x").c_str());
    y->SetName(s.Name.c_str());
    for (std::size_t k = 0; k < s.X.size(); ++k)
    {
      x->InsertNextValue(s.X[k]);
      y->InsertNextValue(s.Y[k]);
    }
    table->AddColumn(x);
    table->AddColumn(y);
    vtkPlotPoints* plot = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
    plot->SetInputData(table, 0, 1);
    plot->SetColor(s.Color[0], s.Color[1], s.Color[2], 255);
    plot->SetMarkerStyle(s.Marker);
    plot->SetMarkerSize(10.0);
    plot->SetLabel(s.Name);
    tables.push_back(table);
  }
  // Two frames: the chart lays out its axes in the first and draws the points in the second.
  view->GetRenderWindow()->Render();
  view->GetRenderWindow()->Render();
  if (!mtImageComparison::WriteWindow(view->GetRenderWindow(), file))
  {
    error = "could not write " + file;
    return false;
  }
  return true;
}

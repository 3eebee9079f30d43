// The image-test harness that the ray-cast mappers drop into: the default scene's surface,
// rendered offscreen through VTK's own mapper under Xvfb, matches the committed baseline; and
// the comparison is able to fail (a changed picture, a missing baseline, a wrong size).
#include "mtImageComparison.h"
#include "mtTestSupport.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkImageData.h"
#include "vtkMatrixTreeTetSceneSource.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

namespace
{
// The default scene (the CFD-like channel) as its surface colored by pressure, in a fixed view.
struct DefaultSceneView
{
  vtkNew<vtkMatrixTreeTetSceneSource> Scene;
  vtkNew<vtkDataSetSurfaceFilter> Surface;
  vtkNew<vtkPolyDataMapper> Mapper;
  vtkNew<vtkActor> Actor;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> Window;

  DefaultSceneView()
  {
    this->Scene->SetSceneToChannel();
    this->Scene->SetTargetNumberOfCells(20000);
    this->Surface->SetInputConnection(this->Scene->GetOutputPort());
    this->Mapper->SetInputConnection(this->Surface->GetOutputPort());
    this->Mapper->SetScalarModeToUsePointFieldData();
    this->Mapper->SelectColorArray("pressure");
    this->Mapper->SetScalarRange(-1.5, 0.5);
    this->Mapper->ScalarVisibilityOn();
    this->Actor->SetMapper(this->Mapper);
    this->Renderer->AddActor(this->Actor);
    this->Renderer->SetBackground(0.1, 0.1, 0.15);
    this->Window->SetOffScreenRendering(1);
    this->Window->SetMultiSamples(0);
    this->Window->SetSize(400, 240);
    this->Window->AddRenderer(this->Renderer);
    // Look down on the channel (20 x 8 x 4, cylinder at x = 5) from upstream and above.
    this->Surface->Update();
    vtkCamera* camera = this->Renderer->GetActiveCamera();
    camera->SetFocalPoint(10.0, 4.0, 2.0);
    camera->SetPosition(-2.0, -14.0, 22.0);
    camera->SetViewUp(0.0, 0.0, 1.0);
    camera->SetViewAngle(30.0);
    this->Renderer->ResetCameraClippingRange();
  }
};

vtkNew<mtImageComparison> Comparison(const std::string& baseline)
{
  vtkNew<mtImageComparison> comparison;
  comparison->SetBaselineFileName((mt::test::BaselineDirectory() + "/" + baseline).c_str());
  comparison->SetOutputDirectory(mt::test::OutputDirectory().c_str());
  return comparison;
}
} // namespace

TEST(RenderingHarness, DefaultSceneSurfaceMatchesTheBaseline)
{
  DefaultSceneView view;
  view.Window->Render();
  ASSERT_GT(view.Surface->GetOutput()->GetNumberOfCells(), 0);
  ASSERT_NE(nullptr, view.Surface->GetOutput()->GetPointData()->GetArray("pressure"));
  auto comparison = Comparison("DefaultSceneSurface.png");
  EXPECT_TRUE(comparison->CompareWindow(view.Window)) << comparison->GetLastMessage();
  EXPECT_GE(comparison->GetLastError(), 0.0);
}

TEST(RenderingHarness, AChangedPictureFailsTheComparison)
{
  DefaultSceneView view;
  view.Renderer->GetActiveCamera()->Azimuth(25.0);
  view.Renderer->ResetCameraClippingRange();
  auto comparison = Comparison("DefaultSceneSurface.png");
  EXPECT_FALSE(comparison->CompareWindow(view.Window)) << comparison->GetLastMessage();
  EXPECT_GT(comparison->GetLastError(), comparison->GetThreshold());
}

TEST(RenderingHarness, AMissingBaselineFailsAndKeepsTheImage)
{
  DefaultSceneView view;
  vtkNew<mt::test::ErrorRecorder> errors;
  auto comparison = Comparison("NoSuchBaseline.png");
  errors->Watch(comparison);
  EXPECT_FALSE(comparison->CompareWindow(view.Window));
  EXPECT_EQ(1, errors->GetNumberOfErrors());
  EXPECT_NE(std::string::npos, std::string(comparison->GetLastMessage()).find("missing"));
}

TEST(RenderingHarness, AWrongSizeFailsTheComparison)
{
  DefaultSceneView view;
  view.Window->SetSize(200, 120);
  vtkNew<mt::test::ErrorRecorder> errors;
  auto comparison = Comparison("DefaultSceneSurface.png");
  errors->Watch(comparison);
  EXPECT_FALSE(comparison->CompareWindow(view.Window));
  EXPECT_NE(std::string::npos, std::string(comparison->GetLastMessage()).find("200x120"))
    << comparison->GetLastMessage();
}

#include "vtkMatrixTreeRayCastImageFilter.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkErrorCode.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkLookupTable.h"
#include "vtkMath.h"
#include "vtkMatrixTreeLocator.h"
#include "vtkMatrixTreeSurfaceRayCastMapper.h"
#include "vtkMatrixTreeVolumeRayCastMapper.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <vector>

vtkStandardNewMacro(vtkMatrixTreeRayCastImageFilter);

namespace
{
constexpr int MaximumImageSide = 16384;

int ClampedSide(int side)
{
  return std::max(1, std::min(MaximumImageSide, side));
}

// The array's range (its magnitude's for several components).
void ArrayRange(vtkDataArray* array, double range[2])
{
  array->GetRange(range, array->GetNumberOfComponents() == 1 ? 0 : -1);
  if (!(range[1] > range[0]))
  {
    range[1] = range[0] + 1.0;
  }
}
} // namespace

//------------------------------------------------------------------------------
vtkMatrixTreeRayCastImageFilter::vtkMatrixTreeRayCastImageFilter()
  : LocatorPrototype(vtkSmartPointer<vtkMatrixTreeLocator>::New())
{
}

vtkMatrixTreeRayCastImageFilter::~vtkMatrixTreeRayCastImageFilter()
{
  this->SetColorArrayName(nullptr);
}

const char* vtkMatrixTreeRayCastImageFilter::GetModeAsString()
{
  return this->Mode == VOLUME ? "Volume" : "Surface";
}

void vtkMatrixTreeRayCastImageFilter::SetLocatorPrototype(vtkMatrixTreeLocator* prototype)
{
  if (prototype && prototype == this->LocatorPrototype)
  {
    return;
  }
  this->LocatorPrototype =
    prototype ? prototype : vtkSmartPointer<vtkMatrixTreeLocator>::New().GetPointer();
  this->Modified();
}

vtkMatrixTreeLocator* vtkMatrixTreeRayCastImageFilter::GetLocatorPrototype()
{
  return this->LocatorPrototype;
}

vtkMTimeType vtkMatrixTreeRayCastImageFilter::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->LocatorPrototype->GetMTime());
}

//------------------------------------------------------------------------------
int vtkMatrixTreeRayCastImageFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkMatrixTreeRayCastImageFilter::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* info = outputVector->GetInformationObject(0);
  const int extent[6] = { 0, ClampedSide(this->ImageSize[0]) - 1, 0,
    ClampedSide(this->ImageSize[1]) - 1, 0, 0 };
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  const double origin[3] = { 0.0, 0.0, 0.0 };
  const double spacing[3] = { 1.0, 1.0, 1.0 };
  info->Set(vtkDataObject::ORIGIN(), origin, 3);
  info->Set(vtkDataObject::SPACING(), spacing, 3);
  vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_UNSIGNED_CHAR, 4);
  return 1;
}

//------------------------------------------------------------------------------
int vtkMatrixTreeRayCastImageFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  this->SetErrorCode(vtkErrorCode::NoError);
  const int width = ClampedSide(this->ImageSize[0]);
  const int height = ClampedSide(this->ImageSize[1]);
  output->SetExtent(0, width - 1, 0, height - 1, 0, 0);
  output->SetOrigin(0.0, 0.0, 0.0);
  output->SetSpacing(1.0, 1.0, 1.0);
  auto fail = [&](const std::string& message)
  {
    vtkErrorMacro(<< message);
    this->SetErrorCode(vtkErrorCode::UserError);
    output->Initialize();
    return 0;
  };
  if (!input || input->GetNumberOfCells() == 0)
  {
    return fail("The input has no cells: nothing to ray cast.");
  }

  // The array that colors the picture.
  vtkDataArray* colors = nullptr;
  bool cellColors = false;
  if (this->ColorArrayName && *this->ColorArrayName)
  {
    colors = input->GetPointData()->GetArray(this->ColorArrayName);
    if (!colors && this->Mode == SURFACE)
    {
      colors = input->GetCellData()->GetArray(this->ColorArrayName);
      cellColors = colors != nullptr;
    }
    if (!colors)
    {
      return fail(std::string("The input has no ") +
        (this->Mode == SURFACE ? "point or cell" : "point") + " array \"" + this->ColorArrayName +
        "\" to color by.");
    }
  }
  else if (this->Mode == VOLUME)
  {
    return fail("VOLUME mode needs ColorArrayName, a point array of the input.");
  }
  double range[2] = { this->ScalarRange[0], this->ScalarRange[1] };
  if (colors && this->AutomaticScalarRange)
  {
    ArrayRange(colors, range);
  }

  // A renderer in a window that is sized but never drawn (no OpenGL context is made): the
  // mappers read the camera, the viewport and the lights from it.
  vtkNew<vtkRenderWindow> window;
  window->SetSize(width, height);
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  double bounds[6];
  input->GetBounds(bounds);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(this->CameraPosition);
  camera->SetFocalPoint(this->CameraFocalPoint);
  camera->SetViewUp(this->CameraViewUp);
  camera->SetViewAngle(this->ViewAngle);
  if (this->AutomaticCamera)
  {
    renderer->ResetCamera(bounds);
  }
  else
  {
    renderer->ResetCameraClippingRange(bounds);
  }
  renderer->CreateLight(); // a headlight, as a render would make
  renderer->UpdateLightsGeometryToFollowCamera();

  std::vector<float> rgba, depth;
  int traced[2] = { 0, 0 };
  const auto start = std::chrono::steady_clock::now();
  if (this->Mode == SURFACE)
  {
    vtkSmartPointer<vtkPolyData> surface = vtkPolyData::SafeDownCast(input);
    if (!surface)
    {
      vtkNew<vtkDataSetSurfaceFilter> extract;
      extract->SetInputData(input);
      extract->Update();
      surface = extract->GetOutput();
    }
    vtkNew<vtkMatrixTreeSurfaceRayCastMapper> mapper;
    mapper->SetLocatorPrototype(this->LocatorPrototype);
    mapper->SetInputData(surface);
    vtkNew<vtkLookupTable> table;
    table->SetHueRange(0.667, 0.0); // blue (low) to red (high)
    table->SetTableRange(range);
    table->SetVectorModeToMagnitude();
    table->Build();
    if (colors)
    {
      mapper->SetLookupTable(table);
      mapper->SetScalarMode(
        cellColors ? VTK_SCALAR_MODE_USE_CELL_FIELD_DATA : VTK_SCALAR_MODE_USE_POINT_FIELD_DATA);
      mapper->SelectColorArray(this->ColorArrayName);
      mapper->SetScalarRange(range);
      mapper->ScalarVisibilityOn();
    }
    else
    {
      mapper->ScalarVisibilityOff();
    }
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetSpecular(0.2);
    actor->GetProperty()->SetSpecularPower(20.0);
    renderer->AddActor(actor);
    if (!mapper->TraceImage(renderer, actor, rgba, depth, traced[0], traced[1]) ||
      mapper->GetErrorCode() != vtkErrorCode::NoError)
    {
      return fail("The surface mapper could not trace the input (see its error above).");
    }
  }
  else
  {
    auto* grid = vtkUnstructuredGrid::SafeDownCast(input);
    if (!grid)
    {
      return fail(std::string("VOLUME mode needs an unstructured grid (got a ") +
        input->GetClassName() + ").");
    }
    vtkNew<vtkMatrixTreeVolumeRayCastMapper> mapper;
    mapper->SetLocatorPrototype(this->LocatorPrototype);
    mapper->SetInputData(grid);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectScalarArray(this->ColorArrayName);
    // Diverging about the middle of the range: the middle see-through, both ends showing.
    const double middle = 0.5 * (range[0] + range[1]);
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
    color->AddRGBPoint(middle, 0.87, 0.87, 0.87);
    color->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(range[0], 0.9);
    opacity->AddPoint(middle, 0.0);
    opacity->AddPoint(range[1], 0.9);
    vtkNew<vtkVolumeProperty> property;
    property->SetColor(color);
    property->SetScalarOpacity(opacity);
    property->SetScalarOpacityUnitDistance(0.02 *
      std::max({ bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4], 1e-300 }));
    vtkNew<vtkVolume> volume;
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    renderer->AddVolume(volume);
    if (!mapper->TraceImage(renderer, volume, {}, rgba, traced[0], traced[1]) ||
      mapper->GetErrorCode() != vtkErrorCode::NoError)
    {
      return fail("The volume mapper could not trace the input (see its error above).");
    }
  }
  this->LastTraceSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (traced[0] != width || traced[1] != height)
  {
    return fail("The mapper traced " + std::to_string(traced[0]) + " x " +
      std::to_string(traced[1]) + " pixels, not the image's " + std::to_string(width) + " x " +
      std::to_string(height) + ".");
  }

  const vtkIdType pixels = static_cast<vtkIdType>(width) * height;
  vtkNew<vtkUnsignedCharArray> image;
  image->SetName("RGBA");
  image->SetNumberOfComponents(4);
  image->SetNumberOfTuples(pixels);
  unsigned char* bytes = image->GetPointer(0);
  for (vtkIdType k = 0; k < 4 * pixels; ++k)
  {
    const float value = std::min(1.0f, std::max(0.0f, rgba[k]));
    bytes[k] = static_cast<unsigned char>(value * 255.0f + 0.5f);
  }
  output->GetPointData()->SetScalars(image);
  if (this->Mode == SURFACE)
  {
    vtkNew<vtkFloatArray> depths;
    depths->SetName("Depth");
    depths->SetNumberOfTuples(pixels);
    std::copy(depth.begin(), depth.end(), depths->GetPointer(0));
    output->GetPointData()->AddArray(depths);
  }
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkMatrixTreeRayCastImageFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << this->GetModeAsString() << "\n";
  os << indent << "Image Size: " << this->ImageSize[0] << " x " << this->ImageSize[1] << "\n";
  os << indent << "Camera Position: (" << this->CameraPosition[0] << ", " << this->CameraPosition[1]
     << ", " << this->CameraPosition[2] << ")\n";
  os << indent << "Camera Focal Point: (" << this->CameraFocalPoint[0] << ", "
     << this->CameraFocalPoint[1] << ", " << this->CameraFocalPoint[2] << ")\n";
  os << indent << "Camera View Up: (" << this->CameraViewUp[0] << ", " << this->CameraViewUp[1]
     << ", " << this->CameraViewUp[2] << ")\n";
  os << indent << "View Angle: " << this->ViewAngle << "\n";
  os << indent << "Automatic Camera: " << (this->AutomaticCamera ? "On" : "Off") << "\n";
  os << indent << "Color Array Name: " << (this->ColorArrayName ? this->ColorArrayName : "(none)")
     << "\n";
  os << indent << "Scalar Range: " << this->ScalarRange[0] << " " << this->ScalarRange[1]
     << (this->AutomaticScalarRange ? " (automatic)" : "") << "\n";
  os << indent << "Locator Prototype: " << this->LocatorPrototype->GetClassName() << "\n";
  os << indent << "Last Trace Seconds: " << this->LastTraceSeconds << "\n";
}

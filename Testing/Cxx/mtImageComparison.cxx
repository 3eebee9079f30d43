#include "mtImageComparison.h"

#include "vtkImageData.h"
#include "vtkImageDifference.h"
#include "vtkImageExtractComponents.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPNGReader.h"
#include "vtkPNGWriter.h"
#include "vtkRenderWindow.h"
#include "vtkWindowToImageFilter.h"
#include "vtksys/SystemTools.hxx"

#include <cstdlib>
#include <sstream>

vtkStandardNewMacro(mtImageComparison);

//------------------------------------------------------------------------------
void mtImageComparison::CaptureWindow(vtkRenderWindow* window, vtkImageData* image)
{
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->ShouldRerenderOff();
  capture->Update();
  image->DeepCopy(capture->GetOutput());
}

//------------------------------------------------------------------------------
bool mtImageComparison::CompareWindow(vtkRenderWindow* window)
{
  if (!window)
  {
    vtkErrorMacro("No render window to compare.");
    return false;
  }
  window->Render();
  vtkNew<vtkImageData> image;
  mtImageComparison::CaptureWindow(window, image);
  return this->CompareImage(image);
}

//------------------------------------------------------------------------------
bool mtImageComparison::WriteImage(vtkImageData* image, const std::string& fileName)
{
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(fileName.c_str());
  writer->SetInputData(image);
  writer->Write();
  return writer->GetErrorCode() == 0;
}

//------------------------------------------------------------------------------
bool mtImageComparison::WriteWindow(vtkRenderWindow* window, const std::string& fileName)
{
  vtkNew<vtkImageData> image;
  mtImageComparison::CaptureWindow(window, image);
  return mtImageComparison::WriteImage(image, fileName);
}

//------------------------------------------------------------------------------
bool mtImageComparison::CompareImage(vtkImageData* input)
{
  this->LastError = -1.0;
  if (!input || input->GetNumberOfPoints() == 0)
  {
    this->LastMessage = "no image to compare";
    vtkErrorMacro(<< this->LastMessage);
    return false;
  }
  if (this->BaselineFileName.empty())
  {
    this->LastMessage = "no baseline file name set";
    vtkErrorMacro(<< this->LastMessage);
    return false;
  }

  // Compare RGB only: the alpha of a captured window carries no picture.
  vtkNew<vtkImageData> image;
  if (input->GetNumberOfScalarComponents() > 3)
  {
    vtkNew<vtkImageExtractComponents> rgb;
    rgb->SetInputData(input);
    rgb->SetComponents(0, 1, 2);
    rgb->Update();
    image->DeepCopy(rgb->GetOutput());
  }
  else
  {
    image->DeepCopy(input);
  }

  const std::string name =
    vtksys::SystemTools::GetFilenameWithoutLastExtension(this->BaselineFileName);
  const std::string captured = this->OutputDirectory + "/" + name + ".png";
  vtksys::SystemTools::MakeDirectory(this->OutputDirectory);
  const char* update = std::getenv("MATRIXTREE_UPDATE_BASELINES");
  if (update && std::string(update) == "1")
  {
    this->WriteImage(image, this->BaselineFileName);
    this->LastMessage = "baseline written to " + this->BaselineFileName +
      " (MATRIXTREE_UPDATE_BASELINES=1); rerun without it to compare";
    vtkWarningMacro(<< this->LastMessage);
    return false;
  }
  if (!vtksys::SystemTools::FileExists(this->BaselineFileName, true))
  {
    this->WriteImage(image, captured);
    this->LastMessage = "baseline " + this->BaselineFileName + " is missing; the image is at " +
      captured + " (commit it as the baseline if it is right)";
    vtkErrorMacro(<< this->LastMessage);
    return false;
  }

  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(this->BaselineFileName.c_str());
  reader->Update();
  vtkNew<vtkImageData> baseline;
  if (reader->GetOutput()->GetNumberOfScalarComponents() > 3)
  {
    vtkNew<vtkImageExtractComponents> rgb;
    rgb->SetInputConnection(reader->GetOutputPort());
    rgb->SetComponents(0, 1, 2);
    rgb->Update();
    baseline->DeepCopy(rgb->GetOutput());
  }
  else
  {
    baseline->DeepCopy(reader->GetOutput());
  }

  int imageDims[3], baselineDims[3];
  image->GetDimensions(imageDims);
  baseline->GetDimensions(baselineDims);
  if (imageDims[0] != baselineDims[0] || imageDims[1] != baselineDims[1])
  {
    this->WriteImage(image, captured);
    std::ostringstream message;
    message << "image is " << imageDims[0] << "x" << imageDims[1] << " but baseline "
            << this->BaselineFileName << " is " << baselineDims[0] << "x" << baselineDims[1]
            << "; the image is at " << captured;
    this->LastMessage = message.str();
    vtkErrorMacro(<< this->LastMessage);
    return false;
  }

  vtkNew<vtkImageDifference> difference;
  difference->SetInputData(image);
  difference->SetImageData(baseline);
  difference->Update();
  this->LastError = difference->GetThresholdedError();

  std::ostringstream message;
  message << "thresholded error " << this->LastError << " against " << this->BaselineFileName
          << " (threshold " << this->Threshold << ")";
  const bool passed = this->LastError <= this->Threshold;
  if (!passed)
  {
    this->WriteImage(image, captured);
    this->WriteImage(difference->GetOutput(), this->OutputDirectory + "/" + name + ".diff.png");
    message << "; the image is at " << captured;
  }
  this->LastMessage = message.str();
  return passed;
}

//------------------------------------------------------------------------------
void mtImageComparison::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Baseline File Name: "
     << (this->BaselineFileName.empty() ? "(none)" : this->BaselineFileName) << "\n";
  os << indent << "Output Directory: " << this->OutputDirectory << "\n";
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "Last Error: " << this->LastError << "\n";
}

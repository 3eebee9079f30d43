/**
 * @class   mtImageComparison
 * @brief   Regression-image harness: compares a rendered window with a committed baseline.
 *
 * Captures the color buffer of a render window (vtkWindowToImageFilter, RGB, back buffer) and
 * compares it with a baseline PNG through vtkImageDifference, the measure VTK's own regression
 * tests use. The comparison passes when the thresholded error is at most Threshold.
 *
 * When the comparison fails, or the baseline is missing, the captured image (`<name>.png`) and
 * the difference image (`<name>.diff.png`) are written to OutputDirectory so that a failure can
 * be looked at and, when the change is intended, the new image committed as the baseline. With
 * the environment variable MATRIXTREE_UPDATE_BASELINES=1 the baseline itself is (re)written and
 * the comparison fails, so that an update is never mistaken for a pass.
 *
 * Rendering tests run under `xvfb-run` in a Release build (VTK 9.1 is X-only here and Mesa traps
 * floating-point exceptions in Debug builds).
 *
 * Test support (the library mtImageComparison of Testing/): neither installed nor wrapped.
 */
#ifndef mtImageComparison_h
#define mtImageComparison_h

#include "vtkObject.h"

#include <string> // for std::string

class vtkImageData;
class vtkRenderWindow;

class mtImageComparison : public vtkObject
{
public:
  static mtImageComparison* New();
  vtkTypeMacro(mtImageComparison, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The baseline PNG to compare against. */
  vtkSetStdStringFromCharMacro(BaselineFileName);
  vtkGetCharFromStdStringMacro(BaselineFileName);
  ///@}

  ///@{
  /** Where captured and difference images go on failure (default: the current directory). */
  vtkSetStdStringFromCharMacro(OutputDirectory);
  vtkGetCharFromStdStringMacro(OutputDirectory);
  ///@}

  ///@{
  /** The largest thresholded error (vtkImageDifference) that passes. Default 10, VTK's own. */
  vtkSetClampMacro(Threshold, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Threshold, double);
  ///@}

  /** Renders the window, captures it and compares. Returns true when it passes. */
  bool CompareWindow(vtkRenderWindow* window);

  /** Compares an RGB or RGBA image with the baseline. Returns true when it passes. */
  bool CompareImage(vtkImageData* image);

  /** Captures the color buffer of a window that has been rendered (RGB, unsigned char; the
   * window is not rendered again). */
  static void CaptureWindow(vtkRenderWindow* window, vtkImageData* image);

  /** Writes an image, or the color buffer of a rendered window, as PNG; false when the file
   * could not be written. */
  static bool WriteImage(vtkImageData* image, const std::string& fileName);
  static bool WriteWindow(vtkRenderWindow* window, const std::string& fileName);

  /** The thresholded error of the last comparison (-1 before any, or without a baseline). */
  vtkGetMacro(LastError, double);

  /** What the last comparison found, in one sentence. */
  const char* GetLastMessage() const { return this->LastMessage.c_str(); }

protected:
  mtImageComparison() = default;
  ~mtImageComparison() override = default;

private:
  mtImageComparison(const mtImageComparison&) = delete;
  void operator=(const mtImageComparison&) = delete;

  std::string BaselineFileName;
  std::string OutputDirectory = ".";
  double Threshold = 10.0;
  double LastError = -1.0;
  std::string LastMessage;
};

#endif

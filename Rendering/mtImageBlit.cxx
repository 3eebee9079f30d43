#include "mtImageBlit.h"

#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

mtImageBlit::mtImageBlit() = default;
mtImageBlit::~mtImageBlit() = default;

void mtImageBlit::Draw(
  vtkRenderer* renderer, int width, int height, const float* rgba, const float* depth, bool blend)
{
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!window || width <= 0 || height <= 0)
  {
    return;
  }
  if (!this->Color)
  {
    this->Color = vtkSmartPointer<vtkTextureObject>::New();
    this->Depth = vtkSmartPointer<vtkTextureObject>::New();
  }
  for (vtkTextureObject* texture : { this->Color.Get(), this->Depth.Get() })
  {
    texture->SetContext(window);
    texture->SetMinificationFilter(vtkTextureObject::Nearest);
    texture->SetMagnificationFilter(vtkTextureObject::Nearest);
    texture->SetWrapS(vtkTextureObject::ClampToEdge);
    texture->SetWrapT(vtkTextureObject::ClampToEdge);
  }
  this->Color->Create2DFromRaw(width, height, 4, VTK_FLOAT, const_cast<float*>(rgba));
  if (!blend)
  {
    this->Depth->Create2DFromRaw(width, height, 1, VTK_FLOAT, const_cast<float*>(depth));
  }

  if (!this->Quad)
  {
    std::string fragment = vtkOpenGLRenderUtilities::GetFullScreenQuadFragmentShaderTemplate();
    vtkShaderProgram::Substitute(fragment, "//VTK::FSQ::Decl",
      "uniform sampler2D colorTexture;\nuniform sampler2D depthTexture;\nuniform int useDepth;\n");
    vtkShaderProgram::Substitute(fragment, "//VTK::FSQ::Impl",
      "  vec4 color = texture2D(colorTexture, texCoord);\n"
      "  if (useDepth == 1)\n"
      "  {\n"
      "    float depth = texture2D(depthTexture, texCoord).r;\n"
      "    if (depth >= 1.0) { discard; }\n"
      "    gl_FragDepth = depth;\n"
      "  }\n"
      "  else\n"
      "  {\n"
      "    if (color.a <= 0.0) { discard; }\n"
      "    gl_FragDepth = gl_FragCoord.z;\n"
      "  }\n"
      "  gl_FragData[0] = color;\n");
    this->Quad.reset(new vtkOpenGLQuadHelper(window, nullptr, fragment.c_str(), nullptr));
  }
  else
  {
    window->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  }
  vtkShaderProgram* program = this->Quad->Program;
  if (!program || !program->GetCompiled())
  {
    return;
  }

  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blending(state, GL_BLEND);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglDepthFunc depthFunc(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  if (blend)
  {
    state->vtkglDisable(GL_DEPTH_TEST);
    state->vtkglDepthMask(GL_FALSE);
    state->vtkglEnable(GL_BLEND);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  }
  else
  {
    state->vtkglEnable(GL_DEPTH_TEST);
    state->vtkglDepthFunc(GL_LEQUAL);
    state->vtkglDepthMask(GL_TRUE);
    state->vtkglDisable(GL_BLEND);
  }
  this->Color->Activate();
  program->SetUniformi("colorTexture", this->Color->GetTextureUnit());
  if (!blend)
  {
    this->Depth->Activate();
    program->SetUniformi("depthTexture", this->Depth->GetTextureUnit());
  }
  program->SetUniformi("useDepth", blend ? 0 : 1);
  this->Quad->Render();
  this->Color->Deactivate();
  if (!blend)
  {
    this->Depth->Deactivate();
  }
}

void mtImageBlit::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Quad)
  {
    this->Quad->ReleaseGraphicsResources(window);
    this->Quad.reset();
  }
  if (this->Color)
  {
    this->Color->ReleaseGraphicsResources(window);
    this->Depth->ReleaseGraphicsResources(window);
  }
}

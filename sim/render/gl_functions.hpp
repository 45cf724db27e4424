#pragma once
// The GL entry points the renderer uses, loaded at run time from OSMesa (no
// GLEW): the GL 3.3 core functions by their PFNGL...PROC types, and the GL
// 1.x ones by plain function pointer types.

#include <GL/osmesa.h>  // pulls gl.h and glext.h (PFNGL...PROC typedefs)

namespace asaa::sim {

// the GL 3.3 entry points we use, loaded with OSMesaGetProcAddress (no GLEW)
#define ASAA_GL_FUNCS(X)                                        \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                  \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                  \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)            \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                            \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                            \
  X(PFNGLBUFFERDATAPROC, BufferData)                            \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                      \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)          \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)        \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)  \
  X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)          \
  X(PFNGLVERTEXATTRIB3FPROC, VertexAttrib3f)                    \
  X(PFNGLCREATESHADERPROC, CreateShader)                        \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                        \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                      \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                          \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                      \
  X(PFNGLATTACHSHADERPROC, AttachShader)                        \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                          \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                        \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)              \
  X(PFNGLDELETESHADERPROC, DeleteShader)                        \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                      \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                            \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)            \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                              \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                              \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                  \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                  \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)  \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)    \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)            \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)          \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)          \
  X(PFNGLDRAWBUFFERSPROC, DrawBuffers)                          \
  X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                      \
  X(PFNGLCLEARBUFFERIVPROC, ClearBufferiv)                      \
  X(PFNGLDRAWELEMENTSINSTANCEDPROC, DrawElementsInstanced)      \
  X(PFNGLMULTIDRAWELEMENTSPROC, MultiDrawElements)

using PfnViewport = void (*)(GLint, GLint, GLsizei, GLsizei);
using PfnEnable = void (*)(GLenum);
using PfnCullFace = void (*)(GLenum);
using PfnDepthFunc = void (*)(GLenum);
using PfnDrawArrays = void (*)(GLenum, GLint, GLsizei);
using PfnReadBuffer = void (*)(GLenum);
using PfnReadPixels = void (*)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*);
using PfnPixelStorei = void (*)(GLenum, GLint);
using PfnGetError = GLenum (*)();
using PfnFinish = void (*)();

#define ASAA_GL_BASE_FUNCS(X)   \
  X(PfnViewport, Viewport)      \
  X(PfnEnable, Enable)          \
  X(PfnEnable, Disable)         \
  X(PfnCullFace, CullFace)      \
  X(PfnCullFace, FrontFace)     \
  X(PfnDepthFunc, DepthFunc)    \
  X(PfnDrawArrays, DrawArrays)  \
  X(PfnReadBuffer, ReadBuffer)  \
  X(PfnReadPixels, ReadPixels)  \
  X(PfnPixelStorei, PixelStorei) \
  X(PfnGetError, GetError)      \
  X(PfnFinish, Finish)

/// The loaded entry points, named without their gl prefix.
struct Gl {
#define ASAA_DECLARE(type, name) type name = nullptr;
  ASAA_GL_FUNCS(ASAA_DECLARE)
  ASAA_GL_BASE_FUNCS(ASAA_DECLARE)
#undef ASAA_DECLARE

  /// Loads every entry point with OSMesaGetProcAddress (a context must be
  /// current); throws std::runtime_error naming one that is missing.
  void Load();
};

}  // namespace asaa::sim

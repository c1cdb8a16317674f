// Mesa's offscreen OpenGL (OSMesa), opened when the first picture is drawn rather than linked: linking
// it loads Mesa's shader compiler (LLVM) into every isoring process, 45 ms of start-up on the
// benchmark machine, twice per run with the huge-page re-exec (process_memory.h), whether or not the
// run draws anything.
#pragma once

#include <GL/osmesa.h>
#include <GL/gl.h>

// Every OSMesa and OpenGL function the renderer calls.
#define ISORING_OSMESA_FUNCTIONS(X) \
  X(OSMesaCreateContextExt)         \
  X(OSMesaMakeCurrent)              \
  X(OSMesaPixelStore)               \
  X(glBegin)                        \
  X(glBlendFunc)                    \
  X(glClear)                        \
  X(glClearColor)                   \
  X(glColor3f)                      \
  X(glColor4f)                      \
  X(glColorMaterial)                \
  X(glColorPointer)                 \
  X(glDisable)                      \
  X(glDisableClientState)           \
  X(glDrawElements)                 \
  X(glEnable)                       \
  X(glEnableClientState)            \
  X(glEnd)                          \
  X(glFinish)                       \
  X(glGetIntegerv)                  \
  X(glLightModelfv)                 \
  X(glLightModeli)                  \
  X(glLightfv)                      \
  X(glLineWidth)                    \
  X(glLoadIdentity)                 \
  X(glMatrixMode)                   \
  X(glNormalPointer)                \
  X(glOrtho)                        \
  X(glPopMatrix)                    \
  X(glPushMatrix)                   \
  X(glScaled)                       \
  X(glTranslated)                   \
  X(glVertex3d)                     \
  X(glVertexPointer)                \
  X(glViewport)

namespace isoring::render {

struct OsMesaApi {
#define ISORING_OSMESA_POINTER(name) decltype(&::name) name = nullptr;
  ISORING_OSMESA_FUNCTIONS(ISORING_OSMESA_POINTER)
#undef ISORING_OSMESA_POINTER
};

// The library's functions, loaded once (thread-safe). Throws std::runtime_error naming the library
// when it cannot be opened or lacks one of them.
const OsMesaApi& osmesa();

}  // namespace isoring::render

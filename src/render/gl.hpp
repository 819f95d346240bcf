// OpenGL declarations: libOSMesa exports the GL functions themselves, so no loader (platform.md).
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES
#endif
#include <GL/gl.h>
#include <GL/glext.h>

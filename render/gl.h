// OpenGL with prototypes, as OSMesa exports them. Also force-included into ImGui's OpenGL3
// backend, which otherwise loads libGL.so.1 and never sees the OSMesa context
// (../shared/docs/stack-notes.md).
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>

#pragma once
/// @file
/// The OpenGL 3.3 core declarations the renderer uses (glvnd's libOpenGL exports them all, so
/// no loader is needed). Include this instead of a GL header directly.

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

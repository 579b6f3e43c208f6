// The OpenGL 3.3 core API, called directly (glvnd's libOpenGL exports it; GL_GLEXT_PROTOTYPES is set by
// render/CMakeLists.txt), so no loader is needed.
#pragma once

#include <GL/gl.h>
#include <GL/glext.h>

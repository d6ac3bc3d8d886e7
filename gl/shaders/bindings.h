// Binding points shared by C++ (gl/src) and GLSL (#include "bindings.h"). Plain #defines work in both.
#ifndef KRAJINA_BINDINGS_H
#define KRAJINA_BINDINGS_H

#define KRAJINA_UBO_FRAME 0
#define KRAJINA_TEX_HEIGHT 0
#define KRAJINA_ATTR_POSITION 0

#endif

// Binding points shared by C++ (gl/src) and GLSL (#include "bindings.h"). Plain #defines work in both.
#ifndef KRAJINA_BINDINGS_H
#define KRAJINA_BINDINGS_H

#define KRAJINA_UBO_FRAME 0
#define KRAJINA_SSBO_RING_LEVELS 0
#define KRAJINA_TEX_HEIGHT 0
#define KRAJINA_TEX_SUN_VISIBILITY 1
#define KRAJINA_ATTR_POSITION 0
#define KRAJINA_ATTR_MORPH_DELTA 1
#define KRAJINA_ATTR_DRAW_A 2
#define KRAJINA_ATTR_DRAW_B 3
#define KRAJINA_ATTR_DRAW_I 4

#endif

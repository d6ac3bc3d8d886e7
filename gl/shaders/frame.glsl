// Every uniform block, declared once for C++ and GLSL (uniform_blocks.h).
#include "uniform_blocks.h"

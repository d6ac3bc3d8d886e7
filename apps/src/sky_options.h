// The sky's and the lighting's options moved into the scene's (scene_options.h); this header stays while
// `krajina view` still includes it.
#pragma once

#include "scene_options.h"

// SDL's events -> one frame's ViewerInput (viewer_controller.h). Each event goes to ImGui first; what the
// panel takes (a click on a slider, typing in a field) does not reach the controller.
#pragma once

#include "viewer_controller.h"

namespace krajina::app {

// Polls every pending SDL event. Precondition: SDL's video and ImGui's SDL backend are initialised.
ViewerInput pollViewerInput();

// The mouse stays put and reports relative motion while looking (SDL's relative mouse mode); call after each
// update with the state's `looking`.
void setMouseLook(bool looking);

}  // namespace krajina::app

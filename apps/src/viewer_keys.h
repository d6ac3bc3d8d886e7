// The viewer's controls, written down once: the key table below is what the controller dispatches on
// (viewer_controller.cpp), what `krajina view --keys` prints and what README.md's "Viewer controls" table
// must equal (ViewerKeysTest.readme). A key that is documented but does nothing, or that acts but is not
// documented, cannot exist: the controller reacts to a key only through its row here.
//
// Plain data: no SDL, ImGui or GL (viewer_sdl_input.cpp maps SDL's keys onto Key).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace krajina::app {

// krajina's own keys: what the user presses, the mouse's right button and wheel included.
enum class Key : std::uint8_t {
  MouseRight,  // held while the mouse moves: look around
  MouseWheel,  // turned: notches this frame (ViewerInput::wheel_notches)
  W,
  A,
  S,
  D,
  Q,
  E,
  Shift,  // either Shift: the modifier state, held
  Ctrl,   // either Ctrl
  G,
  R,
  F1,
  F2,
  F3,
  F4,
  F12,
  Escape,
};
inline constexpr std::size_t kKeyCount = std::size_t(Key::Escape) + 1;

// What a key does. The controller's switch over these has no default, so an action without code fails to
// compile (-Wswitch).
enum class ViewerAction : std::uint8_t {
  Look,         // right button held: mouse motion turns the camera
  ChangeSpeed,  // wheel
  MoveForward,
  MoveLeft,
  MoveBack,
  MoveRight,
  MoveDown,
  MoveUp,
  Faster,  // held: the movement speed × 5
  Slower,  // held: × 0.2
  ToggleWalk,
  ResetView,
  TogglePanel,
  ToggleWireframe,
  ToggleColorByLevel,
  ToggleFreezeLod,
  Screenshot,
  Quit,
};

struct ViewerControl {
  Key key;
  ViewerAction action;
  std::string_view input;        // the key as users see it ("F3", "hold right mouse + move")
  std::string_view description;  // what it does, one line of Markdown (no '|')
};

// In README order. One row per key.
inline constexpr std::array kViewerControls{
    ViewerControl{Key::MouseRight, ViewerAction::Look, "hold right mouse + move",
                  "look around (0.15° a pixel)"},
    ViewerControl{Key::MouseWheel, ViewerAction::ChangeSpeed, "mouse wheel",
                  "set the flying speed (×1.25 a notch, 0.5 to 20000 m/s)"},
    ViewerControl{Key::W, ViewerAction::MoveForward, "W", "move forward"},
    ViewerControl{Key::A, ViewerAction::MoveLeft, "A", "move left"},
    ViewerControl{Key::S, ViewerAction::MoveBack, "S", "move back"},
    ViewerControl{Key::D, ViewerAction::MoveRight, "D", "move right"},
    ViewerControl{Key::Q, ViewerAction::MoveDown, "Q", "move down (flying)"},
    ViewerControl{Key::E, ViewerAction::MoveUp, "E", "move up (flying)"},
    ViewerControl{Key::Shift, ViewerAction::Faster, "Shift", "move 5× faster"},
    ViewerControl{Key::Ctrl, ViewerAction::Slower, "Ctrl", "move 5× slower"},
    ViewerControl{Key::G, ViewerAction::ToggleWalk, "G",
                  "walk mode: the camera stays at eye height on the terrain"},
    ViewerControl{Key::R, ViewerAction::ResetView, "R", "reset the view"},
    ViewerControl{
        Key::F1, ViewerAction::TogglePanel, "F1",
        "show / hide the panel (FPS, frame-time graph, triangles, camera, LOD method and error, "
        "wireframe, colour by level, freeze LOD, shadows and AO, the materials and the light map, the sun: "
        "manual, thesis circle or "
        "SPA with date, time, speed and place; the sky: model, tier, the thesis's sun term and "
        "AttColor, aerial perspective, sun shape and size, fog, exposure; the render scale, auto or fixed)"},
    ViewerControl{Key::F2, ViewerAction::ToggleWireframe, "F2", "wireframe"},
    ViewerControl{Key::F3, ViewerAction::ToggleColorByLevel, "F3", "colour the terrain by LOD level"},
    ViewerControl{Key::F4, ViewerAction::ToggleFreezeLod, "F4",
                  "freeze the LOD selection (fly around a frozen selection)"},
    ViewerControl{Key::F12, ViewerAction::Screenshot, "F12", "save a screenshot (`krajina-NNN.png`)"},
    ViewerControl{Key::Escape, ViewerAction::Quit, "Esc", "quit"},
};

// The table as Markdown: a header, then one row per control; what `krajina view --keys` prints and README's
// "Viewer controls" section holds. Ends with a newline.
std::string viewerControlsMarkdown();

}  // namespace krajina::app

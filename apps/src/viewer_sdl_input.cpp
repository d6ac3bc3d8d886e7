#include "viewer_sdl_input.h"

#include <SDL.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <optional>

namespace krajina::app {
namespace {

// The keyboard's keys. Movement reads the physical position (scancode: WASD stays under the left hand on any
// layout); the one-shot keys read the key's symbol (G is the key labelled G).
struct SdlKey {
  Key key;
  SDL_Scancode scancode;
  SDL_Keycode symbol;
};
constexpr std::array kSdlKeys{
    SdlKey{Key::W, SDL_SCANCODE_W, SDLK_w},       SdlKey{Key::A, SDL_SCANCODE_A, SDLK_a},
    SdlKey{Key::S, SDL_SCANCODE_S, SDLK_s},       SdlKey{Key::D, SDL_SCANCODE_D, SDLK_d},
    SdlKey{Key::Q, SDL_SCANCODE_Q, SDLK_q},       SdlKey{Key::E, SDL_SCANCODE_E, SDLK_e},
    SdlKey{Key::G, SDL_SCANCODE_G, SDLK_g},       SdlKey{Key::R, SDL_SCANCODE_R, SDLK_r},
    SdlKey{Key::F1, SDL_SCANCODE_F1, SDLK_F1},    SdlKey{Key::F2, SDL_SCANCODE_F2, SDLK_F2},
    SdlKey{Key::F3, SDL_SCANCODE_F3, SDLK_F3},    SdlKey{Key::F4, SDL_SCANCODE_F4, SDLK_F4},
    SdlKey{Key::F12, SDL_SCANCODE_F12, SDLK_F12}, SdlKey{Key::Escape, SDL_SCANCODE_ESCAPE, SDLK_ESCAPE},
};

// Every key of the table reaches the controller: the keyboard's through kSdlKeys, Shift and Ctrl through the
// modifier state, the mouse's through its events.
constexpr bool tableKeysMapped() {
  for (const ViewerControl& c : kViewerControls) {
    if (c.key == Key::MouseRight || c.key == Key::MouseWheel || c.key == Key::Shift || c.key == Key::Ctrl)
      continue;
    if (std::none_of(kSdlKeys.begin(), kSdlKeys.end(), [&](const SdlKey& k) { return k.key == c.key; }))
      return false;
  }
  return true;
}
static_assert(tableKeysMapped(), "a key of kViewerControls has no SDL key");

std::optional<Key> keyFromSymbol(SDL_Keycode symbol) {
  for (const SdlKey& k : kSdlKeys)
    if (k.symbol == symbol) return k.key;
  return std::nullopt;
}

}  // namespace

ViewerInput pollViewerInput() {
  ViewerInput in;
  SDL_Event e;
  while (SDL_PollEvent(&e)) {
    ImGui_ImplSDL2_ProcessEvent(&e);
    const ImGuiIO& io = ImGui::GetIO();
    switch (e.type) {
      case SDL_QUIT:
        in.close_window = true;
        break;
      case SDL_KEYDOWN:
        if (e.key.repeat == 0 && !io.WantCaptureKeyboard)
          if (const std::optional<Key> k = keyFromSymbol(e.key.keysym.sym)) in.press(*k);
        break;
      case SDL_MOUSEBUTTONDOWN:
        if (e.button.button == SDL_BUTTON_RIGHT && !io.WantCaptureMouse) in.press(Key::MouseRight);
        break;
      case SDL_MOUSEBUTTONUP:
        // Always: a look that started over the terrain ends wherever the button comes up.
        if (e.button.button == SDL_BUTTON_RIGHT) in.release(Key::MouseRight);
        break;
      case SDL_MOUSEMOTION:
        in.look_dx_px += e.motion.xrel;
        in.look_dy_px += e.motion.yrel;
        break;
      case SDL_MOUSEWHEEL:
        if (!io.WantCaptureMouse) in.wheel_notches += e.wheel.y;
        break;
      default:
        break;
    }
  }
  // Held keys from the keyboard's state after the events; not while the panel takes typed text.
  if (!ImGui::GetIO().WantTextInput) {
    const Uint8* keys = SDL_GetKeyboardState(nullptr);
    for (const SdlKey& k : kSdlKeys)
      if (keys[k.scancode]) in.hold(k.key);
    const SDL_Keymod mod = SDL_GetModState();
    if (mod & KMOD_SHIFT) in.hold(Key::Shift);
    if (mod & KMOD_CTRL) in.hold(Key::Ctrl);
  }
  if (SDL_GetMouseState(nullptr, nullptr) & SDL_BUTTON(SDL_BUTTON_RIGHT)) in.hold(Key::MouseRight);
  return in;
}

void setMouseLook(bool looking) {
  if (bool(SDL_GetRelativeMouseMode()) != looking) SDL_SetRelativeMouseMode(looking ? SDL_TRUE : SDL_FALSE);
}

}  // namespace krajina::app

// Dear ImGui over the scene: its context with the SDL2 and OpenGL3 backends, the font
// (DejaVu Sans Mono when installed, else ImGui's own), no ini file (a station keeps no
// layout between runs). Frame() opens a frame whose foreground draw list the HUD draws
// into; Render() draws it over what the scene left in the framebuffer.
#pragma once

#include <expected>
#include <memory>

#include "client/station/gl_window.h"
#include "shared/common/error.h"

struct ImDrawList;
struct ImFont;

namespace sortie::station {

class Overlay {
 public:
  static std::expected<std::unique_ptr<Overlay>, Error> Create(GlWindow& window);
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  // Passes an SDL event to ImGui (for its panels).
  void HandleEvent(const void* sdl_event);
  ImDrawList& Frame();
  void Render();
  ImFont* Font() const { return font_; }

 private:
  Overlay() = default;
  GlWindow* window_ = nullptr;
  ImFont* font_ = nullptr;
};

}  // namespace sortie::station

// The station's window and its OpenGL 3.3 core context (SDL2, entry points through
// libepoxy). Headless, the window is made by SDL's "offscreen" video driver, which
// renders through Mesa's EGL (llvmpipe when there is no GPU): the same pixels, no X
// server, which is how the tests and `--headless --screenshot` render.
//
// One per process, on the thread that renders; it owns SDL's video subsystem.
#pragma once

#include <cstdint>
#include <expected>
#include <memory>
#include <string>
#include <vector>

#include "shared/common/error.h"

struct SDL_Window;

namespace sortie::station {

struct WindowOptions {
  int width = 1280;
  int height = 720;
  bool headless = false;  // SDL's offscreen driver; no display needed
  bool vsync = true;      // ignored headless
  std::string title = "Sortie station";
};

class GlWindow {
 public:
  // Fails with SDL's reason (no display, no GL 3.3 core) naming what it tried.
  static std::expected<std::unique_ptr<GlWindow>, Error> Open(const WindowOptions& options);
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  int Width() const { return width_; }
  int Height() const { return height_; }
  SDL_Window* Sdl() const { return window_; }
  void* Context() const { return context_; }
  // "llvmpipe (LLVM 15.0.6, 256 bits)": what renders, for the log and the figures.
  const std::string& Renderer() const { return renderer_; }
  bool SoftwareRenderer() const;

  void Swap();
  // The back buffer's pixels, RGBA, top row first (call before Swap).
  std::vector<std::uint8_t> ReadPixels() const;

 private:
  GlWindow() = default;
  SDL_Window* window_ = nullptr;
  void* context_ = nullptr;
  int width_ = 0, height_ = 0;
  std::string renderer_;
};

// Writes RGBA pixels (top row first) as a PNG. Fails naming the file.
std::expected<void, Error> WritePng(const std::string& path, int width, int height,
                                    const std::vector<std::uint8_t>& rgba);

}  // namespace sortie::station

#include "client/station/gl_window.h"

#include <SDL2/SDL.h>
#include <epoxy/gl.h>

#include <cstring>

// Debian's libstb carries the implementation.
#include <stb_image_write.h>

namespace sortie::station {

std::expected<std::unique_ptr<GlWindow>, Error> GlWindow::Open(const WindowOptions& options) {
  if (options.headless) SDL_SetHint(SDL_HINT_VIDEODRIVER, "offscreen");
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0)
    return std::unexpected(Error{std::string("cannot start SDL video") + (options.headless ? " (offscreen)" : "") +
                                 ": " + SDL_GetError()});
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  SDL_GL_SetAttribute(SDL_GL_DEPTH_SIZE, 24);
  std::unique_ptr<GlWindow> w(new GlWindow);
  w->window_ = SDL_CreateWindow(options.title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, options.width,
                                options.height, SDL_WINDOW_OPENGL | (options.headless ? 0 : SDL_WINDOW_RESIZABLE));
  if (!w->window_) return std::unexpected(Error{std::string("cannot open a window: ") + SDL_GetError()});
  w->context_ = SDL_GL_CreateContext(w->window_);
  if (!w->context_)
    return std::unexpected(Error{std::string("no OpenGL 3.3 core context: ") + SDL_GetError()});
  SDL_GL_MakeCurrent(w->window_, w->context_);
  if (!options.headless) SDL_GL_SetSwapInterval(options.vsync ? 1 : 0);
  w->width_ = options.width;
  w->height_ = options.height;
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  w->renderer_ = renderer ? renderer : "unknown";
  return w;
}

GlWindow::~GlWindow() {
  if (context_) SDL_GL_DeleteContext(context_);
  if (window_) SDL_DestroyWindow(window_);
  SDL_QuitSubSystem(SDL_INIT_VIDEO);
}

bool GlWindow::SoftwareRenderer() const {
  return renderer_.find("llvmpipe") != std::string::npos || renderer_.find("softpipe") != std::string::npos;
}

void GlWindow::Swap() { SDL_GL_SwapWindow(window_); }

std::vector<std::uint8_t> GlWindow::ReadPixels() const {
  std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(width_) * height_ * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  std::vector<std::uint8_t> top_down(bottom_up.size());
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_; ++y)
    std::memcpy(top_down.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  return top_down;
}

std::expected<void, Error> WritePng(const std::string& path, int width, int height,
                                    const std::vector<std::uint8_t>& rgba) {
  if (rgba.size() != static_cast<std::size_t>(width) * height * 4)
    return std::unexpected(Error{path + ": " + std::to_string(rgba.size()) + " bytes are not " +
                                 std::to_string(width) + "x" + std::to_string(height) + " RGBA pixels"});
  if (stbi_write_png(path.c_str(), width, height, 4, rgba.data(), width * 4) == 0)
    return std::unexpected(Error{path + ": cannot write the PNG"});
  return {};
}

}  // namespace sortie::station

#include "client/station/overlay.h"

#include <SDL2/SDL.h>
#include <backends/imgui_impl_opengl3.h>
#include <backends/imgui_impl_sdl.h>
#include <imgui.h>

#include <filesystem>

namespace sortie::station {
namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf";  // fonts-dejavu-core

}  // namespace

std::expected<std::unique_ptr<Overlay>, Error> Overlay::Create(GlWindow& window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  std::unique_ptr<Overlay> o(new Overlay);
  o->window_ = &window;
  if (std::filesystem::exists(kFont)) o->font_ = io.Fonts->AddFontFromFileTTF(kFont, 32.0f);
  if (!o->font_) o->font_ = io.Fonts->AddFontDefault();
  if (!ImGui_ImplSDL2_InitForOpenGL(window.Sdl(), window.Context()))
    return std::unexpected(Error{"ImGui: the SDL2 backend did not start"});
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) return std::unexpected(Error{"ImGui: the OpenGL3 backend did not start"});
  return o;
}

Overlay::~Overlay() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplSDL2_Shutdown();
  ImGui::DestroyContext();
}

void Overlay::HandleEvent(const void* event) { ImGui_ImplSDL2_ProcessEvent(static_cast<const SDL_Event*>(event)); }

ImDrawList& Overlay::Frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplSDL2_NewFrame();
  // Headless there is no display to ask: the window's size is the frame's.
  ImGui::GetIO().DisplaySize = ImVec2(static_cast<float>(window_->Width()), static_cast<float>(window_->Height()));
  ImGui::NewFrame();
  return *ImGui::GetForegroundDrawList();
}

void Overlay::Render() {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace sortie::station

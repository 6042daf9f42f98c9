#include "client/station/sound.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sortie::station {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double Wrap(double phase) { return phase - std::floor(phase); }

}  // namespace

void SoundSynth::Render(const SoundState& s, float* out, std::size_t count) {
  const double dt = 1.0 / rate_;
  const double power = std::clamp(s.power, 0.0, 1.0);
  if (s.hits > hits_heard_) thump_ = 1.0;  // a hit since the last block
  hits_heard_ = s.hits;
  const double thump_decay = std::exp(-dt / 0.04);
  for (std::size_t i = 0; i < count; ++i) {
    // White noise, and a low-passed copy for the roar.
    noise_ = noise_ * 1664525u + 1013904223u;
    const double white = static_cast<double>(noise_ >> 8) / static_cast<double>(1u << 24) * 2.0 - 1.0;
    noise_low_ += (white - noise_low_) * (0.05 + 0.25 * power);
    double v = 0.0;
    switch (s.engine) {
      case SoundState::Engine::kJet: {
        const double whine_hz = 400.0 + 800.0 * power;
        whine_phase_ = Wrap(whine_phase_ + whine_hz * dt);
        v += (0.25 + 0.35 * power) * noise_low_ + 0.06 * std::sin(kTwoPi * whine_phase_);
        break;
      }
      case SoundState::Engine::kPiston: {
        // Four cylinders, two revolutions a cycle: two pulses a revolution, 550..2700 rpm.
        const double rpm = 550.0 + 2150.0 * power;
        engine_phase_ = Wrap(engine_phase_ + 2.0 * rpm / 60.0 * dt);
        const double pulse = std::exp(-12.0 * engine_phase_);
        v += 0.35 * pulse * (0.6 + 0.4 * white) + 0.1 * noise_low_;
        break;
      }
      case SoundState::Engine::kNone:
        break;
    }
    if (s.gun) {
      // The M61 at 100 rounds a second: a buzz of sharp reports.
      gun_phase_ = Wrap(gun_phase_ + 100.0 * dt);
      v += 0.5 * std::exp(-40.0 * gun_phase_) * white;
    }
    if (thump_ > 1e-4) {
      // A hit: a low, fast-decaying burst of the low-passed noise.
      v += 0.9 * thump_ * noise_low_ * 3.0;
      thump_ *= thump_decay;
    }
    if (s.stall_horn) {
      horn_phase_ = Wrap(horn_phase_ + kStallHornHz * dt);
      v += 0.3 * std::sin(kTwoPi * horn_phase_);
    }
    if (s.warning && std::fmod(t_, 0.5) < 0.25) {  // beeping, twice a second
      tone_phase_ = Wrap(tone_phase_ + kWarningToneHz * dt);
      v += 0.25 * std::sin(kTwoPi * tone_phase_);
    }
    out[i] = static_cast<float>(std::clamp(v, -1.0, 1.0));
    t_ += dt;
  }
}

std::expected<std::unique_ptr<SoundOutput>, Error> SoundOutput::Open() {
  if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0) return std::unexpected(Error{std::string("no audio: ") + SDL_GetError()});
  std::unique_ptr<SoundOutput> o(new SoundOutput);
  SDL_AudioSpec want{}, have{};
  want.freq = 48000;
  want.format = AUDIO_F32SYS;
  want.channels = 1;
  want.samples = 512;  // about 11 ms: a horn starts within a frame or so
  want.callback = &SoundOutput::Callback;
  want.userdata = o.get();
  o->device_ = SDL_OpenAudioDevice(nullptr, 0, &want, &have, 0);
  if (o->device_ == 0) {
    SDL_QuitSubSystem(SDL_INIT_AUDIO);
    return std::unexpected(Error{std::string("cannot open an audio device: ") + SDL_GetError()});
  }
  o->rate_ = have.freq;
  o->synth_ = std::make_unique<SoundSynth>(have.freq);
  SDL_PauseAudioDevice(o->device_, 0);
  return o;
}

SoundOutput::~SoundOutput() {
  if (device_) SDL_CloseAudioDevice(device_);
  SDL_QuitSubSystem(SDL_INIT_AUDIO);
}

void SoundOutput::Set(const SoundState& state) {
  std::lock_guard lock(mutex_);
  state_ = state;
}

void SoundOutput::Callback(void* self, Uint8* stream, int bytes) {
  auto* o = static_cast<SoundOutput*>(self);
  SoundState state;
  {
    std::lock_guard lock(o->mutex_);
    state = o->state_;
  }
  o->synth_->Render(state, reinterpret_cast<float*>(stream), static_cast<std::size_t>(bytes) / sizeof(float));
}

}  // namespace sortie::station

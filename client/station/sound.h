// The cockpit's sounds, synthesized (no asset files): the engine by kind and power (a
// jet's roar and whine, a piston engine's firing pulses at its rpm), the gun's burst,
// the stall-warning horn and the warning tone. SoundSynth is the pure generator (tested
// by the samples it makes); SoundOutput plays it through SDL2's audio (any driver: a
// sound card, or "disk" to a file for the tests), fed the state by the render thread.
#pragma once

#include <SDL2/SDL.h>

#include <cstdint>
#include <expected>
#include <memory>
#include <mutex>

#include "shared/common/error.h"

namespace sortie::station {

struct SoundState {
  enum class Engine { kNone, kJet, kPiston } engine = Engine::kJet;
  double power = 0.0;     // 0 idle .. 1 full (jets: throttle; pistons: their rpm fraction)
  bool gun = false;       // firing
  bool stall_horn = false;
  bool warning = false;   // over-g, pull up, lost link: a beeping tone
  // Counts the pilot's hits so far: each new one is heard as a short thump.
  std::uint64_t hits = 0;
};

// The horn's pitch: a reed horn's, about 1.6 kHz.
inline constexpr double kStallHornHz = 1600.0;
inline constexpr double kWarningToneHz = 800.0;

class SoundSynth {
 public:
  explicit SoundSynth(double sample_rate_hz) : rate_(sample_rate_hz) {}
  // Appends `count` mono samples (-1..1) of `state` to `out`, continuing where the last
  // call ended (phases and noise carry over, so there are no clicks).
  void Render(const SoundState& state, float* out, std::size_t count);

 private:
  double rate_;
  double t_ = 0.0;
  double engine_phase_ = 0.0, whine_phase_ = 0.0, gun_phase_ = 0.0, horn_phase_ = 0.0, tone_phase_ = 0.0;
  double noise_low_ = 0.0;
  std::uint64_t hits_heard_ = 0;
  double thump_ = 0.0;  // the newest hit's envelope, decaying
  std::uint32_t noise_ = 0x12345678u;
};

class SoundOutput {
 public:
  // Opens SDL's default audio device (SDL_AUDIODRIVER chooses the driver). Fails naming
  // why; the station then runs silent.
  static std::expected<std::unique_ptr<SoundOutput>, Error> Open();
  ~SoundOutput();
  SoundOutput(const SoundOutput&) = delete;
  SoundOutput& operator=(const SoundOutput&) = delete;
  void Set(const SoundState& state);
  int SampleRate() const { return rate_; }

 private:
  SoundOutput() = default;
  static void Callback(void* self, Uint8* stream, int bytes);
  SDL_AudioDeviceID device_ = 0;
  int rate_ = 48000;
  std::unique_ptr<SoundSynth> synth_;
  std::mutex mutex_;
  SoundState state_;  // guarded by mutex_ (the audio thread reads it)
};

}  // namespace sortie::station

// The cockpit's sounds: the synthesizer's horn and warning tone are there exactly when
// asked for (their frequency's energy by the Goertzel filter), a piston engine's
// pulses follow its rpm; and through SDL's "disk" audio driver, the samples a station's
// audio device plays reach the file with the horn at its end and not at its start.
#include "client/station/sound.h"

#include <gtest/gtest.h>

#include <SDL2/SDL.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <thread>
#include <vector>

#include "tests/support/server_process.h"

namespace sortie::station {
namespace {

// The power of `samples` at `hz` relative to their total power (Goertzel).
double ShareAt(const std::vector<float>& samples, double hz, double rate) {
  const double w = 2.0 * std::numbers::pi * hz / rate, coeff = 2.0 * std::cos(w);
  double s1 = 0, s2 = 0, total = 0;
  for (float x : samples) {
    const double s0 = x + coeff * s1 - s2;
    s2 = s1;
    s1 = s0;
    total += static_cast<double>(x) * x;
  }
  const double power = s1 * s1 + s2 * s2 - coeff * s1 * s2;
  return total > 0 ? power / (total * samples.size() / 2.0) : 0.0;
}

std::vector<float> Make(const SoundState& s, double seconds, double rate = 48000) {
  SoundSynth synth(rate);
  std::vector<float> out(static_cast<std::size_t>(seconds * rate));
  synth.Render(s, out.data(), out.size());
  return out;
}

TEST(SoundSynth, TheHornIsThereWhenAskedAndNotOtherwise) {
  SoundState quiet;
  quiet.engine = SoundState::Engine::kPiston;
  quiet.power = 0.7;
  SoundState horn = quiet;
  horn.stall_horn = true;
  const double with = ShareAt(Make(horn, 0.5), kStallHornHz, 48000), without = ShareAt(Make(quiet, 0.5), kStallHornHz, 48000);
  EXPECT_GT(with, 0.2) << "a good part of the sound is the horn";
  EXPECT_LT(without, 0.01);
  SoundState beeping = quiet;
  beeping.warning = true;
  EXPECT_GT(ShareAt(Make(beeping, 1.0), kWarningToneHz, 48000), 10 * ShareAt(Make(quiet, 1.0), kWarningToneHz, 48000));
}

TEST(SoundSynth, APistonEngineFiresTwiceARevolution) {
  SoundState s;
  s.engine = SoundState::Engine::kPiston;
  s.power = (2400.0 - 550.0) / 2150.0;  // 2400 rpm: 80 firing pulses a second
  const auto samples = Make(s, 1.0);
  EXPECT_GT(ShareAt(samples, 80.0, 48000), 5 * ShareAt(samples, 55.0, 48000));
}

TEST(SoundSynth, AHitIsAThump) {
  SoundState s;
  s.engine = SoundState::Engine::kNone;
  SoundSynth synth(48000);
  std::vector<float> quiet(4800), hit(4800);
  synth.Render(s, quiet.data(), quiet.size());
  s.hits = 1;
  synth.Render(s, hit.data(), hit.size());
  double e_quiet = 0, e_hit_start = 0, e_hit_end = 0;
  for (float x : quiet) e_quiet += x * x;
  for (std::size_t i = 0; i < 960; ++i) e_hit_start += hit[i] * hit[i];
  for (std::size_t i = 3840; i < 4800; ++i) e_hit_end += hit[i] * hit[i];
  EXPECT_EQ(e_quiet, 0.0) << "no engine, no hit: silence";
  EXPECT_GT(e_hit_start, 1e-3) << "the thump at once";
  // A 40 ms decay: the last 20 ms of the first 100 carry e^-4 of the first 20 ms.
  EXPECT_LT(e_hit_end, 0.05 * e_hit_start) << "and faded within 100 ms";
}

TEST(SoundOutput, TheDiskDriverGetsTheHornAfterItIsSet) {
  const auto dir = sortie::testing::UniqueTestDirectory(::testing::TempDir(), "sound");
  const std::string file = (dir / "audio.raw").string();
  ::setenv("SDL_AUDIODRIVER", "disk", 1);
  ::setenv("SDL_DISKAUDIOFILE", file.c_str(), 1);
  int rate = 0;
  {
    auto out = SoundOutput::Open();
    ASSERT_TRUE(out) << out.error().message;
    rate = (*out)->SampleRate();
    SoundState s;
    s.engine = SoundState::Engine::kJet;
    s.power = 0.5;
    (*out)->Set(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    s.stall_horn = true;
    (*out)->Set(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
  }
  std::ifstream in(file, std::ios::binary);
  std::vector<float> samples;
  float x;
  while (in.read(reinterpret_cast<char*>(&x), sizeof x)) samples.push_back(x);
  ASSERT_GT(samples.size(), static_cast<std::size_t>(rate));  // about 1.2 s written
  // The first and last quarters: far from the switch even if the audio thread ran late
  // on a loaded machine (which moves the switch within the file, never the order).
  const std::size_t quarter = samples.size() / 4;
  const std::vector<float> first(samples.begin(), samples.begin() + static_cast<long>(quarter));
  const std::vector<float> second(samples.end() - static_cast<long>(quarter), samples.end());
  EXPECT_LT(ShareAt(first, kStallHornHz, rate), 0.01);
  EXPECT_GT(ShareAt(second, kStallHornHz, rate), 0.1);
}

}  // namespace
}  // namespace sortie::station

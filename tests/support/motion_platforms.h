// The example 3-RPS trainer platform (deploy/motion/3rps-trainer.toml) as a [platform]
// table, for tests and benchmarks that write a platform file of their own around it.
#pragma once

namespace sortie::testing {

inline constexpr char k3RpsPlatformTable[] = R"([platform]
kind = "3rps"
base_radius_mm = 150.0
platform_radius_mm = 100.0
neutral_height_mm = 167.7
[platform.actuator]
min_mm = 150.0
max_mm = 200.0
max_speed_mm_s = 50.0
max_accel_mm_s2 = 500.0
)";

}  // namespace sortie::testing

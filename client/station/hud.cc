#include "client/station/hud.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::station {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
const ImU32 kHudGreen = IM_COL32(90, 255, 120, 255);
const ImU32 kWarnRed = IM_COL32(255, 60, 40, 255);
const ImU32 kWhite = IM_COL32(240, 240, 240, 255);
const ImU32 kDialFace = IM_COL32(20, 20, 22, 230);

ImVec2 V(const Eigen::Vector2d& p) { return ImVec2(static_cast<float>(p.x()), static_cast<float>(p.y())); }

void Text(ImDrawList& d, ImFont* font, float size, ImVec2 at, ImU32 colour, const char* text, bool centred = false) {
  if (centred) {
    const ImVec2 extent = font ? font->CalcTextSizeA(size, 1e9f, 0.0f, text) : ImVec2(0, 0);
    at.x -= 0.5f * extent.x;
    at.y -= 0.5f * extent.y;
  }
  d.AddText(font, size, at, colour, text);
}

// The NED direction at elevation `e` along heading `h`.
math::Vec3 Direction(double heading, double elevation) {
  return math::Vec3(std::cos(elevation) * std::cos(heading), std::cos(elevation) * std::sin(heading),
                    -std::sin(elevation));
}

void Dial(ImDrawList& d, ImVec2 centre, float radius) {
  d.AddCircleFilled(centre, radius, kDialFace, 48);
  d.AddCircle(centre, radius, IM_COL32(160, 160, 160, 255), 48, 2.0f);
}

void Needle(ImDrawList& d, ImVec2 centre, float length, double angle_rad, ImU32 colour, float thickness) {
  // Angle clockwise from straight up.
  const ImVec2 tip(centre.x + length * static_cast<float>(std::sin(angle_rad)),
                   centre.y - length * static_cast<float>(std::cos(angle_rad)));
  d.AddLine(centre, tip, colour, thickness);
}

}  // namespace

Attitude AttitudeOf(const math::Quat& q) {
  const math::EulerZyx e = math::EulerFromQuat(q);
  double heading = e.yaw_rad;
  if (heading < 0.0) heading += 2.0 * kPi;
  return {e.roll_rad, e.pitch_rad, heading};
}

void DrawFighterHud(ImDrawList& d, ImFont* font, const Camera& cam, const HudInfo& hud, int width, int height) {
  const FlightValues& f = hud.flight;
  char text_buffer[32];
  const Attitude att = AttitudeOf(f.q_ned_from_body);
  const float big = std::max(14.0f, height / 40.0f), small = big * 0.8f;
  const ImVec2 centre(0.5f * width, 0.5f * height);

  // Pitch ladder: a line every 5 degrees within 25 degrees of the nose, drawn where
  // that elevation lies along the heading.
  const int nose_deg = static_cast<int>(std::round(att.pitch / kDeg / 5.0)) * 5;
  for (int e = nose_deg - 25; e <= nose_deg + 25; e += 5) {
    if (e < -90 || e > 90) continue;
    const math::Vec3 middle = Direction(att.heading, e * kDeg);
    const math::Vec3 across(-std::sin(att.heading), std::cos(att.heading), 0.0);
    const auto p0 = ProjectDirection(cam, middle - 0.09 * across, width, height);
    const auto p1 = ProjectDirection(cam, middle - 0.025 * across, width, height);
    const auto p2 = ProjectDirection(cam, middle + 0.025 * across, width, height);
    const auto p3 = ProjectDirection(cam, middle + 0.09 * across, width, height);
    if (!p0 || !p1 || !p2 || !p3) continue;
    const float thickness = e == 0 ? 2.5f : 1.5f;
    if (e == 0) {
      d.AddLine(V(*p0 - 2.0 * (*p1 - *p0)), V(*p1), kHudGreen, thickness);
      d.AddLine(V(*p2), V(*p3 + 2.0 * (*p3 - *p2)), kHudGreen, thickness);
    } else {
      // Dashed below the horizon, as on the real ladder.
      const int dashes = e < 0 ? 3 : 1;
      for (int k = 0; k < dashes; ++k) {
        const double a = static_cast<double>(2 * k) / (2 * dashes - 1), b = static_cast<double>(2 * k + 1) / (2 * dashes - 1);
        d.AddLine(V(*p0 + a * (*p1 - *p0)), V(*p0 + b * (*p1 - *p0)), kHudGreen, thickness);
        d.AddLine(V(*p2 + a * (*p3 - *p2)), V(*p2 + b * (*p3 - *p2)), kHudGreen, thickness);
      }
      char label[8];
      std::snprintf(label, sizeof label, "%d", std::abs(e));
      Text(d, font, small, ImVec2(static_cast<float>(p3->x()) + 4, static_cast<float>(p3->y()) - small / 2), kHudGreen,
           label);
    }
  }

  // Flight-path marker: where the aircraft is going.
  if (f.velocity_ned_mps.norm() > 5.0)
    if (const auto fpm = ProjectDirection(cam, f.velocity_ned_mps.normalized(), width, height)) {
      const ImVec2 p = V(*fpm);
      d.AddCircle(p, 8.0f, kHudGreen, 16, 2.0f);
      d.AddLine(ImVec2(p.x - 20, p.y), ImVec2(p.x - 8, p.y), kHudGreen, 2.0f);
      d.AddLine(ImVec2(p.x + 8, p.y), ImVec2(p.x + 20, p.y), kHudGreen, 2.0f);
      d.AddLine(ImVec2(p.x, p.y - 8), ImVec2(p.x, p.y - 16), kHudGreen, 2.0f);
    }

  // Gun cross: the boresight, 2 degrees below the nose line (the gun's depression is
  // the gunsight's business; the cross marks where the barrel points).
  if (hud.armed)
    if (const auto gun = ProjectDirection(cam, f.q_ned_from_body * math::Vec3(1.0, 0.0, std::tan(2.0 * kDeg)), width,
                                          height)) {
      const ImVec2 p = V(*gun);
      d.AddLine(ImVec2(p.x - 12, p.y), ImVec2(p.x + 12, p.y), kHudGreen, 1.5f);
      d.AddLine(ImVec2(p.x, p.y - 12), ImVec2(p.x, p.y + 12), kHudGreen, 1.5f);
    }

  // The lead-computing pipper: a ring with a dot where the burst will pass the target,
  // and the range beside it. On the target: fire.
  if (hud.pipper_ned_m)
    if (const auto p = ProjectDirection(cam, *hud.pipper_ned_m - cam.position_ned_m, width, height)) {
      const ImVec2 at = V(*p);
      d.AddCircle(at, 22.0f, kHudGreen, 32, 2.0f);
      d.AddCircleFilled(at, 2.5f, kHudGreen);
      std::snprintf(text_buffer, sizeof text_buffer, "%.1f", hud.pipper_range_m / 1852.0);
      Text(d, font, small, ImVec2(at.x + 26.0f, at.y - small / 2), kHudGreen, text_buffer);
    }

  // Heading tape along the top.
  const float tape_y = 0.12f * height, tape_half = 0.18f * width;
  const double heading_deg = att.heading / kDeg;
  for (int h = static_cast<int>(heading_deg) - 30; h <= static_cast<int>(heading_deg) + 30; ++h) {
    if (h % 5 != 0) continue;
    const float x = centre.x + static_cast<float>((h - heading_deg) / 30.0) * tape_half;
    const bool major = h % 10 == 0;
    d.AddLine(ImVec2(x, tape_y), ImVec2(x, tape_y + (major ? 10.0f : 5.0f)), kHudGreen, 1.5f);
    if (major) {
      char label[8];
      std::snprintf(label, sizeof label, "%02d", ((h % 360 + 360) % 360) / 10);
      Text(d, font, small, ImVec2(x, tape_y - small), kHudGreen, label, true);
    }
  }
  d.AddTriangleFilled(ImVec2(centre.x, tape_y + 12), ImVec2(centre.x - 6, tape_y + 20), ImVec2(centre.x + 6, tape_y + 20),
                      kHudGreen);

  // Airspeed (calibrated, knots) left, altitude (feet) right, in boxes.
  char text[64];
  const float box_y = centre.y - big;
  std::snprintf(text, sizeof text, "%4.0f", f.calibrated_airspeed_mps / units::kMetresPerSecondPerKnot);
  d.AddRect(ImVec2(0.22f * width - 4, box_y - 4), ImVec2(0.22f * width + 4.2f * big, box_y + big + 4), kHudGreen);
  Text(d, font, big, ImVec2(0.22f * width, box_y), kHudGreen, text);
  std::snprintf(text, sizeof text, "%6.0f", units::MetresToFeet(-f.position_ned_m.z()));
  d.AddRect(ImVec2(0.70f * width - 4, box_y - 4), ImVec2(0.70f * width + 5.2f * big, box_y + big + 4), kHudGreen);
  Text(d, font, big, ImVec2(0.70f * width, box_y), kHudGreen, text);

  // Left column: g, alpha, Mach.
  const float col_x = 0.22f * width, row = big * 1.3f;
  std::snprintf(text, sizeof text, "G %4.1f", f.load_factor_g);
  Text(d, font, small, ImVec2(col_x, centre.y + 2 * row), f.load_factor_g > 9.0 ? kWarnRed : kHudGreen, text);
  std::snprintf(text, sizeof text, "a %4.1f", f.alpha_rad / kDeg);
  Text(d, font, small, ImVec2(col_x, centre.y + 3 * row), kHudGreen, text);
  std::snprintf(text, sizeof text, "M %4.2f", f.mach);
  Text(d, font, small, ImVec2(col_x, centre.y + 4 * row), kHudGreen, text);
  // Right column: rounds; bottom: the score.
  if (hud.armed) {
    std::snprintf(text, sizeof text, "GUN %3u", hud.rounds_left);
    Text(d, font, small, ImVec2(0.70f * width, centre.y + 2 * row), hud.rounds_left == 0 ? kWarnRed : kHudGreen, text);
  }
  if (!hud.score_line.empty())
    Text(d, font, small, ImVec2(centre.x, 0.88f * height), kHudGreen, hud.score_line.c_str(), true);
}

void DrawSixPack(ImDrawList& d, ImFont* font, const FlightValues& f, float size, int width, int height) {
  const Attitude att = AttitudeOf(f.q_ned_from_body);
  const float r = 0.46f * size, gap = 0.08f * size;
  const float y = static_cast<float>(height) - 0.5f * size - gap;
  const float x0 = 0.5f * static_cast<float>(width) - 2.5f * (size + gap);  // six dials, centred
  const auto centre = [&](int i) { return ImVec2(x0 + i * (size + gap), y); };
  char text[32];

  // Airspeed: 0..200 kt over 300 degrees.
  {
    const ImVec2 c = centre(0);
    Dial(d, c, r);
    const double kt = f.calibrated_airspeed_mps / units::kMetresPerSecondPerKnot;
    for (int k = 0; k <= 200; k += 20) Needle(d, c, r, (k / 200.0) * 300.0 * kDeg, IM_COL32(120, 120, 120, 255), 1.0f);
    Needle(d, c, 0.85f * r, std::clamp(kt, 0.0, 200.0) / 200.0 * 300.0 * kDeg, kWhite, 3.0f);
    std::snprintf(text, sizeof text, "%3.0f KT", kt);
    Text(d, font, 0.14f * size, ImVec2(c.x, c.y + 0.45f * r), kWhite, text, true);
  }
  // Attitude: sky and ground split by the horizon, rolled and shifted with pitch.
  {
    const ImVec2 c = centre(1);
    Dial(d, c, r);
    const float shift = static_cast<float>(std::clamp(att.pitch / (30.0 * kDeg), -1.0, 1.0)) * r * 0.8f;
    const float cs = static_cast<float>(std::cos(-att.roll)), sn = static_cast<float>(std::sin(-att.roll));
    const auto rotate = [&](float x, float yy) { return ImVec2(c.x + x * cs - yy * sn, c.y + x * sn + yy * cs); };
    // Ground half: a rotated quad below the horizon line, clipped by the dial roughly.
    d.AddQuadFilled(rotate(-r * 0.95f, shift), rotate(r * 0.95f, shift), rotate(r * 0.7f, r * 0.7f + shift),
                    rotate(-r * 0.7f, r * 0.7f + shift), IM_COL32(130, 85, 40, 255));
    d.AddQuadFilled(rotate(-r * 0.7f, -r * 0.7f + shift), rotate(r * 0.7f, -r * 0.7f + shift), rotate(r * 0.95f, shift),
                    rotate(-r * 0.95f, shift), IM_COL32(60, 120, 200, 255));
    d.AddLine(rotate(-r * 0.95f, shift), rotate(r * 0.95f, shift), kWhite, 2.0f);
    d.AddLine(ImVec2(c.x - 0.5f * r, c.y), ImVec2(c.x - 0.15f * r, c.y), IM_COL32(255, 200, 0, 255), 3.0f);
    d.AddLine(ImVec2(c.x + 0.15f * r, c.y), ImVec2(c.x + 0.5f * r, c.y), IM_COL32(255, 200, 0, 255), 3.0f);
  }
  // Altimeter: hundreds of feet on the long needle, thousands on the short one.
  {
    const ImVec2 c = centre(2);
    Dial(d, c, r);
    const double ft = units::MetresToFeet(-f.position_ned_m.z());
    Needle(d, c, 0.85f * r, std::fmod(ft, 1000.0) / 1000.0 * 2 * kPi, kWhite, 2.5f);
    Needle(d, c, 0.5f * r, std::fmod(ft, 10000.0) / 10000.0 * 2 * kPi, kWhite, 4.0f);
    std::snprintf(text, sizeof text, "%5.0f FT", ft);
    Text(d, font, 0.14f * size, ImVec2(c.x, c.y + 0.45f * r), kWhite, text, true);
  }
  // Turn coordinator: the yaw rate against a standard (3 deg/s) turn.
  {
    const ImVec2 c = centre(3);
    Dial(d, c, r);
    const double turn = f.omega_body_radps.z() / (3.0 * kDeg);
    const double wing = std::clamp(turn, -2.0, 2.0) * 20.0 * kDeg;
    const float cs = static_cast<float>(std::cos(wing)), sn = static_cast<float>(std::sin(wing));
    d.AddLine(ImVec2(c.x - 0.7f * r * cs, c.y - 0.7f * r * sn), ImVec2(c.x + 0.7f * r * cs, c.y + 0.7f * r * sn), kWhite,
              3.0f);
    Text(d, font, 0.12f * size, ImVec2(c.x, c.y + 0.5f * r), kWhite, "2 MIN", true);
  }
  // Heading: the card turns, the lubber line stays.
  {
    const ImVec2 c = centre(4);
    Dial(d, c, r);
    for (int k = 0; k < 36; k += 3) {
      const double a = k * 10.0 * kDeg - att.heading;
      char label[12];
      std::snprintf(label, sizeof label, "%d", k);
      Text(d, font, 0.12f * size,
           ImVec2(c.x + 0.72f * r * static_cast<float>(std::sin(a)), c.y - 0.72f * r * static_cast<float>(std::cos(a))),
           kWhite, k == 0 ? "N" : (k == 9 ? "E" : (k == 18 ? "S" : (k == 27 ? "W" : label))), true);
    }
    d.AddLine(ImVec2(c.x, c.y - 0.55f * r), ImVec2(c.x, c.y + 0.2f * r), IM_COL32(255, 200, 0, 255), 2.0f);
  }
  // Vertical speed: +-2000 ft/min over +-170 degrees from the left.
  {
    const ImVec2 c = centre(5);
    Dial(d, c, r);
    const double fpm = units::MetresToFeet(-f.velocity_ned_mps.z()) * 60.0;
    Needle(d, c, 0.85f * r, -90.0 * kDeg + std::clamp(fpm, -2000.0, 2000.0) / 2000.0 * 170.0 * kDeg, kWhite, 3.0f);
    std::snprintf(text, sizeof text, "%+5.0f", fpm);
    Text(d, font, 0.14f * size, ImVec2(c.x, c.y + 0.45f * r), kWhite, text, true);
  }
}

void DrawWarnings(ImDrawList& d, ImFont* font, const Warnings& w, int width, int height) {
  const float size = std::max(16.0f, height / 30.0f);
  float y = 0.2f * height;
  const auto band = [&](const char* text) {
    Text(d, font, size, ImVec2(0.5f * width, y), kWarnRed, text, true);
    y += size * 1.3f;
  };
  if (w.stall) band("STALL");
  else if (w.stall_horn) band("STALL WARNING");
  if (w.over_g) band("OVER G");
  if (w.ground_proximity) band("PULL UP");
  if (w.out_of_ammunition) band("OUT OF AMMUNITION");
  if (!w.banner.empty()) {
    const float h = size * 2.2f;
    d.AddRectFilled(ImVec2(0, 0.5f * height - h / 2), ImVec2(static_cast<float>(width), 0.5f * height + h / 2),
                    IM_COL32(0, 0, 0, 170));
    Text(d, font, size * 1.2f, ImVec2(0.5f * width, 0.5f * height), kWarnRed, w.banner.c_str(), true);
  }
}

}  // namespace sortie::station

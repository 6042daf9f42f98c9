// The Cessna 172's published handbook figures and the tolerances the validation tests
// hold the model to, in one place (the C172's counterpart of tests/support/published.h).
// Each figure names its source; each tolerance says why it is what it is. Where the
// model misses a figure, the miss is stated here with its cause, and the test holds the
// model to the measured miss (so that a change in either direction is noticed and
// docs/VALIDATION.md, "Cessna 172", is updated with it).
#pragma once

namespace sortie::testing::c172 {

// --- Sources.
// [POH]   Cessna Aircraft Company, Pilot's Operating Handbook, 1978 Skyhawk, Model 172N
//         (D1109-13), "Performance - Specifications" page: 2,300 lb, standard day, no
//         wind, hard dry runway. Read from the copy at
//         https://de.scribd.com/document/312253614/Cessna-172n-Poh-000 (also
//         https://tr.scribd.com/document/39298301/Cessna172NPOH).
// [C172R] JSBSim-Team/jsbsim aircraft/c172r/README.c172r, as the data README cites it
//         for the stall speeds (51 and 47 KCAS; a 172R figure, 30 deg flaps).
// [CHK]   A 172N club checklist built from that handbook, "Cessna 172N operating
//         speeds (KIAS) @ GW 2300": https://aandn.org/172chklist.htm (Vy 73, normal
//         take-off rotate 55).
// Not found in the search corpora: the 172N's airspeed calibration (KIAS to KCAS) and
// the short-field chart's lift-off speed; the speeds taken from [CHK] are therefore
// used as calibrated airspeeds, which at Vy and at rotation is within a few knots.

// --- Stall speeds, power off, 2,300 lb.
// Flaps up: 50 KCAS [POH]; 51 KCAS [C172R] and the data README. The model's figure is
// compared with 51, the value the brief and the data set carry.
inline constexpr double kStallCleanKcas = 51.0;
inline constexpr double kStallCleanKcasPoh172N = 50.0;
// Full flaps: 47 KCAS at 30 deg [C172R]. The 172N's 44 KCAS [POH] is for its 40 deg of
// flap, which this model (the c172p's 30 deg) does not have.
inline constexpr double kStallFullFlapKcas = 47.0;
// 3 kt: the model's stall is elevator-limited at the data's one c.g. (the elevator meets
// its 28 deg stop just past the lift peak), so the minimum speed depends on the entry (a
// scripted pilot holding altitude at 1 kt/s) and on that c.g., while the handbook gives
// one rounded figure per configuration. The 1 g estimate from the data's CLmax alone is
// 51.5 kt clean, 46.3 kt with 30 deg (data README).
inline constexpr double kStallToleranceKt = 3.0;

// --- Best rate of climb, sea level, full throttle, flaps up.
// 770 fpm [POH] at Vy 73 KIAS [CHK].
inline constexpr double kBestRateOfClimbFpm = 770.0;
inline constexpr double kBestRateOfClimbSpeedKcas = 73.0;
// 10 %: the rate is the excess thrust power over the weight, about 25 kW of some 80 kW
// of thrust power, so 10 % of it is 3 % of the thrust or of the drag, the spread of the
// handbook's configuration details the model has no knob for (cowl flaps, mixture,
// fairings, the airspeed system's error at Vy). Held at the model's best rate and at
// the handbook's Vy.
inline constexpr double kClimbRateTolerance = 0.10;
// Vy: missed, and the test holds the model to its measured miss within 2 kt. The model
// climbs best at 85 KCAS, 12 kt above 73. Measured cause, with both drag polars
// (c172_model.h, C172DragPolar): the NACA Report 640 propeller's efficiency rises from
// 0.64 at 60 KCAS to 0.75 at 85 KCAS (advance ratio 0.39 to 0.54) while the power the
// airframe needs changes little, so the rate-of-climb curve is flat from 69 to 93 KCAS
// (within 8 %) and its peak lies where the propeller's rise meets the drag's. With the
// c172p table the curve has a local peak at 69 KCAS (747 fpm) and a dip at 72-73 KCAS
// (the CDwbh table's breakpoints make the level drag rise from 69 to 73 KCAS); with the
// UIUC parabola (smooth) the peak is at 83 KCAS. The handbook's propeller and airframe
// data that would place it are not in the data set.
inline constexpr double kClimbSpeedModelKcas = 85.0;
inline constexpr double kClimbSpeedModelToleranceKt = 2.0;
// What the model climbs at the handbook's Vy, held to the same 10 %: 732 fpm.

// --- Cruise, 75 % power at 8,000 ft, standard day.
// 122 KTAS [POH].
inline constexpr double kCruiseKtas = 122.0;
// 4 kt (3 %): the power is set exactly, so this checks drag and propeller efficiency
// only; 3 % of speed is 9 % of drag, the spread of the handbook's own configuration
// details (mixture leaned to the handbook's schedule, fairings) that the model has no
// knob for. The blade angle is partly calibrated on this point's rpm (c172_model.h:
// 2,730 rpm, within 1 % of the red line), not on its speed.
inline constexpr double kCruiseToleranceKt = 4.0;
// Full throttle there: the engine model at the rpm the propeller turns (about 2,750) makes
// 76.9 % (Gagg-Ferrar at 2,700 rpm: 75.8 %).
inline constexpr double kCruiseFullThrottlePowerFraction = 0.769;

// --- Take-off ground roll, sea level, 15 deg C, flaps up, paved runway, no wind.
// 805 ft [POH]; rotation at 55 KIAS [CHK].
inline constexpr double kTakeoffGroundRollFt = 805.0;
inline constexpr double kRotationKcas = 55.0;
// 15 %: the roll goes as the square of the lift-off speed over the mean net force, so
// the pilot's technique alone (a lift-off 2 kt earlier or later is 7 % of the roll) and
// the tyres' rolling friction (the data's 0.02; 0.01-0.03 on pavement, 5 % of the
// roll either way) leave no tighter figure. Not calibrated on: the model's 758 ft
// (-6 %) checks the propeller's static and low-J thrust (2,420 N at the 2,292 rpm
// run-up).
inline constexpr double kTakeoffTolerance = 0.15;

}  // namespace sortie::testing::c172

// sortie-sim as a user runs it: the real binary, its exit codes, its one-line errors,
// and the files it writes.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace fs = std::filesystem;

struct SimRun {
  int exit_code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A CSV file's columns by name, as numbers.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;

  std::vector<double> Column(const std::string& name) const {
    std::vector<double> values;
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) {
        for (const auto& row : rows) values.push_back(std::stod(row.at(i)));
        return values;
      }
    ADD_FAILURE() << "no column " << name;
    return values;
  }
};

Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  const auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::stringstream stream(text);
    std::string cell;
    while (std::getline(stream, cell, ',')) cells.push_back(cell);
    return cells;
  };
  if (std::getline(in, line)) csv.names = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

// The number after `key` in the report line that starts with `key`.
double ReportValue(const std::string& report, const std::string& key) {
  const size_t at = report.find("\n" + key + " ");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no line " << key;
    return 0.0;
  }
  return std::stod(report.substr(at + 1 + key.size()));
}

class SortieSim : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("sortie_sim_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  SimRun Sim(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command = std::string(SORTIE_SIM_PATH) + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  }

  fs::path dir_;
};

TEST_F(SortieSim, DerivativesReproduceThePublishedCheckCase) {
  const SimRun run = Sim(
      "derivatives --aircraft f16 --textbook-units --constants textbook "
      "--state 500,0.5,-0.2,-1,1,-1,0.7,-0.8,0.9,1000,900,10000,90 --controls 0.9,20,-15,-20 --xcg 0.4");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Printed to seven figures; the model test holds every value to the book's precision.
  EXPECT_THAT(run.out, HasSubstr("VT'           -75.23723  ft/s^2"));
  EXPECT_THAT(run.out, HasSubstr("p'             12.62679  rad/s^2"));
  EXPECT_THAT(run.out, HasSubstr("alt'           248.1241  ft/s"));
}

TEST_F(SortieSim, TrimPrintsThePublishedCondition) {
  const SimRun run = Sim("trim --aircraft f16 --airspeed 500ft/s --altitude 0ft --xcg 0.35 --constants textbook");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("alpha             2.143398 deg"));
  EXPECT_THAT(run.out, HasSubstr("throttle          0.13"));
}

TEST_F(SortieSim, TrimReachesTheSlowestPublishedLevelTrim) {
  // Table 3.6-2's 130 ft/s row (alpha 45.6 deg, elevator 20.1 deg, throttle 0.816),
  // just beyond the tables, which the trim used to miss.
  const SimRun run = Sim("trim --airspeed 130ft/s --altitude 0ft --xcg 0.35 --constants textbook");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("alpha            45.59"));
  EXPECT_THAT(run.out, HasSubstr("elevator         20.09"));
  EXPECT_THAT(run.out, HasSubstr("throttle          0.815"));
  EXPECT_THAT(run.out, HasSubstr("warning       outside the tabulated envelope"));
}

TEST_F(SortieSim, TrimsTheTurnAsTheReferenceOrWithZeroSideslip) {
  // Table 3.6-3's coordinated turn (book: aileron 0.09891 deg, rudder -0.4218 deg; the
  // model test holds them to the book's precision) by default; --sideslip zero is the
  // other definition.
  const std::string turn = "trim --airspeed 502ft/s --altitude 0ft --xcg 0.3 --constants textbook --turn-rate 0.3rad/s";
  const SimRun reference = Sim(turn);
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  EXPECT_THAT(reference.out, HasSubstr("(coordinated turn, sideslip free)"));
  EXPECT_THAT(reference.out, HasSubstr("aileron           0.0988"));
  EXPECT_THAT(reference.out, HasSubstr("rudder           -0.4217"));
  const SimRun zero = Sim(turn + " --sideslip zero");
  ASSERT_EQ(zero.exit_code, 0) << zero.err;
  EXPECT_THAT(zero.out, HasSubstr("(coordinated turn, sideslip zero)"));
  EXPECT_THAT(zero.out, HasSubstr("beta              0.000000 deg"));
  EXPECT_EQ(Sim(turn + " --sideslip some").exit_code, 2);  // bad usage
}

TEST_F(SortieSim, PullUpBeyondFullThrottleNeedsTheUnboundedFlag) {
  const std::string pull = "trim --airspeed 502ft/s --altitude 0ft --xcg 0.3 --constants textbook --pitch-rate 0.3rad/s";
  const SimRun bounded = Sim(pull);
  EXPECT_EQ(bounded.exit_code, 1);  // the command could not do its work
  EXPECT_THAT(bounded.err, HasSubstr("needs throttle 1.023"));
  const SimRun unbounded = Sim(pull + " --unbounded-throttle");
  ASSERT_EQ(unbounded.exit_code, 0) << unbounded.err;
  EXPECT_THAT(unbounded.out, HasSubstr("throttle          1.023"));
}

TEST_F(SortieSim, FlyWritesOneRowPerIntervalAndSummarises) {
  const fs::path inputs = dir_ / "inputs.csv";
  std::ofstream(inputs) << "time_s,throttle,elevator_deg,aileron_deg,rudder_deg\n1.0,,-2,,\n1.5,,,,\n";
  const fs::path trajectory = dir_ / "trajectory.csv";
  const SimRun run = Sim("fly --aircraft f16 --trim-airspeed 502ft/s --trim-altitude 1000ft --xcg 0.35 --inputs " +
                      inputs.string() + " --seconds 3 --every 10 --out " + trajectory.string() + " --textbook-units");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream csv(trajectory);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(csv, line)) lines.push_back(line);
  ASSERT_FALSE(lines.empty());
  EXPECT_THAT(lines[0], StartsWith("time_s,VT,alpha,beta,phi,theta,psi,p,q,r,north,east,alt,power,"));
  // t = 0, then every 10 ms to 3 s inclusive: 301 rows after the header.
  EXPECT_EQ(lines.size(), 302u);
  EXPECT_THAT(lines[1], StartsWith("0.000,502,"));
  EXPECT_THAT(lines.back(), StartsWith("3.000,"));
  EXPECT_THAT(run.out, HasSubstr("flew          3.000 s in 3000 RK4 steps of 1 ms, inputs: 2 rows"));
  EXPECT_THAT(run.out, HasSubstr("wrote         301 rows"));
}

TEST_F(SortieSim, BadValuesGiveOneLineNamingTheFlagAndExitTwo) {
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"trim --airspeed 502 --altitude 0ft", "sortie-sim: --airspeed: '502' needs a unit (m/s, ft/s, kt, km/h)\n"},
      {"trim --airspeed 502ft/s --altitude 0ft --bogus", "sortie-sim: The following argument was not expected: --bogus\n"},
      {"trim --airspeed 502ft/s --altitude 0ft --constants nice", "sortie-sim: --constants: nice not in {exact,textbook}\n"},
      {"trim --airspeed 502ft/s --altitude 0ft --aircraft b52",
       "sortie-sim: --aircraft: unknown type 'b52' (known: f16, c172)\n"},
      {"trim --airspeed 502ft/s --altitude 0ft --xcg 0.9",
       "sortie-sim: --xcg: xcg must be within [0.100000, 0.600000] (fraction of cbar), got 0.900000\n"},
      {"derivatives --state 1,2,3 --controls 0.5,0,0,0", "sortie-sim: --state: expected 13 comma-separated numbers, got 3\n"},
      {"fly --trim-airspeed 502ft/s --trim-altitude 0ft --out x.csv --inputs /nonexistent/in.csv",
       "sortie-sim: --inputs: cannot open /nonexistent/in.csv\n"},
  };
  for (const Case& c : cases) {
    const SimRun run = Sim(c.args);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    EXPECT_EQ(run.err, c.message) << c.args;
  }
}

TEST_F(SortieSim, AnUnreachableTrimFailsWithExitOne) {
  const SimRun run = Sim("trim --airspeed 90ft/s --altitude 0ft");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("no straight-flight trim at 27.4 m/s"));
}

TEST_F(SortieSim, DamagedDataDirectoryFailsTheLoadWithFileAndLine) {
  // Copy the shipped data, truncate one table, and point --data at it.
  const fs::path data = dir_ / "data";
  fs::create_directories(data);
  for (const auto& entry : fs::directory_iterator(SORTIE_F16_DATA_DIR))
    if (entry.path().extension() == ".csv") fs::copy_file(entry.path(), data / entry.path().filename());
  std::string cx = Slurp(data / "cx.csv");
  cx.erase(cx.rfind("45,"));
  std::ofstream(data / "cx.csv") << cx;
  const SimRun run = Sim("trim --airspeed 502ft/s --altitude 0ft --data " + data.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("F-16 data: cx.csv:13: expected 12 data lines"));
  fs::remove(data / "dndr.csv");
  EXPECT_THAT(Sim("trim --airspeed 502ft/s --altitude 0ft --data " + data.string()).err,
              HasSubstr("cx.csv:13"));  // first problem wins; files are read in order
}

TEST_F(SortieSim, FlyWithActuatorsShowsCommandsAndLaggingPositions) {
  const fs::path inputs = dir_ / "inputs.csv";
  std::ofstream(inputs) << "time_s,throttle,elevator_deg,aileron_deg,rudder_deg\n0.5,,-10,,\n";
  const fs::path trajectory = dir_ / "trajectory.csv";
  const SimRun run = Sim("fly --trim-airspeed 502ft/s --trim-altitude 1000ft --inputs " + inputs.string() +
                         " --seconds 1 --every 100 --out " + trajectory.string() + " --actuators");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("through the actuators"));
  std::ifstream csv(trajectory);
  std::string header, line, last;
  std::getline(csv, header);
  EXPECT_THAT(header, ::testing::EndsWith(",elevator_cmd_deg,aileron_cmd_deg,rudder_cmd_deg"));
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 11u);
  // At 0.6 s the command is -10 deg but the elevator, limited to 60 deg/s, has moved
  // exactly 6 deg from its trim position in the 0.1 s since (the lag alone would move it
  // faster: 20 rad/s * 9 deg = 180 deg/s at first). Printed to 6 figures.
  const auto field = [&](const std::string& row, const std::string& name) {
    std::vector<std::string> names, values;
    std::stringstream h(header), v(row);
    std::string cell;
    while (std::getline(h, cell, ',')) names.push_back(cell);
    while (std::getline(v, cell, ',')) values.push_back(cell);
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return std::stod(values.at(i));
    ADD_FAILURE() << name;
    return 0.0;
  };
  const double trim = field(rows[0], "elevator_deg");
  EXPECT_DOUBLE_EQ(field(rows[6], "elevator_cmd_deg"), -10.0);
  EXPECT_NEAR(field(rows[6], "elevator_deg"), trim - 6.0, 1e-4);
}

TEST_F(SortieSim, ManeuverWritesItsCsvAndFigures) {
  const SimRun list = Sim("maneuver --list");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_THAT(list.out, HasSubstr("figure-eight"));
  const SimRun run = Sim("maneuver roll --out " + dir_.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("rms_rate_error"));
  for (const char* file : {"roll.csv", "roll_path.png", "roll_rates.png", "roll_surfaces.png", "roll_air.png"}) {
    ASSERT_TRUE(fs::exists(dir_ / file)) << file;
    EXPECT_GT(fs::file_size(dir_ / file), 1000u) << file;
  }
  // PNG signature: gnuplot wrote images, not error text.
  std::ifstream png(dir_ / "roll_rates.png", std::ios::binary);
  char signature[8] = {};
  png.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
  const SimRun unknown = Sim("maneuver loop --out " + dir_.string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown name 'loop'"));
}

// --- The Cessna 172 through trim, fly and maneuver.

TEST_F(SortieSim, C172TrimIsPlausibleAndBalanced) {
  const SimRun run = Sim("trim --aircraft c172 --airspeed 90kt --altitude 3000ft");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, StartsWith("# Cessna 172 trim (straight), 2300 lb"));
  // A 90 kt cruise at 3000 ft takes about half the O-320's 160 hp: the throttle well
  // inside its travel, the elevator within a few degrees of neutral (its travel is
  // -28..23 deg), the alpha a cruise's few degrees.
  const double throttle = ReportValue(run.out, "throttle");
  EXPECT_GT(throttle, 0.4);
  EXPECT_LT(throttle, 0.9);
  const double elevator = ReportValue(run.out, "elevator");
  EXPECT_GT(elevator, -5.0);
  EXPECT_LT(elevator, 3.0);
  const double alpha = ReportValue(run.out, "alpha");
  EXPECT_GT(alpha, 1.0);
  EXPECT_LT(alpha, 6.0);
  // Every residual derivative is at rounding level (the trim test holds them to its own
  // tolerance); 1e-8 in SI is far below anything that would move the aircraft.
  const size_t at = run.out.find("\nresiduals ");
  ASSERT_NE(at, std::string::npos);
  std::string line = run.out.substr(at + 1, run.out.find('\n', at + 1) - at - 1);
  std::replace(line.begin(), line.end(), ',', ' ');
  std::stringstream words(line);
  std::string word;
  int residuals = 0;
  while (words >> word) {
    if (word.find('e') == std::string::npos || !(std::isdigit(word[0]) || word[0] == '-')) continue;
    EXPECT_LT(std::fabs(std::stod(word)), 1e-8) << line;
    ++residuals;
  }
  EXPECT_EQ(residuals, 7) << line;

  // A steady climb at full throttle solves its flight-path angle: a climb.
  const SimRun climb = Sim("trim --aircraft c172 --airspeed 70kt --altitude 0ft --throttle 1 --flaps 0deg");
  ASSERT_EQ(climb.exit_code, 0) << climb.err;
  EXPECT_THAT(climb.out, HasSubstr("(steady climb at throttle 1.000)"));
  EXPECT_GT(ReportValue(climb.out, "climb_angle"), 3.0);
}

TEST_F(SortieSim, C172FlyWithTrimInputsHoldsTheTrimAltitude) {
  const fs::path inputs = dir_ / "inputs.csv";
  std::ofstream(inputs) << "time_s,throttle,elevator_deg,aileron_deg,rudder_deg\n0,,,,\n5.0,,,,\n";
  const fs::path trajectory = dir_ / "trajectory.csv";
  const SimRun run = Sim("fly --aircraft c172 --trim-airspeed 90kt --trim-altitude 3000ft --inputs " +
                         inputs.string() + " --seconds 10 --every 10 --out " + trajectory.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("flew          10.000 s in 10000 RK4 steps of 1 ms, inputs: 2 rows"));
  const Csv csv = ReadCsv(trajectory);
  ASSERT_FALSE(csv.names.empty());
  EXPECT_EQ(csv.names.front(), "time_s");
  EXPECT_EQ(csv.names.at(1), "position_ned_m.x");  // the C172's state list, field by field
  // t = 0, then every 10 ms to 10 s inclusive.
  ASSERT_EQ(csv.rows.size(), 1001u);
  EXPECT_EQ(csv.rows.back().front(), "10.000");
  // Empty cells are the trim's values, so the aircraft stays trimmed. Its residuals
  // (rounding level, see above) move it by far less than a millimetre in 10 s; 0.1 m
  // is loose against that and tight against a wrong input held: 0.1 deg more
  // elevator loses 2.3 m in these 10 s, 1 % more throttle gains 0.7 m.
  const std::vector<double> altitude = csv.Column("altitude_m");
  const double trim_altitude = 3000.0 * 0.3048;
  for (double h : altitude) EXPECT_NEAR(h, trim_altitude, 0.1);
  for (double throttle : csv.Column("input_throttle")) EXPECT_DOUBLE_EQ(throttle, csv.Column("input_throttle")[0]);

  // An input outside the C172's travel is bad usage, naming the file and line.
  std::ofstream(inputs) << "time_s,throttle,elevator_deg,aileron_deg,rudder_deg\n1,,,,20\n";
  const SimRun bad = Sim("fly --aircraft c172 --trim-airspeed 90kt --trim-altitude 3000ft --inputs " +
                         inputs.string() + " --out " + trajectory.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("inputs.csv:2: rudder_deg 20 is outside"));
}

TEST_F(SortieSim, C172ManeuverRollsAsTheStickDoes) {
  // Half right stick for 2 s, then half left for 3.5 s, then centred: through the
  // mechanical ailerons the bank goes right, then through level to the left.
  const fs::path commands = dir_ / "rolls.csv";
  std::ofstream(commands) << "time_s,stick_roll,stick_pitch,stick_yaw,throttle\n1,0.5,0,0,\n3,-0.5,0,0,\n6.5,0,0,0,\n";
  const SimRun run = Sim("maneuver --aircraft c172 --commands " + commands.string() + " --every 100 --out " +
                         dir_.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("inputs: 3 stick rows"));
  const Csv csv = ReadCsv(dir_ / "rolls.csv");
  const std::vector<double> time = csv.Column("time_s"), bank = csv.Column("roll_deg"),
                            stick = csv.Column("stick_roll");
  ASSERT_EQ(time.size(), 76u);  // 0 .. 7.5 s every 0.1 s
  const auto at = [&](double t) {
    for (size_t i = 0; i < time.size(); ++i)
      if (std::fabs(time[i] - t) < 1e-6) return i;
    ADD_FAILURE() << t;
    return size_t{0};
  };
  EXPECT_LT(std::fabs(bank[at(1.0)]), 1.0);  // trimmed wings level until the first row
  EXPECT_DOUBLE_EQ(stick[at(2.0)], 0.5);
  EXPECT_GT(bank[at(3.0)], 20.0);  // right stick: right bank
  EXPECT_DOUBLE_EQ(stick[at(5.0)], -0.5);
  EXPECT_LT(bank[at(6.5)], -20.0);  // left stick: through level to a left bank
  // The rate-command manoeuvres are the F-16's.
  const SimRun named = Sim("maneuver roll --aircraft c172 --out " + dir_.string());
  EXPECT_EQ(named.exit_code, 2);
  EXPECT_THAT(named.err, HasSubstr("'roll' is a rate-command manoeuvre for the f16 only"));
  const SimRun list = Sim("maneuver --list");
  EXPECT_THAT(list.out, HasSubstr("roll          [f16] "));
  EXPECT_THAT(list.out, HasSubstr("--commands    [f16, c172] "));
}

TEST_F(SortieSim, OptionsOfOneTypeAreErrorsWithAnother) {
  const std::string c172_trim = "trim --aircraft c172 --airspeed 90kt --altitude 3000ft ";
  const std::string c172_fly = "fly --aircraft c172 --trim-airspeed 90kt --trim-altitude 3000ft --out x.csv ";
  const std::string c172_maneuver = "maneuver --aircraft c172 --commands x.csv ";
  struct Case {
    std::string args, option, command;
  };
  const std::vector<Case> f16_only = {
      {c172_trim + "--constants textbook", "--constants", "trim"},
      {c172_trim + "--xcg 0.3", "--xcg", "trim"},
      {c172_trim + "--data /tmp", "--data", "trim"},
      {c172_trim + "--turn-rate 3deg/s", "--turn-rate", "trim"},
      {c172_trim + "--pitch-rate 3deg/s", "--pitch-rate", "trim"},
      {c172_trim + "--sideslip zero", "--sideslip", "trim"},
      {c172_trim + "--unbounded-throttle", "--unbounded-throttle", "trim"},
      {c172_fly + "--xcg 0.3", "--xcg", "fly"},
      {c172_fly + "--constants exact", "--constants", "fly"},
      {c172_fly + "--textbook-units", "--textbook-units", "fly"},
      {c172_fly + "--actuators", "--actuators", "fly"},
      {c172_maneuver + "--xcg 0.3", "--xcg", "maneuver"},
      {c172_maneuver + "--constants textbook", "--constants", "maneuver"},
  };
  for (const Case& c : f16_only) {
    const SimRun run = Sim(c.args);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    EXPECT_EQ(run.err, "sortie-sim: " + c.command + ": " + c.option + " applies to the f16 only, not to the c172\n")
        << c.args;
  }
  const std::vector<Case> c172_only = {
      {"trim --airspeed 500ft/s --altitude 0ft --flaps 10deg", "--flaps", "trim"},
      {"trim --airspeed 500ft/s --altitude 0ft --weight 2000lb", "--weight", "trim"},
      {"trim --airspeed 500ft/s --altitude 0ft --throttle 1", "--throttle", "trim"},
      {"maneuver --commands x.csv --control-mode assisted", "--control-mode", "maneuver"},
  };
  for (const Case& c : c172_only) {
    const SimRun run = Sim(c.args);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    EXPECT_EQ(run.err, "sortie-sim: " + c.command + ": " + c.option + " applies to the c172 only, not to the f16\n")
        << c.args;
  }
  const SimRun derivatives = Sim("derivatives --aircraft c172 --state 1,2,3,4,5,6,7,8,9,10,11,12,13 --controls 0,0,0,0");
  EXPECT_EQ(derivatives.exit_code, 2);
  EXPECT_THAT(derivatives.err, HasSubstr("derivatives: the 13-state textbook derivatives are the f16's"));
}

TEST_F(SortieSim, HelpDocumentsTheCommands) {
  const SimRun run = Sim("fly --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.out, HasSubstr("--trim-airspeed"));
  EXPECT_THAT(run.out, HasSubstr("m/s, ft/s, kt, km/h"));
  EXPECT_THAT(run.out, HasSubstr("--textbook-units"));
  EXPECT_THAT(run.out, HasSubstr("for the c172 the elevator"));  // what the C172's input file holds
}

}  // namespace

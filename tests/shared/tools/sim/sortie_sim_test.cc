// sortie-sim as a user runs it: the real binary, its exit codes, its one-line errors,
// and the files it writes.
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
      {"trim --airspeed 502ft/s --altitude 0ft --aircraft b52", "sortie-sim: --aircraft: b52 not in {f16}\n"},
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

TEST_F(SortieSim, HelpDocumentsTheCommands) {
  const SimRun run = Sim("fly --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.out, HasSubstr("--trim-airspeed"));
  EXPECT_THAT(run.out, HasSubstr("m/s, ft/s, kt, km/h"));
  EXPECT_THAT(run.out, HasSubstr("--textbook-units"));
}

}  // namespace

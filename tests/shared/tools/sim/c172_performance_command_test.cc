// sortie-sim performance as a user runs it: the real binary prints the C172's figures,
// and a bad flag or value is one line on stderr with exit code 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

SimRun Sim(const std::string& args) {
  const fs::path dir =
      fs::path(::testing::TempDir()) /
      ("c172_performance_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(dir);
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command =
      std::string(SORTIE_SIM_PATH) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  SimRun run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  fs::remove_all(dir);
  return run;
}

TEST(SortieSimPerformance, PrintsTheCruiseFigure) {
  const SimRun run = Sim("performance --aircraft c172 --figure cruise");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, StartsWith("# Cessna 172 performance, 2300 lb (1043.3 kg), flaps 0 deg"));
  EXPECT_THAT(run.out, HasSubstr("cruise, 75 % power  121.0 KTAS  at 8000 ft"));
}

TEST(SortieSimPerformance, TakesWeightAndAltitudeWithUnits) {
  const SimRun run = Sim("performance --weight 1000kg --altitude 4000ft --figure cruise");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("2205 lb (1000.0 kg)"));
  EXPECT_THAT(run.out, HasSubstr("at 4000 ft"));
}

TEST(SortieSimPerformance, BadValuesAreOneLineAndExitTwo) {
  for (const std::string args :
       {"performance --flaps 15deg", "performance --weight 2000", "performance --weight 5000lb",
        "performance --aircraft f16", "performance --altitude high", "performance --speed 3kt"}) {
    const SimRun run = Sim(args);
    EXPECT_EQ(run.exit_code, 2) << args;
    EXPECT_THAT(run.err, StartsWith("sortie-sim: ")) << args;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << ": " << run.err;
    EXPECT_TRUE(run.out.empty() || run.out.starts_with("#")) << args;
  }
}

}  // namespace

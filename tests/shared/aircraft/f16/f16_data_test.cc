// Loading the F-16 data: the shipped files load, and every kind of damaged file fails
// the load with its file, line and what was expected; nothing half-loaded survives.
#include "shared/aircraft/f16/f16_data.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/edited_data_files.h"

namespace sortie::aircraft {
namespace {

using ::testing::HasSubstr;
using sortie::testing::ReplaceFirst;

// The embedded files, with edits applied per file name.
struct EditedFiles : sortie::testing::EditedDataFiles<F16Data, LoadF16Data> {
  EditedFiles() : EditedDataFiles(EmbeddedF16DataFiles()) {}
};

std::string LoadError(const EditedFiles& files) { return files.LoadError(); }

TEST(F16Data, ShippedFilesLoad) {
  const auto data = LoadEmbeddedF16Data();
  ASSERT_TRUE(data.has_value()) << data.error().message;
  EXPECT_EQ(data->mass.weight_lbf, 20500.0);
  EXPECT_EQ(data->aero.cx.values[0][0], -0.099);      // alpha -10, elevator -24
  EXPECT_EQ(data->aero.damping.values[11][kCYp], -2.27);  // alpha 45, printed value kept
  EXPECT_EQ(data->engine.thrust_max_lbf.values[5][0], 28886.0);
  EXPECT_EQ(data->rad_to_deg_reference, 57.29578);
  EXPECT_EQ(EmbeddedF16DataFiles().size(), F16DataFileNames().size());
}

TEST(F16Data, MissingFileIsNamed) {
  EditedFiles files;
  files.Remove("dnda.csv");
  EXPECT_THAT(LoadError(files), HasSubstr("dnda.csv: no such file"));
}

TEST(F16Data, TruncatedTableNamesTheMissingRow) {
  EditedFiles files;
  std::string& cm = files["cm.csv"];
  cm.erase(cm.rfind("45,"));  // drop the alpha = 45 row
  EXPECT_THAT(LoadError(files), HasSubstr("cm.csv:13: expected 12 data lines"));
}

TEST(F16Data, MalformedCellNamesLineAndColumn) {
  EditedFiles files;
  ReplaceFirst(files["cl.csv"], "-0.017", "-0.0l7");
  EXPECT_THAT(LoadError(files), HasSubstr("cl.csv:4: expected a finite number in column 4, found '-0.0l7'"));
}

TEST(F16Data, ShortRowIsRejected) {
  EditedFiles files;
  ReplaceFirst(files["dlda.csv"], "\n5,-0.056,", "\n5,");
  EXPECT_THAT(LoadError(files), HasSubstr("dlda.csv:5: expected 8 fields (breakpoint and 7 values), found 7"));
}

TEST(F16Data, WrongBreakpointIsRejected) {
  EditedFiles files;
  ReplaceFirst(files["thrust_mil.csv"], "\n0.4,", "\n0.5,");
  EXPECT_THAT(LoadError(files), HasSubstr("thrust_mil.csv:4: expected row breakpoint"));
}

TEST(F16Data, WrongHeaderIsRejected) {
  EditedFiles files;
  ReplaceFirst(files["cx.csv"], "alpha_deg|elevator_deg", "alpha_deg|aileron_deg");
  EXPECT_THAT(LoadError(files), HasSubstr("cx.csv:1: expected header cell 'alpha_deg|elevator_deg'"));
}

TEST(F16Data, UnknownConstantIsNamed) {
  EditedFiles files;
  ReplaceFirst(files["model_constants.csv"], "aero,cz_el,", "aero,cz_elev,");
  EXPECT_THAT(LoadError(files), HasSubstr("unknown constant 'aero.cz_elev'"));
}

TEST(F16Data, MissingConstantIsNamed) {
  EditedFiles files;
  std::string& mass = files["mass_properties.csv"];
  const size_t at = mass.find("\nIzz,");
  mass.erase(at, mass.find('\n', at + 1) - at);
  EXPECT_THAT(LoadError(files), HasSubstr("missing constant 'Izz'"));
}

TEST(F16Data, ConstantInTheWrongUnitIsRejected) {
  EditedFiles files;
  ReplaceFirst(files["mass_properties.csv"], "b,30.0,ft,", "b,30.0,m,");
  EXPECT_THAT(LoadError(files), HasSubstr("expected unit 'ft' for 'b', found 'm'"));
}

TEST(F16Data, ImplausibleValueIsRejected) {
  EditedFiles files;
  ReplaceFirst(files["mass_properties.csv"], "Iyy,55814.0,", "Iyy,-55814.0,");
  EXPECT_THAT(LoadError(files), HasSubstr("inertias must be positive"));
}

}  // namespace
}  // namespace sortie::aircraft

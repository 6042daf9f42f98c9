// Loading the C172 data: the shipped files load with their printed values, and every
// kind of damaged file fails the load with its file, line and what was expected.
#include "shared/aircraft/c172/c172_data.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "shared/aircraft/c172/c172_model.h"
#include "tests/support/edited_data_files.h"

namespace sortie::aircraft {
namespace {

using ::testing::HasSubstr;
using sortie::testing::ReplaceFirst;

// The embedded files, with edits applied per file name.
struct EditedFiles : sortie::testing::EditedDataFiles<C172Data, LoadC172Data> {
  EditedFiles() : EditedDataFiles(EmbeddedC172DataFiles()) {}
};

std::string LoadError(const EditedFiles& files) { return files.LoadError(); }

TEST(C172Data, ShippedFilesLoad) {
  const auto d = LoadEmbeddedC172Data();
  ASSERT_TRUE(d.has_value()) << d.error().message;
  EXPECT_EQ(d->geometry.wing_area_ft2, 174.0);
  EXPECT_EQ(d->aero.cm_elevator, -1.122);
  EXPECT_EQ(d->tables.cl_wbh.values[12][0], 1.47);  // CLmax at alpha 0.28 rad
  EXPECT_EQ(d->tables.cl_wbh.rows.x[12], 0.28);
  EXPECT_EQ(d->tables.cd_wbh.values[25][3], 0.1866);
  // NACA Report 640's charts: CT at J = 0 and 15 deg, CP at J = 3 and 30 deg.
  EXPECT_EQ(d->propeller.ct.values[0][0], 0.0990);
  EXPECT_EQ(d->propeller.ct.columns.x[3], 30.0);
  EXPECT_EQ(d->propeller.cp.rows.x[18], 3.0);
  EXPECT_EQ(d->propeller.cp.values[18][3], -0.1200);
  EXPECT_EQ(d->gear.main_spring_lbf_ft, 5400.0);
  EXPECT_EQ(d->structure[kTail].x, 231.6);
  EXPECT_EQ(EmbeddedC172DataFiles().size(), C172DataFileNames().size());
  // The model's geometry from it: AERORP 2.2 in aft of and 22.9 in above the c.g.
  const auto m = MakeC172Model(*d, {});
  ASSERT_TRUE(m.has_value()) << m.error().message;
  EXPECT_NEAR(m->aero_ref_body_m.x(), -2.2 * 0.0254, 1e-12);
  EXPECT_NEAR(m->aero_ref_body_m.z(), -22.9 * 0.0254, 1e-12);
  EXPECT_NEAR(m->mass.mass_kg, 2300.0 * 0.45359237, 1e-9);
}

TEST(C172Data, MissingFileIsNamed) {
  EditedFiles files;
  files.Remove("c172p_CDwbh.csv");
  EXPECT_THAT(LoadError(files), HasSubstr("c172p_CDwbh.csv: no such file"));
}

TEST(C172Data, UnknownMisspeltOrMissingNamesFailWithTheLine) {
  {
    EditedFiles files;
    ReplaceFirst(files["coefficients.csv"], "CLde,", "CLdee,");
    const std::string e = LoadError(files);
    EXPECT_THAT(e, HasSubstr("coefficients.csv:"));
    EXPECT_THAT(e, HasSubstr("unknown name 'CLdee'"));
  }
  {
    EditedFiles files;
    ReplaceFirst(files["coefficients.csv"], "gear_main_spring_lbft,5400,lbf/ft",
                 "gear_main_spring_lbft,5400,N/m");
    EXPECT_THAT(LoadError(files),
                HasSubstr("expected unit 'lbf/ft' for 'gear_main_spring_lbft', found 'N/m'"));
  }
  {
    EditedFiles files;
    ReplaceFirst(files["coefficients.csv"], "Cmq,-12.4,", "Cmq,abc,");
    EXPECT_THAT(LoadError(files), HasSubstr("expected a finite number for 'Cmq'"));
  }
  {
    EditedFiles files;
    ReplaceFirst(files["coefficients.csv"], "Cnr,-0.0937,1/rad,JSBSim c172p.xml Cnr\n", "");
    EXPECT_THAT(LoadError(files), HasSubstr("missing 'Cnr'"));
  }
}

TEST(C172Data, DamagedTablesFailWithTheLine) {
  {
    EditedFiles files;
    ReplaceFirst(files["c172p_CLwbh.csv"], "0.1000,0.8300,0.7800\n", "");
    EXPECT_THAT(LoadError(files), HasSubstr("c172p_CLwbh.csv:17: expected 17 rows, found 16"));
  }
  {
    EditedFiles files;
    ReplaceFirst(files["c172p_kCLge.csv"], "0.2000,1.0730", "0.1200,1.0730");
    EXPECT_THAT(LoadError(files),
                HasSubstr("c172p_kCLge.csv:5: breakpoints must increase strictly"));
  }
  {
    EditedFiles files;
    ReplaceFirst(files["c172p_CDwbh.csv"], "alpha_rad|flap_deg", "alpha_deg|flap_deg");
    EXPECT_THAT(
        LoadError(files),
        HasSubstr("c172p_CDwbh.csv:1: expected the header to start with 'alpha_rad|flap_deg'"));
  }
  {
    EditedFiles files;
    ReplaceFirst(files["naca640_2blade_C_THRUST.csv"], "0.5,0.0495,", "0.5,0.0495,1,");
    EXPECT_THAT(LoadError(files),
                HasSubstr("naca640_2blade_C_THRUST.csv:7: expected 5 fields, found 6"));
  }
  {
    EditedFiles files;
    ReplaceFirst(files["structure_points.csv"], "belly,", "keel,");
    EXPECT_THAT(LoadError(files), HasSubstr("unknown structure point 'keel'"));
  }
}

TEST(C172Data, ImplausibleValuesAreRejected) {
  EditedFiles files;
  ReplaceFirst(files["coefficients.csv"], "gear_rolling_friction,0.02,",
               "gear_rolling_friction,0.9,");
  EXPECT_THAT(LoadError(files), HasSubstr("gear friction must satisfy"));
  const auto d = LoadEmbeddedC172Data();
  ASSERT_TRUE(d.has_value());
  C172Options heavy;
  heavy.mass_kg = 2000.0;
  EXPECT_FALSE(MakeC172Model(*d, heavy).has_value());
}

}  // namespace
}  // namespace sortie::aircraft

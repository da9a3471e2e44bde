#include "pipelines/compress/grading.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pipelines {
namespace {

Grading study(double n) { return {n, 0.040, {0.010, 0.020, 0.030, 0.040}}; }

// The source study's Table 1 (class mass percentages for 0-10, 10-20, 20-30, 30-40 mm).
TEST(Grading, ReproducesTable1To0p01Percent) {
  const struct {
    double n;
    double pct[4];
  } table[] = {{0.3, {65.98, 15.25, 10.50, 8.27}},
               {0.4, {57.43, 18.36, 13.34, 10.87}},
               {0.7, {37.89, 23.67, 20.20, 18.24}}};
  for (const auto& row : table) {
    const std::vector<GradingClass> c = grading_classes(study(row.n));
    ASSERT_EQ(c.size(), 4u);
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(c[k].table_percent, row.pct[k], 1e-9) << "n = " << row.n << " class " << k;
      EXPECT_NEAR(c[k].mass_percent, row.pct[k], 0.01) << "n = " << row.n << " class " << k;
    }
  }
}

TEST(Grading, PassingFollowsTalbolAndSumsTo100) {
  const Grading g = study(0.4);
  EXPECT_NEAR(passing_percent(g, 0.010), 100.0 * std::pow(0.25, 0.4), 1e-12);
  EXPECT_DOUBLE_EQ(passing_percent(g, 0.040), 100.0);
  double sum = 0;
  for (const GradingClass& c : grading_classes(g)) sum += c.mass_percent;
  EXPECT_NEAR(sum, 100.0, 1e-12);
}

TEST(Grading, RefusesBadExponentSievesAndD) {
  EXPECT_THROW(validate(study(0.0)), std::invalid_argument);
  EXPECT_THROW(validate(study(1.2)), std::invalid_argument);
  EXPECT_NO_THROW(validate(study(1.0)));
  Grading g = study(0.4);
  g.sieves = {0.020, 0.010, 0.030, 0.040};
  try {
    validate(g);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("out of order"), std::string::npos) << e.what();
  }
  g.sieves = {-0.010, 0.020, 0.030, 0.040};
  EXPECT_THROW(validate(g), std::invalid_argument);
  g = study(0.4);
  g.d_max = 0.050;
  EXPECT_THROW(validate(g), std::invalid_argument);
}

TEST(Grading, JsonAndTableCarryTheTable1Numbers) {
  const std::string t = grading_table_text(study(0.4));
  EXPECT_NE(t.find("18.36"), std::string::npos) << t;
  EXPECT_NE(grading_json(study(0.3)).find("\"table_percent\": 10.5"), std::string::npos);
}

}  // namespace
}  // namespace pipelines

#include "core/units.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace core {
namespace {

std::string message(Unit u, const char* text) {
  try {
    parse_quantity(text, u, "drum.diameter");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Units, QuantitiesToSi) {
  EXPECT_DOUBLE_EQ(parse_quantity("4 mm", Unit::kLength, "k"), 4e-3);
  EXPECT_DOUBLE_EQ(parse_quantity("12.5cm", Unit::kLength, "k"), 0.125);
  EXPECT_DOUBLE_EQ(parse_quantity("2 in", Unit::kLength, "k"), 0.0508);
  EXPECT_DOUBLE_EQ(parse_quantity("15 GPa", Unit::kPressure, "k"), 15e9);
  EXPECT_DOUBLE_EQ(parse_quantity("2.65 g/cm^3", Unit::kDensity, "k"), 2650);
  EXPECT_DOUBLE_EQ(parse_quantity("60 rpm", Unit::kAngularVelocity, "k"), 2 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(parse_quantity("6 mm/min", Unit::kVelocity, "k"), 1e-4);
  EXPECT_DOUBLE_EQ(parse_quantity("50 %", Unit::kNone, "k"), 0.5);
  EXPECT_DOUBLE_EQ(parse_quantity("0.3", Unit::kNone, "k"), 0.3);
  EXPECT_DOUBLE_EQ(parse_quantity("24.25", Unit::kLength, "k", "mm"), 24.25e-3);  // default unit
}

TEST(Units, ErrorsNameTheKeyTheValueAndTheKind) {
  const std::string wrong_kind = message(Unit::kLength, "30 kg");
  EXPECT_NE(wrong_kind.find("drum.diameter = \"30 kg\""), std::string::npos) << wrong_kind;
  EXPECT_NE(wrong_kind.find("'kg' is the unit of a mass"), std::string::npos) << wrong_kind;
  EXPECT_NE(wrong_kind.find("expected a length (m, mm, cm"), std::string::npos) << wrong_kind;
  const std::string unknown = message(Unit::kLength, "3 furlong");
  EXPECT_NE(unknown.find("unknown unit 'furlong'"), std::string::npos) << unknown;
  const std::string no_number = message(Unit::kTime, "soon");
  EXPECT_NE(no_number.find("not a number with a unit; expected a time such as \"4 s\""),
            std::string::npos)
      << no_number;
  const std::string bare = message(Unit::kLength, "3");  // a length needs its unit
  EXPECT_NE(bare.find("unknown unit ''"), std::string::npos) << bare;
}

TEST(Units, FactorsAndLengthUnitsOfFiles) {
  EXPECT_EQ(unit_factor(Unit::kMass, "g"), 1e-3);
  EXPECT_THROW(unit_factor(Unit::kMass, "mm"), std::invalid_argument);
  EXPECT_EQ(length_unit_to_m("mm"), 1e-3);
  EXPECT_EQ(length_unit_to_m("µm"), 1e-6);
  EXPECT_EQ(length_unit_to_m("ft"), 0.3048);
  EXPECT_EQ(length_unit_to_m("unitless"), 1.0);
  try {
    length_unit_to_m("furlong");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'furlong'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("unitless"), std::string::npos);
  }
  EXPECT_EQ(accepted_units(Unit::kNone), "%");
  EXPECT_EQ(unit_kind_name(Unit::kPressure), "a pressure or modulus");
}

}  // namespace
}  // namespace core

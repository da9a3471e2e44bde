#include "core/file_names.hpp"

#include <gtest/gtest.h>

namespace core {
namespace {

TEST(FileNames, LabelsBecomeStemsKeepingDotsAndDashes) {
  EXPECT_EQ(file_stem("10-20 mm_cone"), "10-20_mm_cone");
  EXPECT_EQ(file_stem("12.5-20 mm_sheet"), "12.5-20_mm_sheet");  // '.' kept
  EXPECT_EQ(file_stem("a/b\\c:d é"), "a_b_c_d___");              // é is two bytes
  EXPECT_EQ(file_stem("1.1 MPa"), "1.1_MPa");
  EXPECT_EQ(file_stem(""), "_");
  EXPECT_EQ(file_stem(".."), "_..");
}

}  // namespace
}  // namespace core

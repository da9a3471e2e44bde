#pragma once
/// \file The one rule that turns a label (a template name, a size class "12.5-20 mm" joined
/// with a shape class, a state "1.1 MPa") into a file-name stem, so that a file written by
/// one stage is found by the next under the same name.

#include <string>
#include <string_view>

namespace core {

/// Keeps ASCII letters, digits, '-', '_' and '.'; every other byte becomes '_'
/// ("12.5-20 mm_cone" -> "12.5-20_mm_cone"). A result of "", "." or ".." (not usable as a
/// file name) gets a leading '_'.
std::string file_stem(std::string_view label);

}  // namespace core

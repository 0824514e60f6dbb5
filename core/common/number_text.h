#pragma once
/// @file
/// Numbers as people read them in messages: the shortest decimal that reads back as the same
/// double, so that an error names the value that was given ("0.1", not "0.10000000000000001").

#include <string>

namespace graspga {

/// The shortest "%g" text that strtod() reads back as `value` exactly; integral values below
/// 1e15 without exponent ("10", not "1e+01").
std::string shortest_text(double value);

}  // namespace graspga

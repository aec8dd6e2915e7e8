#pragma once
/// @file version.hpp
/// @brief The library's version, from the project() version in CMakeLists.txt.

#include <string>

namespace mesotherm {

/// "MAJOR.MINOR.PATCH" of the mesotherm library that was linked.
std::string version();

}  // namespace mesotherm

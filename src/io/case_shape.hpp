#pragma once
/// @file case_shape.hpp
/// @brief Private to the case-file reader: the shape tables of `[[body]]` and `[[wall]]`
/// (`{kind = "disc", center = [...], radius = ...}`, nested with `of` for union and difference).

#include <string>

#include "io/case_section_reader.hpp"
#include "mesotherm/shape.hpp"

namespace mesotherm {

/// A point or direction given as exactly D = @p dim numbers at @p key, or @p fallback when absent.
Vec3 read_point(SectionReader& table, const std::string& key, int dim, const Vec3& fallback);
/// The shape @p table describes, of dimension @p dim; fails at the offending key.
Shape read_shape(SectionReader& table, int dim);
/// The table read_shape reads back as @p shape.
TomlValue shape_value(const Shape& shape);
/// The rule column of a `shape` key: the kinds and the keys of each.
std::string shape_table_rule();

}  // namespace mesotherm

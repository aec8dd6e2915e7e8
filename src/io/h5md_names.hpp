#pragma once
/// @file h5md_names.hpp
/// @brief Private to the H5MD writer and reader: the H5MD 1.1 spellings of the box's boundary
///        kinds ("periodic" | "none"), which differ from the case file's (boundary_names).

#include "mesotherm/box.hpp"
#include "mesotherm/enum_names.hpp"

namespace mesotherm {

/// The values of /particles/<group>/box's `boundary` attribute (H5MD 1.1).
inline constexpr EnumName<Boundary> h5md_boundary_names[] = {{Boundary::Periodic, "periodic"},
                                                             {Boundary::Free, "none"}};

}  // namespace mesotherm

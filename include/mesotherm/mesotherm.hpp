#pragma once
/// @file mesotherm.hpp
/// @brief Umbrella header: everything a host program needs to set up, run and inspect a simulation.
///
/// Finer-grained headers (physics terms, neighbour lists, state layout) can be included on
/// their own; see docs/library.md.

#include "mesotherm/body.hpp"
#include "mesotherm/compare.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/integrator.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/checkpoint.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/jacobian_check.hpp"
#include "mesotherm/lattice.hpp"
#include "mesotherm/model.hpp"
#include "mesotherm/probe.hpp"
#include "mesotherm/run.hpp"
#include "mesotherm/shape.hpp"
#include "mesotherm/simulation.hpp"
#include "mesotherm/system.hpp"
#include "mesotherm/version.hpp"

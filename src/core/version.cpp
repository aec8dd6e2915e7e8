#include "mesotherm/version.hpp"

namespace mesotherm {

std::string version() { return MESOTHERM_VERSION; }

}  // namespace mesotherm

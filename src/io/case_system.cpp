#include <string>
#include <vector>

#include "io/case_sections.hpp"

namespace mesotherm {
namespace {

Boundary parse_boundary(const std::string& name) {
    if (name == "periodic") return Boundary::Periodic;
    if (name == "free") return Boundary::Free;
    throw Error("unknown boundary '" + name + "' (expected \"periodic\" or \"free\")");
}

std::string axes_word(int dim) { return dim == 2 ? "2 entries (x, y)" : "3 entries (x, y, z)"; }

}  // namespace

void read_system_section(SectionReader& section, Case& result) {
    SystemSpec& system = result.system;
    // dimension and lattice each default from the other; neither given means the 2D hex case.
    const bool dimension_given = section.has("dimension");
    const bool lattice_given = section.has("lattice");
    const int dimension = section.integer("dimension", 2, Range::between(2, 3));
    const LatticeKind lattice = section.choice("lattice", to_string(reference_lattice(dimension)),
                                               parse_lattice_kind);
    system.dimension = lattice_given && !dimension_given ? lattice_dimension(lattice) : dimension;
    const int dim = system.dimension;

    const std::vector<int> cells = section.integers("cells", std::vector<int>(dim, dim == 2 ? 10 : 5),
                                                    Range::at_least(1));
    const double spacing = section.real("spacing", result.potential.r0, Range::positive());
    const std::vector<std::string> boundary =
        section.texts("boundary", std::vector<std::string>(dim, "periodic"));
    system.mass = section.real("mass", 1.0, Range::positive());
    system.temperature = section.real("temperature", 0.0, Range::non_negative());
    section.finish();

    // Relations between keys, checked once every key is known to be spelled right.
    if (lattice_dimension(lattice) != dim)
        section.fail("lattice", "lattice '" + to_string(lattice) + "' is " +
                                    std::to_string(lattice_dimension(lattice)) +
                                    "-dimensional but system.dimension = " + std::to_string(dim));
    if (static_cast<int>(cells.size()) != dim)
        section.fail("cells", "needs " + axes_word(dim) + " in " + std::to_string(dim) + "D, got " +
                                  std::to_string(cells.size()));
    if (static_cast<int>(boundary.size()) != dim)
        section.fail("boundary", "needs " + axes_word(dim) + " in " + std::to_string(dim) + "D, got " +
                                     std::to_string(boundary.size()));

    system.lattice.kind = lattice;
    system.lattice.spacing = spacing;
    system.lattice.cells = {1, 1, 1};
    system.lattice.boundary = {Boundary::Periodic, Boundary::Periodic, Boundary::Periodic};
    for (int axis = 0; axis < dim; ++axis) {
        system.lattice.cells[axis] = cells[axis];
        try {
            system.lattice.boundary[axis] = parse_boundary(boundary[axis]);
        } catch (const Error& error) {
            section.fail("boundary", error.what());
        }
    }
}

}  // namespace mesotherm

// Bodies (include/mesotherm/shape.hpp, body.hpp, case files' [[body]]): shapes hold the points
// they should, a body's lattice fills its shape at the lattice's density and keeps its
// neighbour distance when turned, the clearance rule drops exactly the overlapping sites, and
// a case with bodies reads, builds and resolves back to itself.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mesotherm/body.hpp"
#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/case_schema.hpp"
#include "mesotherm/shape.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

Vec3 p2(double x, double y) { return Vec3(x, y, 0.0); }

Box free_box(int dim, const Vec3& lo, const Vec3& hi) {
    Box box;
    box.dim = dim;
    box.lo = lo;
    box.hi = hi;
    return box;
}

// Smallest distance between two particles of @p x (brute force).
double nearest_distance(const Matrix& x) {
    double best = INFINITY;
    for (int i = 0; i < x.cols(); ++i)
        for (int j = i + 1; j < x.cols(); ++j) best = std::min(best, (x.col(i) - x.col(j)).norm());
    return best;
}

TEST(Shapes, EachKindHoldsThePointsInsideAndNotThoseOutside) {
    const Shape box = Shape::box(2, p2(0, 0), p2(4, 2));
    EXPECT_TRUE(box.contains(p2(1, 1)));
    EXPECT_TRUE(box.contains(p2(4, 2)));  // the boundary is inside
    EXPECT_FALSE(box.contains(p2(4.01, 1)));
    EXPECT_FALSE(box.contains(p2(1, -0.01)));

    const Shape disc = Shape::ball(2, p2(1, 1), 2.0);
    EXPECT_TRUE(disc.contains(p2(2.4, 2.4)));   // distance 1.98
    EXPECT_FALSE(disc.contains(p2(2.5, 2.5)));  // distance 2.12

    const Shape sphere = Shape::ball(3, Vec3(0, 0, 0), 1.0);
    EXPECT_TRUE(sphere.contains(Vec3(0.5, 0.5, 0.7)));   // 0.995
    EXPECT_FALSE(sphere.contains(Vec3(0.5, 0.5, 0.71))); // 1.002

    // A cylinder along (1, 1, 0) through the origin, radius 1, length 4.
    const Shape cylinder = Shape::cylinder(Vec3::Zero(), Vec3(1, 1, 0), 1.0, 4.0);
    EXPECT_TRUE(cylinder.contains(Vec3(1.4, 1.4, 0.9)));    // along 1.98, off-axis 0.9
    EXPECT_FALSE(cylinder.contains(Vec3(1.5, 1.5, 0.0)));   // along 2.12 > 2
    EXPECT_FALSE(cylinder.contains(Vec3(0.8, -0.8, 0.0)));  // off-axis 1.13
    const Shape endless = Shape::cylinder(Vec3::Zero(), Vec3(1, 1, 0), 1.0);
    EXPECT_TRUE(endless.contains(Vec3(100, 100, 0.5)));

    // Behind the plane x + y = 2 (outward normal (1, 1), not unit).
    const Shape half = Shape::half_space(2, p2(1, 1), p2(1, 1));
    EXPECT_TRUE(half.contains(p2(-50, 1.99)));
    EXPECT_FALSE(half.contains(p2(1.01, 1.0)));

    // A concave L: the notch at (1.5, 1.5) is outside.
    const Shape ell = Shape::polygon({p2(0, 0), p2(2, 0), p2(2, 1), p2(1, 1), p2(1, 2), p2(0, 2)});
    EXPECT_TRUE(ell.contains(p2(0.5, 1.5)));
    EXPECT_TRUE(ell.contains(p2(1.5, 0.5)));
    EXPECT_TRUE(ell.contains(p2(1.5, 1.0)));  // on an edge
    EXPECT_FALSE(ell.contains(p2(1.5, 1.5)));
    EXPECT_FALSE(ell.contains(p2(-0.1, 1.0)));
}

TEST(Shapes, UnionAndDifferenceCombineTheirParts) {
    const Shape a = Shape::box(2, p2(0, 0), p2(2, 2));
    const Shape b = Shape::ball(2, p2(3, 1), 1.0);
    const Shape joined = Shape::union_of({a, b});
    EXPECT_TRUE(joined.contains(p2(1, 1)));
    EXPECT_TRUE(joined.contains(p2(3.5, 1)));
    EXPECT_FALSE(joined.contains(p2(2.5, 1.9)));
    // A die: a wall minus a slot through it.
    const Shape die = Shape::difference_of({Shape::box(2, p2(0, 0), p2(2, 6)), Shape::box(2, p2(-1, 2), p2(3, 4))});
    EXPECT_TRUE(die.contains(p2(1, 1)));
    EXPECT_TRUE(die.contains(p2(1, 5)));
    EXPECT_FALSE(die.contains(p2(1, 3)));
    EXPECT_FALSE(die.contains(p2(2.5, 1)));
    const Bounds bounds = joined.bounds();
    EXPECT_EQ(bounds.lo.head<2>(), Eigen::Vector2d(0, 0));
    EXPECT_EQ(bounds.hi.head<2>(), Eigen::Vector2d(4, 2));
}

TEST(Shapes, BadParametersThrow) {
    EXPECT_THROW(Shape::ball(2, p2(0, 0), -1.0), Error);
    EXPECT_THROW(Shape::polygon({p2(0, 0), p2(1, 0)}), Error);
    EXPECT_THROW(Shape::polygon({p2(0, 0), p2(1, 0), p2(2, 0)}), Error);  // no area
    EXPECT_THROW(Shape::half_space(2, p2(0, 0), p2(0, 0)), Error);
    EXPECT_THROW(Shape::box(2, p2(1, 0), p2(0, 1)), Error);
    EXPECT_THROW(Shape::difference_of({Shape::box(2, p2(0, 0), p2(1, 1))}), Error);
}

// A disc of radius R filled with a hex lattice of spacing a holds about pi R^2 / (sqrt(3)/2 a^2)
// sites; the error is a boundary effect of order the perimeter over a: here within 1%
// (measured 0.07-0.5%), and for an fcc cylinder within 4% (measured -2.9%, its flat ends cut planes).
TEST(Bodies, DiscHoldsItsAreaOverTheCellArea) {
    const Box box = free_box(2, p2(-20, -20), p2(20, 20));
    for (const double orientation : {0.0, 13.0, 45.0}) {
        BodySpec disc;
        disc.name = "disc";
        disc.shape = Shape::ball(2, p2(0.3, -0.2), 12.0);
        disc.spacing = 1.0;
        disc.orientation = orientation;
        const double expected = M_PI * 144.0 / (std::sqrt(3.0) / 2.0);  // 522.4
        const double count = double(body_sites(disc, box).cols());
        EXPECT_NEAR(count / expected, 1.0, 0.01) << "orientation " << orientation << ": " << count << " sites";
    }
    // 3D: fcc in a cylinder, density sqrt(2) / a^3.
    BodySpec rod;
    rod.name = "rod";
    rod.lattice = LatticeKind::Fcc;
    // 13 (001) planes, 1/sqrt(2) apart, with the ends half-way between planes: only the
    // curved side's boundary error remains.
    const double length = 13.0 / std::sqrt(2.0);
    rod.shape = Shape::cylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 5.0, length);
    const double expected = M_PI * 25.0 * length * std::sqrt(2.0);  // 1021.0
    const double count = double(body_sites(rod, free_box(3, Vec3::Constant(-10), Vec3::Constant(10))).cols());
    EXPECT_NEAR(count / expected, 1.0, 0.04) << count << " sites";
}

// Turning the lattice keeps it a perfect crystal: the nearest distance stays the spacing, and
// an inner site keeps its 6 (hex) or 12 (fcc) neighbours at that distance.
TEST(Bodies, RotationKeepsTheNearestNeighbourDistance) {
    BodySpec hex;
    hex.name = "hex";
    hex.shape = Shape::ball(2, p2(0, 0), 5.0);
    hex.spacing = 1.3;
    hex.orientation = 37.0;
    hex.offset = p2(0.11, 0.07);
    const Matrix x = body_sites(hex, free_box(2, p2(-9, -9), p2(9, 9)));
    EXPECT_NEAR(nearest_distance(x), 1.3, 1e-12);
    BodySpec fcc;
    fcc.name = "fcc";
    fcc.lattice = LatticeKind::Fcc;
    fcc.shape = Shape::ball(3, Vec3::Zero(), 2.5);
    fcc.orientation = 25.0;
    fcc.orientation_axis = Vec3(1, 2, 0.5);
    const Matrix y = body_sites(fcc, free_box(3, Vec3::Constant(-5), Vec3::Constant(5)));
    EXPECT_NEAR(nearest_distance(y), 1.0, 1e-12);
    for (const auto& [sites, spacing, neighbours] : {std::tuple<const Matrix&, double, int>{x, 1.3, 6},
                                                      std::tuple<const Matrix&, double, int>{y, 1.0, 12}}) {
        int closest = 0;  // the site nearest the centre
        for (int i = 1; i < sites.cols(); ++i)
            if (sites.col(i).norm() < sites.col(closest).norm()) closest = i;
        int count = 0;
        for (int j = 0; j < sites.cols(); ++j)
            if (j != closest && std::abs((sites.col(j) - sites.col(closest)).norm() - spacing) < 1e-9) ++count;
        EXPECT_EQ(count, neighbours);
    }
    // The turned square lattice of a box is no longer axis-aligned: 30 degrees moves site (1, 0).
    BodySpec square;
    square.name = "square";
    square.lattice = LatticeKind::Square;
    square.shape = Shape::box(2, p2(-0.5, -0.5), p2(1.5, 1.5));
    square.orientation = 30.0;
    const Matrix z = body_sites(square, free_box(2, p2(-3, -3), p2(3, 3)));
    bool found = false;
    for (int i = 0; i < z.cols(); ++i)
        found = found || (z.col(i) - Eigen::Vector2d(std::cos(M_PI / 6), std::sin(M_PI / 6))).norm() < 1e-12;
    EXPECT_TRUE(found);
}

// A square body of 5 x 5 sites at integer points, then a second one shifted by 0.3 along x
// over twice the width: its 5 columns at x = 0.3 .. 4.3 lie 0.3 from the first body's
// columns and are dropped; the 5 at x = 5.3 .. 9.3 are 1.3 away and kept.
TEST(Bodies, ClearanceDropsExactlyTheSitesTooCloseToEarlierOnes) {
    System system(free_box(2, p2(0, 0), p2(10, 5)));
    BodySpec first;
    first.name = "first";
    first.lattice = LatticeKind::Square;
    first.shape = Shape::box(2, p2(0, 0), p2(4.5, 4.5));
    first.clearance = 0.8;
    const BodyPlacement a = place_body(system, first);
    EXPECT_EQ(a.sites, 25);
    EXPECT_EQ(a.dropped, 0);
    BodySpec second = first;
    second.name = "second";
    second.shape = Shape::box(2, p2(0, 0), p2(9.5, 4.5));
    second.offset = p2(0.3, 0.0);
    second.temperature = 0.7;
    second.mass = 3.0;
    second.velocity = p2(0.1, -0.2);
    const BodyPlacement b = place_body(system, second);
    EXPECT_EQ(b.sites, 50);
    EXPECT_EQ(b.dropped, 25);
    ASSERT_EQ(b.members.size(), 25u);
    EXPECT_EQ(system.size(), 50);
    for (const int i : b.members) {
        EXPECT_GT(system.positions()(0, i), 5.0);
        EXPECT_EQ(system.temperatures()[i], 0.7);
        EXPECT_EQ(system.masses()[i], 3.0);
        EXPECT_EQ(system.velocities()(1, i), -0.2);
    }
    EXPECT_EQ(system.temperatures()[0], 0.0);
    EXPECT_NO_THROW(system.validate(0.5));
}

// On a periodic axis of length 10.5 a spacing-1 square lattice has columns at x = 0 .. 10:
// the one at 10 is 0.5 from x = 0 across the boundary and is dropped, so the 0.5 overlap check holds.
TEST(Bodies, ClearanceAppliesAcrossAPeriodicBoundary) {
    Box box = free_box(2, p2(0, 0), p2(10.5, 4.5));
    box.boundary[0] = Boundary::Periodic;
    System system(box);
    BodySpec slab;
    slab.name = "slab";
    slab.lattice = LatticeKind::Square;
    slab.shape = Shape::half_space(2, p2(0, 4.5), p2(0, 1));
    const BodyPlacement placed = place_body(system, slab);
    EXPECT_EQ(placed.sites, 11 * 5);
    EXPECT_EQ(placed.dropped, 5);
    EXPECT_NO_THROW(system.validate(0.9));
}

const char* die_case = R"(
[system]
box = {lo = [0.0, 0.0], hi = [20.0, 12.0]}
boundary = ["free", "periodic"]
temperature = 0.1

[[body]]
name = "die"
shape = {kind = "difference", of = [{kind = "box", lo = [12.0, 0.0], hi = [15.0, 12.0]},
                                    {kind = "box", lo = [11.0, 4.0], hi = [16.0, 8.0]}]}

[[body]]
name = "billet"
lattice = "square"
spacing = 1.05
orientation = 20.0
shape = {kind = "disc", center = [6.0, 6.0], radius = 4.5}
temperature = 0.4
mass = 2.0
velocity = [0.2, 0.0]
thermal_velocity = {temperature = 0.05, seed = 3}

[[group]]
name = "die"
body = "die"
velocity = [0.0, 0.0]

[[group]]
name = "billet_front"
body = "billet"
region = {lo = [8.0]}
)";

// A body's thermal velocities have no momentum of their own: its mean velocity is its
// `velocity`, and what remains has kinetic temperature (1/n) sum m |v - u|^2 / D = T.
TEST(BodyCases, BuildTheBodiesWithTheirOwnStateAndGroups) {
    const Case c = parse_case(die_case, "die.toml");
    std::vector<BodyPlacement> placed;
    const System system = build_system(c, &placed);
    ASSERT_EQ(placed.size(), 2u);
    EXPECT_EQ(system.size(), int(placed[0].members.size() + placed[1].members.size()));
    const std::vector<int>& billet = placed[1].members;
    Eigen::Vector2d momentum = Eigen::Vector2d::Zero();
    double mass = 0.0;
    for (const int i : billet) {
        momentum += system.masses()[i] * system.velocities().col(i);
        mass += system.masses()[i];
        EXPECT_EQ(system.temperatures()[i], 0.4);
    }
    const Eigen::Vector2d mean = momentum / mass;
    EXPECT_NEAR(mean[0], 0.2, 1e-12);
    EXPECT_NEAR(mean[1], 0.0, 1e-12);
    double twice_kinetic = 0.0;
    for (const int i : billet) twice_kinetic += system.masses()[i] * (system.velocities().col(i) - mean).squaredNorm();
    EXPECT_NEAR(twice_kinetic / double(billet.size()) / 2.0, 0.05, 1e-12);
    for (const int i : placed[0].members) {
        EXPECT_EQ(system.velocities().col(i).norm(), 0.0);
        EXPECT_EQ(system.temperatures()[i], 0.1);  // system.temperature is the bodies' default
    }
    EXPECT_EQ(system.group("die").members, placed[0].members);
    std::vector<int> front;
    for (const int i : billet)
        if (system.positions()(0, i) >= 8.0) front.push_back(i);
    ASSERT_FALSE(front.empty());
    EXPECT_EQ(system.group("billet_front").members, front);
}

TEST(BodyCases, ACaseWithoutBodiesBuildsTheLatticeAsBefore) {
    const Case c = parse_case("[system]\ncells = [6, 4]\nmass = 2.0\ntemperature = 0.3\n"
                              "thermal_velocity = {temperature = 0.2, seed = 5}\n",
                              "plain.toml");
    const System built = build_system(c);
    const System lattice = System::from_lattice(c.system.lattice);
    EXPECT_EQ(built.box().lo, lattice.box().lo);
    EXPECT_EQ(built.box().hi, lattice.box().hi);
    EXPECT_EQ(built.positions(), lattice.positions());
    EXPECT_TRUE((built.masses().array() == 2.0).all());
    EXPECT_TRUE((built.temperatures().array() == 0.3).all());
    // Bodies after the lattice block: the block's particles and velocities are untouched.
    const Case with_body = parse_case(
        "[system]\ncells = [6, 4]\nmass = 2.0\ntemperature = 0.3\nboundary = [\"periodic\", \"free\"]\n"
        "thermal_velocity = {temperature = 0.2, seed = 5}\n"
        "[[body]]\nname = \"cap\"\nshape = {kind = \"half_space\", point = [0.0, 5.0], normal = [0.0, -1.0]}\n",
        "capped.toml");
    std::vector<BodyPlacement> placed;
    const System capped = build_system(with_body, &placed);
    const System block = build_system(parse_case(
        "[system]\ncells = [6, 4]\nmass = 2.0\ntemperature = 0.3\nboundary = [\"periodic\", \"free\"]\n"
        "thermal_velocity = {temperature = 0.2, seed = 5}\n",
        "block.toml"));
    ASSERT_GT(placed[0].sites, 0);
    EXPECT_GT(placed[0].dropped, 0);  // the sites the half-space shares with the block
    EXPECT_EQ(capped.positions().leftCols(block.size()), block.positions());
    EXPECT_EQ(capped.velocities().leftCols(block.size()), block.velocities());
}

// Bodies after an initial_state file: the file's particles come first, unchanged, and the
// body's sites overlapping them are dropped. The file is a 2 x 2-cell hex crystal at rest of
// spacing r0 whose box reaches half a cell past it; the body is the same lattice over the
// whole box, so each of the file's 8 particles sits on one site (dropped), its neighbours at
// r0 > clearance are not, and the sites in the margin are kept.
TEST(BodyCases, BodiesFollowTheInitialStateFile) {
    const std::string name = (fs::path(MESOTHERM_SOURCE_DIR) / "tests" / "data" / "h5md" / "bodies.toml").string();
    const Case from_file = parse_case("[system]\ninitial_state = \"small-run.h5\"\n", name);
    const System file = build_system(from_file);
    const Box box = file.box();
    const Vec3 middle = 0.5 * (box.lo + box.hi);
    const std::string body = "[[body]]\nname = \"cap\"\nshape = {kind = \"disc\", center = [" +
                             std::to_string(middle[0]) + ", " + std::to_string(middle[1]) + "], radius = 3.0}\n";
    ASSERT_EQ(box.dim, 2);
    std::vector<BodyPlacement> placed;
    const System both = build_system(parse_case("[system]\ninitial_state = \"small-run.h5\"\n" + body, name), &placed);
    ASSERT_EQ(placed.size(), 1u);
    EXPECT_EQ(placed[0].dropped, file.size());
    EXPECT_GT(placed[0].members.size(), 0u);
    EXPECT_EQ(both.size(), file.size() + int(placed[0].members.size()));
    EXPECT_EQ(placed[0].sites - placed[0].dropped, int(placed[0].members.size()));
    EXPECT_EQ(both.positions().leftCols(file.size()), file.positions());
    EXPECT_EQ(both.velocities().leftCols(file.size()), file.velocities());
    EXPECT_EQ(both.temperatures().head(file.size()), file.temperatures());
    EXPECT_NO_THROW(both.validate(0.5));
}

// `mesotherm resolve` prints the case as run; read again, it is the same case and builds the
// same particles.
TEST(BodyCases, ResolveRoundTripsACaseWithBodies) {
    const fs::path dir = fs::path(::testing::TempDir()) / "bodies-resolve";
    fs::create_directories(dir);
    const fs::path path = dir / "die.toml";
    std::ofstream(path) << die_case;
    const std::string command = std::string(MESOTHERM_CLI_PATH) + " resolve " + path.string();
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string resolved;
    char buffer[4096];
    for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) resolved.append(buffer, n);
    ASSERT_EQ(pclose(pipe), 0) << resolved;
    EXPECT_NE(resolved.find("[[body]]\nname = \"die\"\nshape = {kind = \"difference\""), std::string::npos) << resolved;
    const Case original = load_case(path.string());
    EXPECT_EQ(resolved, original.run_text);
    const Case again = parse_case(resolved, path.string());
    EXPECT_EQ(again.run_text, resolved);
    const System a = build_system(original), b = build_system(again);
    EXPECT_EQ(a.positions(), b.positions());
    EXPECT_EQ(a.velocities(), b.velocities());
    EXPECT_EQ(a.group("billet_front").members, b.group("billet_front").members);
}

// Every shape kind read from a case file: a 2D bar with a polygon notch carved out, and a 3D
// cylinder minus a sphere joined with a half-space slab. The particles are exactly the
// lattice sites the shapes hold, and the resolved text reads back to the same particles.
TEST(BodyCases, EveryShapeKindReadsFromACaseFile) {
    const std::string notched = R"(
[system]
box = {lo = [0.0, 0.0], hi = [20.0, 6.0]}
boundary = ["free", "free"]
[[body]]
name = "bar"
shape = {kind = "difference", of = [{kind = "box", lo = [1.0, 1.0], hi = [19.0, 5.0]},
                                    {kind = "polygon", vertices = [[9.0, 5.5], [11.0, 5.5], [10.0, 3.0]]}]}
)";
    const std::string rod = R"(
[system]
box = {lo = [-6.0, -6.0, -6.0], hi = [6.0, 6.0, 6.0]}
boundary = ["free", "free", "free"]
[[body]]
name = "rod"
lattice = "sc"
orientation = 10.0
orientation_axis = [0.0, 1.0, 0.0]
shape = {kind = "union", of = [{kind = "difference", of = [
            {kind = "cylinder", center = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 3.0, length = 8.0},
            {kind = "sphere", center = [0.0, 0.0, 4.0], radius = 2.0}]},
         {kind = "half_space", point = [0.0, 0.0, -5.0], normal = [0.0, 0.0, 1.0]}]}
)";
    for (const std::string& text : {notched, rod}) {
        SCOPED_TRACE(text);
        const Case c = parse_case(text, "shapes.toml");
        ASSERT_EQ(c.bodies.size(), 1u);
        const BodySpec& body = c.bodies[0].body;
        const System system = build_system(c);
        const Matrix sites = body_sites(body, system.box());
        EXPECT_EQ(system.positions(), sites);
        for (int i = 0; i < system.size(); ++i) {
            Vec3 x = Vec3::Zero();
            x.head(system.dim()) = system.positions().col(i);
            EXPECT_TRUE(body.shape.contains(x));
        }
        const Case again = parse_case(c.run_text, "shapes.toml");
        EXPECT_EQ(again.run_text, c.run_text);
        EXPECT_EQ(build_system(again).positions(), system.positions());
    }
    // The notch: no particle of the bar inside the triangle, and the bar's sites outside it all there.
    const System bar = build_system(parse_case(notched, "bar.toml"));
    const Shape notch = Shape::polygon({p2(9.0, 5.5), p2(11.0, 5.5), p2(10.0, 3.0)});
    BodySpec plain;
    plain.shape = Shape::box(2, p2(1, 1), p2(19, 5));
    const Matrix all = body_sites(plain, bar.box());
    int outside = 0, inside = 0;
    for (int i = 0; i < all.cols(); ++i) (notch.contains(p2(all(0, i), all(1, i))) ? inside : outside)++;
    EXPECT_GT(inside, 0);
    EXPECT_EQ(bar.size(), outside);
}

// The example of docs/bodies.md and examples/die-geometry.toml read and keep every site:
// the die and the billet do not touch.
TEST(BodyCases, TheDieExampleReadsAndKeepsEverySite) {
    const Case c = load_case((fs::path(MESOTHERM_SOURCE_DIR) / "examples" / "die-geometry.toml").string());
    std::vector<BodyPlacement> placed;
    const System system = build_system(c, &placed);
    ASSERT_EQ(placed.size(), 2u);
    for (const BodyPlacement& body : placed) EXPECT_EQ(body.dropped, 0);
    EXPECT_GE(system.size(), 200);
    EXPECT_LE(system.size(), 2000);
}

}  // namespace
}  // namespace mesotherm

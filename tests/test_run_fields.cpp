// Opt-in per-particle fields ([run] fields): every frame stores the chosen Model::particle_fields
// under /particles/all/<name>, the XDMF sidecar shows them, and unknown names are refused.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mesotherm/error.hpp"
#include "mesotherm/io/case_file.hpp"
#include "mesotherm/io/h5md_reader.hpp"
#include "mesotherm/io/h5md_writer.hpp"
#include "mesotherm/io/xdmf.hpp"
#include "mesotherm/run.hpp"
#include "support/test_files.hpp"

namespace mesotherm {
namespace {

namespace fs = std::filesystem;

const std::string all_fields = R"(run.fields=["strain_rate", "phase", "heating_power", "potential_energy", "density"])";

Case slab_case(const fs::path& output, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> overrides = {"run.t_end=0.2", "run.output_interval=0.1",
                                          "run.output=\"" + output.string() + "\"",
                                          "system.thermal_velocity={temperature = 0.05, seed = 3}"};
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    return load_case(std::string(MESOTHERM_SOURCE_DIR) + "/examples/melting-slab.toml", overrides);
}

TEST(RunFields, EveryFrameHoldsTheModelsParticleFields) {
    const fs::path dir = testing::process_scratch("mesotherm_run_fields_");
    const fs::path output = dir / "fields.h5";
    const Case c = slab_case(output, {all_fields});
    Simulation simulation(build_system(c), c.model, c.integrator);
    // The first frame is the initial state: compute its fields on a separate model.
    Simulation start(build_system(c), c.model, c.integrator);
    const ParticleFields first = start.model().particle_fields(start.state());
    run_simulation(simulation, c.run, c.run_text);
    const ParticleFields last = simulation.model().particle_fields(simulation.state());

    const H5mdReader reader(output.string());
    ASSERT_EQ(reader.frame_count(), 3);
    EXPECT_EQ(reader.particle_scalar_names(), (std::vector<std::string>{"density", "heating_power", "phase",
                                                                        "potential_energy", "strain_rate"}));
    for (const ParticleFieldInfo& info : particle_field_catalog()) {
        EXPECT_EQ(reader.read_particle_scalar(info.name, 0), first.*info.member) << info.name;
        EXPECT_EQ(reader.read_particle_scalar(info.name, -1), last.*info.member) << info.name;
    }
    // Fields that are all zero or all equal would hide a mix-up of names.
    EXPECT_GT(last.strain_rate.maxCoeff(), 0.0);
    EXPECT_GT(last.heating_power.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT(last.pair_weight.minCoeff(), 1.0) << "the floor at T = 0.9 is above Tm: its phase is liquid";
    EXPECT_GT(last.pair_weight.maxCoeff(), 0.5);
    EXPECT_LT(last.potential_energy.maxCoeff(), 0.0);

    // The sidecar shows each field as a scalar node attribute of every frame, and regenerating
    // it from the file gives the same text.
    const std::string sidecar = testing::slurp(xdmf_path_for(output.string()));
    for (const ParticleFieldInfo& info : particle_field_catalog()) {
        const std::string attribute = std::string("<Attribute Name=\"") + info.name + "\" AttributeType=\"Scalar\"";
        std::size_t count = 0;
        for (std::size_t at = sidecar.find(attribute); at != std::string::npos; at = sidecar.find(attribute, at + 1))
            ++count;
        EXPECT_EQ(count, 3u) << info.name;
    }
    write_xdmf_for(output.string());
    EXPECT_EQ(testing::slurp(xdmf_path_for(output.string())), sidecar);
}

TEST(RunFields, NoFieldsByDefault) {
    const fs::path output = testing::process_scratch("mesotherm_run_fields_") / "plain.h5";
    const Case c = slab_case(output, {"run.t_end=0.1"});
    Simulation simulation(build_system(c), c.model, c.integrator);
    run_simulation(simulation, c.run, c.run_text);
    EXPECT_TRUE(H5mdReader(output.string()).particle_scalar_names().empty());
}

TEST(RunFields, UnknownOrRepeatedNamesAreRefusedNamingTheKey) {
    const fs::path output = testing::process_scratch("mesotherm_run_fields_") / "never.h5";
    for (const std::string& bad : {std::string(R"(run.fields=["phase", "melt_fraction"])"),
                                   std::string(R"(run.fields=["phase", "phase"])"), std::string("run.fields=[1]")}) {
        try {
            slab_case(output, {bad});
            ADD_FAILURE() << bad << " was accepted";
        } catch (const Error& error) {
            EXPECT_NE(std::string(error.what()).find("run.fields"), std::string::npos) << error.what();
        }
    }
    try {
        slab_case(output, {R"(run.fields=["melt_fraction"])"});
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("unknown field 'melt_fraction' (known: phase,"), std::string::npos)
            << error.what();
    }
    EXPECT_FALSE(fs::exists(output));
}

TEST(RunFields, WriterKeepsTheFirstFramesFields) {
    const fs::path path = testing::process_scratch("mesotherm_run_fields_") / "writer.h5";
    Box box;
    box.dim = 2;
    box.hi = Vec3(4.0, 4.0, 1.0);
    const Matrix x = Matrix::Constant(2, 3, 1.0), v = Matrix::Zero(2, 3);
    const Vector T = Vector::Constant(3, 0.5);
    H5mdWriter writer(path.string(), box, Vector::Ones(3), {"test", false, ""});
    const std::vector<ParticleScalarField> phase = {{"phase", "", Vector::Constant(3, 0.25)}};
    writer.append_frame(0, 0.0, x, v, T, nullptr, &phase);
    EXPECT_THROW(writer.append_frame(1, 0.1, x, v, T), Error) << "a frame without the field";
    const std::vector<ParticleScalarField> other = {{"density", "", Vector::Ones(3)}};
    EXPECT_THROW(writer.append_frame(1, 0.1, x, v, T, nullptr, &other), Error);
    const std::vector<ParticleScalarField> reserved = {{"velocity", "", Vector::Ones(3)}};
    EXPECT_THROW(writer.append_frame(1, 0.1, x, v, T, nullptr, &reserved), Error);
    const std::vector<ParticleScalarField> short_field = {{"phase", "", Vector::Ones(2)}};
    EXPECT_THROW(writer.append_frame(1, 0.1, x, v, T, nullptr, &short_field), Error);
    writer.append_frame(1, 0.1, x, v, T, nullptr, &phase);
    writer.close();
    const H5mdReader reader(path.string());
    EXPECT_EQ(reader.frame_count(), 2);
    EXPECT_EQ(reader.read_particle_scalar("phase", 1), Vector::Constant(3, 0.25));
    EXPECT_THROW(reader.read_particle_scalar("density", 0), Error);
}

}  // namespace
}  // namespace mesotherm

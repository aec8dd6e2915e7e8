#include "mesotherm/run_options.hpp"

#include <cmath>

#include "mesotherm/error.hpp"
#include "mesotherm/model.hpp"

namespace mesotherm {
namespace {

std::string stem_of(const std::string& path) {
    const std::string suffix = ".h5";
    if (path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) {
        return path.substr(0, path.size() - suffix.size());
    }
    return path;
}

}  // namespace

void RunOptions::validate() const {
    require(std::isfinite(t_end), "run.t_end must be finite");
    require(output_interval > 0.0 && std::isfinite(output_interval), "run.output_interval must be positive");
    require(checkpoint_interval >= 0.0 && std::isfinite(checkpoint_interval),
            "run.checkpoint_interval must be zero or positive");
    require(!output.empty(), "run.output must name a file");
    require(checkpoint_path() != output, "run.checkpoint must differ from run.output");
    require(progress_reports_per_frame >= 1, "progress reports per frame must be at least 1");
    for (std::size_t k = 0; k < fields.size(); ++k) {
        if (find_particle_field(fields[k]) == nullptr) {
            std::string known;
            for (const ParticleFieldInfo& info : particle_field_catalog())
                known += std::string(known.empty() ? "" : ", ") + info.name;
            throw Error("run.fields: unknown field '" + fields[k] + "' (known: " + known + ")");
        }
        for (std::size_t j = 0; j < k; ++j)
            require(fields[j] != fields[k], "run.fields: '" + fields[k] + "' is listed twice");
    }
}

std::string RunOptions::checkpoint_path() const {
    return checkpoint.empty() ? stem_of(output) + ".checkpoint.h5" : checkpoint;
}

}  // namespace mesotherm

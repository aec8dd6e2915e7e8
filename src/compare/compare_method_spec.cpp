// Method specs `method[:solver][:dt=X]` of compare_integrators.

#include <cmath>
#include <string>
#include <vector>

#include "mesotherm/compare.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

std::string trimmed(const std::string& text) {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) return "";
    const auto last = text.find_last_not_of(" \t\r\n");
    return text.substr(first, last - first + 1);
}

std::vector<std::string> split_on_colon(const std::string& text) {
    std::vector<std::string> parts;
    std::string::size_type start = 0;
    while (true) {
        const auto colon = text.find(':', start);
        parts.push_back(text.substr(start, colon - start));
        if (colon == std::string::npos) return parts;
        start = colon + 1;
    }
}

Error spec_error(const std::string& spec, const std::string& what) {
    return Error("method spec '" + spec + "': " + what + " (expected method[:solver][:dt=X], e.g. cvode-bdf:klu or verlet:dt=1e-3)");
}

double parse_step(const std::string& spec, const std::string& value) {
    double dt = 0.0;
    std::size_t used = 0;
    try {
        dt = std::stod(value, &used);
    } catch (const std::exception&) {
        throw spec_error(spec, "dt '" + value + "' is not a number");
    }
    if (used != value.size()) throw spec_error(spec, "dt '" + value + "' is not a number");
    if (!(std::isfinite(dt) && dt > 0.0)) throw spec_error(spec, "dt must be a positive finite number, got '" + value + "'");
    return dt;
}

}  // namespace

MethodSpec parse_method_spec(const std::string& text) {
    MethodSpec spec;
    spec.text = trimmed(text);
    if (spec.text.empty()) throw spec_error(text, "empty spec");
    if (spec.text.find(',') != std::string::npos) throw spec_error(spec.text, "a spec contains no commas");

    const std::vector<std::string> parts = split_on_colon(spec.text);
    try {
        spec.method = parse_method(parts[0]);
    } catch (const Error& e) {
        throw spec_error(spec.text, e.what());
    }
    bool have_solver = false, have_dt = false;
    for (std::size_t k = 1; k < parts.size(); ++k) {
        const std::string& part = parts[k];
        if (part.empty()) throw spec_error(spec.text, "empty part after ':'");
        if (part.rfind("dt=", 0) == 0) {
            if (have_dt) throw spec_error(spec.text, "dt given twice");
            spec.dt = parse_step(spec.text, part.substr(3));
            have_dt = true;
            continue;
        }
        if (have_solver) throw spec_error(spec.text, "linear solver given twice ('" + part + "')");
        try {
            spec.linear_solver = parse_linear_solver(part);
        } catch (const Error& e) {
            throw spec_error(spec.text, "'" + part + "' is neither dt=X nor a linear solver: " + e.what());
        }
        have_solver = true;
    }

    // Check the combination now (verlet without dt is left to apply_method_spec: base.dt may give it).
    IntegratorOptions probe;
    probe.method = spec.method;
    probe.linear_solver = spec.linear_solver;
    probe.dt = spec.method == Method::Verlet && spec.dt == 0.0 ? 1.0 : spec.dt;
    try {
        probe.validate();
    } catch (const Error& e) {
        throw spec_error(spec.text, e.what());
    }
    return spec;
}

IntegratorOptions apply_method_spec(const MethodSpec& spec, const IntegratorOptions& base) {
    IntegratorOptions options = base;
    options.method = spec.method;
    options.linear_solver = spec.linear_solver;
    options.dt = spec.dt > 0.0 ? spec.dt : (spec.method == Method::Verlet ? base.dt : 0.0);
    try {
        options.validate();
    } catch (const Error& e) {
        throw spec_error(spec.text, e.what());
    }
    return options;
}

}  // namespace mesotherm

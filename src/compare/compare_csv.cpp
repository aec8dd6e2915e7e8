// CSV output of a comparison: one row per run, empty fields for values that do not apply.

#include <cmath>
#include <cstdio>
#include <fstream>

#include "mesotherm/compare.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

/// Full precision; NaN (not applicable, or a failed run) as an empty field.
std::string number(double value) {
    if (std::isnan(value)) return "";
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

/// A text field, quoted when it holds a comma, quote or line break (RFC 4180).
std::string text_field(const std::string& text) {
    if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) {
        if (c == '"') quoted += "\"\"";
        else if (c == '\n' || c == '\r') quoted += ' ';
        else quoted += c;
    }
    return quoted + "\"";
}

std::string row(const RunRecord& r) {
    std::string line = text_field(r.method);
    for (const std::string& field :
         {number(r.rtol), r.dt > 0.0 ? number(r.dt) : std::string(), std::string(r.ok ? "ok" : "failed"),
          number(r.wall_seconds), std::to_string(r.steps), std::to_string(r.failed_steps),
          std::to_string(r.rhs_evaluations), std::to_string(r.jacobian_setups), std::to_string(r.newton_iterations),
          std::to_string(r.linear_iterations), number(r.position_error), number(r.velocity_error),
          number(r.temperature_error), number(r.energy_error), text_field(r.message)})
        line += "," + field;
    return line;
}

}  // namespace

std::string comparison_csv_header() {
    return "method,rtol,dt,status,wall_seconds,steps,failed_steps,rhs_evaluations,jacobian_setups,"
           "newton_iterations,linear_iterations,position_error,velocity_error,temperature_error,energy_error,message";
}

void write_comparison_csv(const ComparisonResult& result, const std::string& path) {
    std::ofstream out(path);
    require(static_cast<bool>(out), "compare: cannot open CSV file '" + path + "' for writing");
    out << comparison_csv_header() << "\n";
    for (const RunRecord& run : result.runs) out << row(run) << "\n";
    out.flush();
    require(static_cast<bool>(out), "compare: writing CSV file '" + path + "' failed");
}

}  // namespace mesotherm

#include "support/loaded_crystal.hpp"

#include "mesotherm/time_function.hpp"
#include "support/configurations.hpp"

namespace mesotherm::testing {

// A disordered crystal with a slider along the bottom (held on x only, its speed ramping up,
// pushed down on y, its temperature ramping) and a scheduled force on the top, under gravity.
System loaded_system(int dim) {
    System s = disordered_crystal(small_spec(dim, dim == 2 ? 5 : 3, true), 0.08, 11, 0.1, 0.8, 0.3);
    Region bottom;
    bottom.hi[1] = s.box().lo[1] + 1.0;
    Region top;
    top.lo[1] = s.box().hi[1] - 1.2;
    s.add_group("bottom", bottom);
    s.add_group("top", top);
    for (int i = 0; i < s.size(); ++i) s.masses()[i] = 1.0 + 0.1 * (i % 3);
    return s;
}

ModelOptions loaded_options(HeatClosure closure) {
    ModelOptions o = viscous_conducting_options();
    o.potential.mixing = MixingMode::Linear;
    o.potential.Tc = 1.0;
    o.potential.Tm = 0.5;
    o.potential.width = 0.2;
    o.heat.closure = closure;
    o.heat.capacity = 25.0;
    GroupCondition slider;
    slider.group = "bottom";
    slider.hold_velocity = true;
    slider.hold_axes = {{true, false, false}};
    slider.velocity = Vec3(0.3, 0.0, 0.0);
    slider.velocity_schedule = VectorTimeFunction::ramp(Vec3::Zero(), slider.velocity, 2.0);
    slider.force = Vec3(0.0, -0.2, 0.05);
    slider.hold_temperature = true;
    slider.temperature = 0.6;
    slider.temperature_schedule = TimeFunction::ramp(0.2, 0.6, 3.0);
    GroupCondition push;
    push.group = "top";
    push.force_schedule = VectorTimeFunction{{0.0, 1.0, 3.0}, {Vec3::Zero(), Vec3(0.1, -0.05, 0.02), Vec3(0.0, -0.1, 0.0)}};
    o.conditions = {slider, push};
    o.gravity = Vec3(0.0, -0.05, 0.01);
    return o;
}

IntegratorOptions tight(Method method, LinearSolver solver) {
    IntegratorOptions o;
    o.method = method;
    o.linear_solver = solver;
    o.rtol = 1e-8;
    o.atol_position = o.atol_velocity = o.atol_temperature = 1e-10;
    o.max_steps = 1000000;
    return o;
}

}  // namespace mesotherm::testing

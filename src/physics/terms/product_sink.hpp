#pragma once
// A JacobianSink that applies each block to a direction as it arrives, so any term that can
// list its Jacobian blocks also has a Jacobian-vector product without an assembled matrix.

#include "mesotherm/term.hpp"

namespace mesotherm {

class ProductSink final : public JacobianSink {
public:
    ProductSink(const TermDirection& direction, TermOutputs& product, int dim)
        : direction_(direction), product_(product), dim_(dim) {}

    void add(Output out, Block var, int i, int j, const double* block) override {
        const int rows = out == Output::Force || out == Output::PositionRate ? dim_ : 1;
        const int cols = var == Block::Temperature ? 1 : dim_;
        const double* u = var == Block::Position   ? direction_.dx.col(j).data()
                          : var == Block::Velocity ? direction_.dv.col(j).data()
                                                   : direction_.dT.data() + j;
        double* target = out == Output::Force                 ? product_.force.col(i).data()
                         : out == Output::Heat                ? product_.heat.data() + i
                         : out == Output::TemperatureGradient ? product_.temperature_gradient.data() + i
                                                              : product_.position_rate.col(i).data();
        for (int c = 0; c < cols; ++c)
            for (int r = 0; r < rows; ++r) target[r] += block[c * rows + r] * u[c];
    }

private:
    const TermDirection& direction_;
    TermOutputs& product_;
    int dim_;
};

}  // namespace mesotherm

#include "integrators/sundials/timed_linear_solver.hpp"

#include "integrators/phase_timer.hpp"
#include "mesotherm/error.hpp"

namespace mesotherm {
namespace {

struct TimedContent {
    SUNLinearSolver inner;
    double* seconds;
};

SUNLinearSolver inner_of(SUNLinearSolver s) { return static_cast<TimedContent*>(s->content)->inner; }

SUNLinearSolver_Type timed_gettype(SUNLinearSolver s) { return SUNLinSolGetType(inner_of(s)); }
SUNLinearSolver_ID timed_getid(SUNLinearSolver s) { return SUNLinSolGetID(inner_of(s)); }
int timed_setatimes(SUNLinearSolver s, void* data, SUNATimesFn atimes) {
    return SUNLinSolSetATimes(inner_of(s), data, atimes);
}
int timed_setpreconditioner(SUNLinearSolver s, void* data, SUNPSetupFn setup, SUNPSolveFn solve) {
    return SUNLinSolSetPreconditioner(inner_of(s), data, setup, solve);
}
int timed_setscalingvectors(SUNLinearSolver s, N_Vector s1, N_Vector s2) {
    return SUNLinSolSetScalingVectors(inner_of(s), s1, s2);
}
int timed_setzeroguess(SUNLinearSolver s, booleantype onoff) { return SUNLinSolSetZeroGuess(inner_of(s), onoff); }
int timed_initialize(SUNLinearSolver s) { return SUNLinSolInitialize(inner_of(s)); }
int timed_setup(SUNLinearSolver s, SUNMatrix a) {
    ScopedPhaseTimer timer(*static_cast<TimedContent*>(s->content)->seconds);
    return SUNLinSolSetup(inner_of(s), a);
}
int timed_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype tol) {
    ScopedPhaseTimer timer(*static_cast<TimedContent*>(s->content)->seconds);
    return SUNLinSolSolve(inner_of(s), a, x, b, tol);
}
int timed_numiters(SUNLinearSolver s) { return SUNLinSolNumIters(inner_of(s)); }
realtype timed_resnorm(SUNLinearSolver s) { return SUNLinSolResNorm(inner_of(s)); }
sunindextype timed_lastflag(SUNLinearSolver s) { return SUNLinSolLastFlag(inner_of(s)); }
int timed_space(SUNLinearSolver s, long int* real_words, long int* int_words) {
    return SUNLinSolSpace(inner_of(s), real_words, int_words);
}
N_Vector timed_resid(SUNLinearSolver s) { return SUNLinSolResid(inner_of(s)); }
int timed_free(SUNLinearSolver s) {
    if (s == nullptr) return 0;
    if (s->content != nullptr) {
        auto* content = static_cast<TimedContent*>(s->content);
        SUNLinSolFree(content->inner);
        delete content;
        s->content = nullptr;
    }
    SUNLinSolFreeEmpty(s);
    return 0;
}

}  // namespace

SUNLinearSolver make_timed_linear_solver(SUNLinearSolver inner, double* seconds, SUNContext context) {
    require_invariant(inner != nullptr, "no linear solver to wrap");
    SUNLinearSolver s = SUNLinSolNewEmpty(context);
    if (s == nullptr) {
        SUNLinSolFree(inner);
        throw Error("SUNLinSolNewEmpty failed (out of memory)");
    }
    s->content = new TimedContent{inner, seconds};
    const auto* ops = inner->ops;
    // Forward only what the inner solver implements: SUNDIALS tests these pointers.
    s->ops->gettype = timed_gettype;
    s->ops->getid = ops->getid ? timed_getid : nullptr;
    s->ops->setatimes = ops->setatimes ? timed_setatimes : nullptr;
    s->ops->setpreconditioner = ops->setpreconditioner ? timed_setpreconditioner : nullptr;
    s->ops->setscalingvectors = ops->setscalingvectors ? timed_setscalingvectors : nullptr;
    s->ops->setzeroguess = ops->setzeroguess ? timed_setzeroguess : nullptr;
    s->ops->initialize = ops->initialize ? timed_initialize : nullptr;
    s->ops->setup = ops->setup ? timed_setup : nullptr;
    s->ops->solve = timed_solve;
    s->ops->numiters = ops->numiters ? timed_numiters : nullptr;
    s->ops->resnorm = ops->resnorm ? timed_resnorm : nullptr;
    s->ops->lastflag = ops->lastflag ? timed_lastflag : nullptr;
    s->ops->space = ops->space ? timed_space : nullptr;
    s->ops->resid = ops->resid ? timed_resid : nullptr;
    s->ops->free = timed_free;
    return s;
}

}  // namespace mesotherm

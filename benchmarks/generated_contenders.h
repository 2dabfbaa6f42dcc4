// generated_contenders.h -- the generated-code contenders of issue 16 as both C++ harnesses link them
// (dynamics_bench.cpp on hexgen's URDF export, urdf_bench.cpp on the original URDF): Pinocchio +
// CppADCodeGen's C (pinocchio_cg_gen.cpp; plain, and pcg_sc_ with hexgen's sincos, pinocchio_cg.py) and
// Pinocchio<casadi::SX> through CasADi's C (pcas_, pinocchio_casadi.py), each `void f(const double *x,
// double *y)` with the layouts of pinocchio_cg_gen.cpp's header comment.
#ifndef HEXGEN_BENCH_GENERATED_CONTENDERS_H
#define HEXGEN_BENCH_GENERATED_CONTENDERS_H

extern "C" {
#define PCG(name) void pcg_##name(const double *x, double *y); void pcg_sc_##name(const double *x, double *y);
PCG(leg_rnea) PCG(leg_crba_world) PCG(leg_crba_local) PCG(leg_aba_world) PCG(leg_aba_local) PCG(robot_rnea)
#undef PCG
#define PCAS(name) void pcas_##name(const double *x, double *y);
PCAS(leg_rnea) PCAS(leg_crba_world) PCAS(leg_crba_local) PCAS(leg_aba_world) PCAS(leg_aba_local) PCAS(robot_rnea)
#undef PCAS
}

namespace generated_contenders {

using Kernel = void (*)(const double *, double *);

// One contender's functions; nullptr where the contender has no such variant (a local-convention RNEA
// is the same code as the world one).
struct Variant { const char *name; Kernel id, m, fd, robot; };

constexpr Variant kVariants[] = {
    {"pinocchio_cg", pcg_leg_rnea, pcg_leg_crba_world, pcg_leg_aba_world, pcg_robot_rnea},
    {"pinocchio_cg_local", nullptr, pcg_leg_crba_local, pcg_leg_aba_local, nullptr},
    {"pinocchio_cg_sincos", pcg_sc_leg_rnea, pcg_sc_leg_crba_world, pcg_sc_leg_aba_world, pcg_sc_robot_rnea},
    {"pinocchio_cg_local_sincos", nullptr, pcg_sc_leg_crba_local, pcg_sc_leg_aba_local, nullptr},
    {"pinocchio_casadi", pcas_leg_rnea, pcas_leg_crba_world, pcas_leg_aba_world, pcas_robot_rnea},
    {"pinocchio_casadi_local", nullptr, pcas_leg_crba_local, pcas_leg_aba_local, nullptr}};

}  // namespace generated_contenders

#endif

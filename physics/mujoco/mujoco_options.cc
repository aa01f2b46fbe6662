#include "physics/mujoco/mujoco_options.h"

namespace gaitlab {

const Schema<MujocoOptions>& mujoco_option_schema() {
  static const Schema<MujocoOptions> schema = [] {
    using O = MujocoOptions;
    Schema<O> s("mujoco");
    s.choice("integrator", &O::integrator,
             {{"euler", MujocoIntegrator::kEuler},
              {"rk4", MujocoIntegrator::kRk4},
              {"implicit", MujocoIntegrator::kImplicit}},
             "semi-implicit Euler, 4th-order Runge-Kutta or implicit in velocity");
    s.choice(
        "solver", &O::solver,
        {{"pgs", MujocoSolver::kPgs}, {"cg", MujocoSolver::kCg}, {"newton", MujocoSolver::kNewton}},
        "constraint solver: PGS (dual), CG or Newton (primal)");
    s.integer("iterations", &O::iterations, 1, 100000, "iterations of the constraint solver");
    s.real("tolerance", &O::tolerance, Range::at_least(0.0),
           "the solver stops when the cost improves less than this (0: always all iterations)");
    s.integer("noslip_iterations", &O::noslip_iterations, 0, 100000,
              "iterations of the no-slip pass (0: off)");
    s.choice("cone", &O::cone,
             {{"pyramidal", MujocoCone::kPyramidal}, {"elliptic", MujocoCone::kElliptic}},
             "friction cone: pyramidal or elliptic");
    s.real("contact_timeconst", &O::contact_timeconst, Range::positive(),
           "s, time constant of the contacts' spring-damper (solref[0])");
    s.real("contact_dampratio", &O::contact_dampratio, Range::positive(),
           "damping ratio of contacts without restitution (solref[1])");
    s.real("restitution_timeconst", &O::restitution_timeconst, Range::positive(),
           "s, 1 / the natural frequency of a contact while it bounces (restitution > 0)");
    s.real("contact_dmin", &O::contact_dmin, Range::between(0.0001, 0.9999),
           "contact impedance at zero penetration (solimp[0])");
    s.real("contact_dmax", &O::contact_dmax, Range::between(0.0001, 0.9999),
           "contact impedance at width and deeper (solimp[1])");
    s.real("contact_width", &O::contact_width, Range::positive(),
           "m, penetration over which the impedance goes from dmin to dmax (solimp[2])");
    s.real("impratio", &O::impratio, Range::positive(),
           "ratio of frictional to normal constraint impedance");
    return s;
  }();
  return schema;
}

}  // namespace gaitlab

#include "physics/ode/ode_options.h"

namespace gaitlab {

const Schema<OdeOptions>& ode_option_schema() {
  static const Schema<OdeOptions> schema = [] {
    using O = OdeOptions;
    Schema<O> s("ode");
    s.choice("solver", &O::solver,
             {{"worldstep", OdeStepper::kWorldStep}, {"quickstep", OdeStepper::kQuickStep}},
             "dWorldStep (direct LCP) or dWorldQuickStep (iterative)");
    s.integer("quickstep_iterations", &O::quickstep_iterations, 1, 100000,
              "iterations of dWorldQuickStep");
    s.real("contact_erp", &O::contact_erp, Range::between(0.0, 1.0),
           "share of a contact's penetration removed per step");
    s.real("contact_cfm", &O::contact_cfm, Range::at_least(0.0),
           "constraint force mixing of contacts (softness)");
    s.real("surface_layer", &O::surface_layer, Range::at_least(0.0),
           "m, penetration left before contacts push out");
    s.real("max_correcting_velocity", &O::max_correcting_velocity,
           Range::at_least(0.0).with_infinity(),
           "m/s, the fastest a contact pushes a penetrating body out (inf: no limit)");
    return s;
  }();
  return schema;
}

}  // namespace gaitlab

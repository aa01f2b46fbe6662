#include "benchmarks/raw_loops.h"

#include <stdexcept>
#include <string>

namespace gaitlab::bench {

RawLoop raw_loop(std::string_view backend) {
  if (backend == "box2d") return &raw_box2d;
  if (backend == "ode") return &raw_ode;
  if (backend == "bullet") return &raw_bullet;
  return nullptr;
}

void check_raw_supported(const RobotDescription& robot) {
  for (const BodyDesc& b : robot.bodies) {
    if (b.shape.kind != ShapeKind::kBox || b.fixed) {
      throw std::invalid_argument("the bare engine loops build moving boxes only; body '" + b.name +
                                  "' of robot '" + robot.name + "' is not one");
    }
  }
}

}  // namespace gaitlab::bench

// Actuation: from network outputs to one Hooke's-law spring per joint (the seed paper's
// scheme). The spring torque k (r - a), clamped to the joint's strength, is applied in physics/.
#pragma once

#include <span>

#include "physics/simulation.h"
#include "robots/description.h"

namespace gaitlab {

// Two outputs per driven joint (JointDesc::driven: every revolute joint and each actuated
// prismatic one), in the description's joint order: outputs[2j] gives the stiffness and
// outputs[2j + 1] the rest angle of the j-th driven joint (an actuated prismatic joint: N/m and
// its rest position in metres, mapped onto its limits the same way); a passive prismatic
// joint's spring is left alone (its own, physics/simulation.h). Each output is clamped to
// [0, 1] (a NaN counts as 0), then
//   k = o0 * max_stiffness                     (so k is in [0, max_stiffness])
// and the rest angle is piecewise linear in o1 around the joint's neutral angle
// n = clamp(0, lower, upper), the angle of the robot's start pose:
//   r = n - (1 - 2 o1) (n - lower)   for o1 <= 0.5   ([0, 0.5] -> [lower, n])
//   r = n + (2 o1 - 1) (upper - n)   for o1 >= 0.5   ([0.5, 1] -> [n, upper])
// so o1 = 0 is the lower limit, 0.5 the neutral angle and 1 the upper limit, and r is always
// within the joint's limits (the paper's "resting joint angle" is a rest angle within the
// limits; it does not say how the output maps onto them). An unlimited joint has lower = -pi,
// upper = pi, n = 0: r = -pi + o1 2 pi, an orientation that the spring turns the joint to the
// short way round (physics/simulation.h, spring_error), so o1 = 0 and o1 = 1 are the same and
// a rest kept ahead of the joint turns it on and on (a wheel).
//
// Why not the plain linear map r = lower + o1 (upper - lower): a network that has not learnt
// anything yet outputs about 0.5 (a sigmoid of small sums), which that map sends to the MIDDLE
// of each joint's range: knees at -72.5 deg, hips at +45 deg, ankles at -15 deg. Measured on
// the humanoid (Box2D, constant outputs 0.5): the head drops below 90% of its height after
// 0.07 s. With the same constant outputs and this map (k = max/2, r = 0, the start pose) it
// stands 20 s of 20 s, head never low, feet still. So evolution starts from a robot that
// stands and has to learn to move, rather than from one that collapses at once and has to
// learn, first, a posture the map hides at an arbitrary output value per joint. Half the
// maximum stiffness holds the pose; a quarter does not (falls after 3.2 s).
// Throws ControllerError unless outputs.size() == 2 * driven joints and springs.size() ==
// joints.
void outputs_to_springs(std::span<const double> outputs, const RobotDescription& robot,
                        std::span<SpringCommand> springs);
// The same over a joint list.
void outputs_to_springs(std::span<const double> outputs, std::span<const JointDesc> joints,
                        std::span<SpringCommand> springs);

// The rest output o1 in [0, 1] that gives rest angle (or position) `rest`, clamped to the
// joint's limits first: the inverse of the map above (an unlimited joint's rest is taken as an
// orientation, within [-pi, pi]). What a target for the network is when the spring is known
// (search/imitation.h).
double rest_output(const JointDesc& joint, double rest);

}  // namespace gaitlab

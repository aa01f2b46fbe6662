// Engine-neutral geometry of the description's shapes at a body pose: what the anchoring
// logic, the probes and the programs need to know about where a body is, computed once here
// rather than in every backend.
#pragma once

#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

// The world point of the body's shape with the smallest y (for a circle or capsule, the
// bottom of the arc). For a flat side resting level, the middle of the two lowest corners.
Vec2 lowest_point(const BodyDesc& body, const BodyState& pose);

// How deep the body's shape reaches below the ground surface (WorldSettings::ground_at), in
// metres; negative when it is clear of it. On flat ground: ground_height - lowest_point().y.
// On a terrain: the largest of, for each polygon vertex (box corners, polygon vertices), the
// ground's height at the vertex's x minus its y; for each terrain sample inside a polygon (a
// peak poking into its face), its distance to the polygon's outline; and for each circle (circle,
// capsule ends) its radius minus the distance from its centre to the ground's polyline (radius plus
// it for a centre below the ground).
double ground_penetration(const BodyDesc& body, const BodyState& pose,
                          const WorldSettings& settings);

// The world position and velocity of the body's centre of mass.
Vec2 center_of_mass(const BodyDesc& body, const BodyState& pose);
Vec2 center_of_mass_velocity(const BodyDesc& body, const BodyState& pose);

// The mechanical energy (J) of the robot's moving bodies in a State: kinetic, and potential in
// settings.gravity relative to settings.ground_height.
double mechanical_energy(const RobotDescription& robot, const WorldSettings& settings,
                         const State& state);

// Where each of the two bodies of a joint has the joint's anchor now; they coincide when the
// joint holds perfectly. For a joint to the ground, the parent copy is the fixed world anchor.
Vec2 parent_anchor(const JointDesc& joint, const State& state);
Vec2 child_anchor(const JointDesc& joint, const State& state);

}  // namespace gaitlab

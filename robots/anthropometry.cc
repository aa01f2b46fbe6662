#include "robots/anthropometry.h"

#include <optional>

namespace gaitlab {
namespace {

// Segment mass regressions of Zatsiorsky and Seluyanov:
//   V. M. Zatsiorsky, V. N. Seluyanov, "The mass and inertia characteristics of the main
//   segments of the human body", in Biomechanics VIII-B (H. Matsui, K. Kobayashi, eds.),
//   Human Kinetics, 1983, pp. 1152-1159; tabulated again in V. M. Zatsiorsky, "Kinetics of
//   Human Motion", Human Kinetics, 2002, and the basis of P. de Leva, "Adjustments to
//   Zatsiorsky-Seluyanov's segment inertia parameters", J. Biomech. 29(9), 1996.
// Measured by gamma-ray scanning of 100 living young men (mass 73.0 +- 9.1 kg, height
// 174.1 +- 6.2 cm), validated against cadaver data; the same family of regressions as the
// AIST / Brussels table the seed paper used (which is not reachable any more).
//
//   mass_i [kg] = B0 + B1 * M [kg] + B2 * H [cm]
//
//   segment                       B0        B1        B2       R     SEE [kg]
//   foot                      -0.829    0.0077    0.0073     0.702  0.101
//   shank (lower leg)         -1.592    0.0362    0.0121     0.872  0.219
//   thigh                     -2.649    0.1463    0.0137     0.891  0.721
//   hand                      -0.1165   0.0036    0.00175    0.516  0.063
//   forearm                    0.3185   0.01445  -0.00114    0.786  0.101
//   upper arm                  0.250    0.03012  -0.0027     0.837  0.178
//   head + neck                1.296    0.0171    0.0143     0.591  0.322
//   upper part of trunk (UPT)  8.2144   0.1862   -0.0584     0.798  1.142
//   middle part of trunk (MPT) 7.181    0.2234   -0.0663     0.828  1.238
//   lower part of trunk (LPT) -7.498    0.0976    0.04896    0.743  1.020
//
// How gaitlab's segments are made from these:
//   head        = 0.8 * (head + neck)    The source has no separate neck. We give the neck
//   neck        = 0.2 * (head + neck)    20% of the head+neck mass (about 1 kg for 70 kg);
//                                        this split is our assumption, not from the source.
//   upper_torso = UPT + MPT              thorax and abdomen, from the shoulders down to the
//                                        navel (omphalion), where the waist joint is;
//   lower_torso = LPT                    the pelvis, from the navel down to the hip joints;
//   upper_arm   = upper arm
//   forearm     = forearm + hand
//   thigh, shank, foot as in the table.
// For M = 70 kg, H = 175 cm the ten regressions, with arms and legs counted twice, sum to
// 70.13 kg, 0.19% more than M (a regression does not know the parts must add up). Every
// segment is therefore scaled by M / (that sum), so that a full 14-body humanoid weighs
// exactly M whatever M and H are; the correction is small inside the sample's range.
// Outside that range (children, very light or heavy bodies) the regressions extrapolate and
// can even give negative masses; the loader rejects a segment whose mass is not positive.
struct Regression {
  double b0, b1, b2;
  double at(double mass_kg, double height_cm) const { return b0 + b1 * mass_kg + b2 * height_cm; }
};

constexpr Regression kFoot{-0.829, 0.0077, 0.0073};
constexpr Regression kShank{-1.592, 0.0362, 0.0121};
constexpr Regression kThigh{-2.649, 0.1463, 0.0137};
constexpr Regression kHand{-0.1165, 0.0036, 0.00175};
constexpr Regression kForearm{0.3185, 0.01445, -0.00114};
constexpr Regression kUpperArm{0.250, 0.03012, -0.0027};
constexpr Regression kHeadNeck{1.296, 0.0171, 0.0143};
constexpr Regression kUpperTrunk{8.2144, 0.1862, -0.0584};
constexpr Regression kMiddleTrunk{7.181, 0.2234, -0.0663};
constexpr Regression kLowerTrunk{-7.498, 0.0976, 0.04896};

constexpr double kNeckFraction = 0.2;  // of head + neck; our assumption (see above)

// The raw (unscaled) regression mass of a gaitlab segment, or nullopt when the name is unknown.
std::optional<double> raw_segment_mass(std::string_view segment, double m, double h_cm) {
  if (segment == "head") return (1.0 - kNeckFraction) * kHeadNeck.at(m, h_cm);
  if (segment == "neck") return kNeckFraction * kHeadNeck.at(m, h_cm);
  if (segment == "upper_torso") return kUpperTrunk.at(m, h_cm) + kMiddleTrunk.at(m, h_cm);
  if (segment == "lower_torso") return kLowerTrunk.at(m, h_cm);
  if (segment == "upper_arm") return kUpperArm.at(m, h_cm);
  if (segment == "forearm") return kForearm.at(m, h_cm) + kHand.at(m, h_cm);
  if (segment == "thigh") return kThigh.at(m, h_cm);
  if (segment == "shank") return kShank.at(m, h_cm);
  if (segment == "foot") return kFoot.at(m, h_cm);
  return std::nullopt;
}

// The whole body as the ten regressions see it: head+neck, three trunk parts, and two each of
// the limb segments.
double raw_total(double m, double h_cm) {
  const double unpaired = kHeadNeck.at(m, h_cm) + kUpperTrunk.at(m, h_cm) +
                          kMiddleTrunk.at(m, h_cm) + kLowerTrunk.at(m, h_cm);
  const double paired = kFoot.at(m, h_cm) + kShank.at(m, h_cm) + kThigh.at(m, h_cm) +
                        kHand.at(m, h_cm) + kForearm.at(m, h_cm) + kUpperArm.at(m, h_cm);
  return unpaired + 2.0 * paired;
}

}  // namespace

const std::vector<std::string>& anthropometric_segments() {
  static const std::vector<std::string> kNames = {"head",        "neck",      "upper_torso",
                                                  "lower_torso", "upper_arm", "forearm",
                                                  "thigh",       "shank",     "foot"};
  return kNames;
}

std::optional<double> segment_mass(std::string_view segment, double body_mass, double height) {
  const double h_cm = 100.0 * height;
  const std::optional<double> raw = raw_segment_mass(segment, body_mass, h_cm);
  if (!raw) return std::nullopt;
  const double total = raw_total(body_mass, h_cm);
  if (!(total > 0.0)) return *raw;  // far outside the regressions' range; the caller rejects
  return *raw * body_mass / total;
}

}  // namespace gaitlab

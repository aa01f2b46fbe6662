// Segment masses from the Zatsiorsky-Seluyanov regressions.
#include "robots/anthropometry.h"

#include <gtest/gtest.h>

#include <string>

namespace gaitlab {
namespace {

// The 14 bodies of the humanoid, as segments: arms and legs twice.
double humanoid_sum(double mass, double height) {
  double sum = 0.0;
  for (const char* unpaired : {"head", "neck", "upper_torso", "lower_torso"}) {
    sum += *segment_mass(unpaired, mass, height);
  }
  for (const char* paired : {"upper_arm", "forearm", "thigh", "shank", "foot"}) {
    sum += 2.0 * *segment_mass(paired, mass, height);
  }
  return sum;
}

TEST(Anthropometry, HumanoidSegmentsSumToTheTotalMass) {
  EXPECT_NEAR(humanoid_sum(70.0, 1.75), 70.0, 0.01 * 70.0);
  EXPECT_NEAR(humanoid_sum(70.0, 1.75), 70.0, 1e-9);  // rescaled exactly
  EXPECT_NEAR(humanoid_sum(85.0, 1.90), 85.0, 1e-9);
  EXPECT_NEAR(humanoid_sum(55.0, 1.60), 55.0, 1e-9);
}

TEST(Anthropometry, MatchesTheRegressionTable) {
  // Raw regression B0 + B1 M + B2 H(cm) at 70 kg, 175 cm, times the rescale 70 / 70.13167.
  const double scale = 70.0 / 70.13167;
  EXPECT_NEAR(*segment_mass("foot", 70.0, 1.75), 0.9875 * scale, 1e-4);
  EXPECT_NEAR(*segment_mass("shank", 70.0, 1.75), 3.0595 * scale, 1e-4);
  EXPECT_NEAR(*segment_mass("thigh", 70.0, 1.75), 9.9895 * scale, 1e-4);
  EXPECT_NEAR(*segment_mass("forearm", 70.0, 1.75), (1.1305 + 0.44175) * scale, 1e-4);
  EXPECT_NEAR(*segment_mass("upper_arm", 70.0, 1.75), 1.8859 * scale, 1e-4);
  EXPECT_NEAR(*segment_mass("head", 70.0, 1.75) + *segment_mass("neck", 70.0, 1.75), 4.9955 * scale,
              1e-4);
  EXPECT_NEAR(*segment_mass("upper_torso", 70.0, 1.75), (11.0284 + 11.2165) * scale, 1e-4);
  EXPECT_NEAR(*segment_mass("lower_torso", 70.0, 1.75), 7.902 * scale, 1e-4);
}

TEST(Anthropometry, HeavierBodiesHaveHeavierSegments) {
  for (const std::string& s : anthropometric_segments()) {
    const double light = *segment_mass(s, 60.0, 1.75);
    const double heavy = *segment_mass(s, 80.0, 1.75);
    EXPECT_GT(light, 0.0) << s;
    EXPECT_GT(heavy, light) << s;
  }
}

TEST(Anthropometry, ListsItsSegmentsAndRejectsUnknownOnes) {
  EXPECT_EQ(anthropometric_segments().size(), 9u);
  for (const std::string& s : anthropometric_segments()) {
    EXPECT_TRUE(segment_mass(s, 70.0, 1.75).has_value()) << s;
  }
  EXPECT_FALSE(segment_mass("tail", 70.0, 1.75).has_value());
  EXPECT_FALSE(segment_mass("", 70.0, 1.75).has_value());
}

}  // namespace
}  // namespace gaitlab

#include "dem/material.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace dem {
namespace {

Material gangue() { return resolved({"gangue", 2700.0, 15e9, 0.0, 0.19}); }
Material steel() { return resolved({"steel", 7850.0, 193e9, 0.0, 0.28}); }

// Effective moduli as listed in shared/bench/peers/BENCHMARK.md (computed independently).
TEST(Material, EffectiveModuliMatchTheBenchmarkDefinition) {
  EXPECT_NEAR(effective_youngs_modulus(gangue(), gangue()), 7.7809e9, 1e5);
  EXPECT_NEAR(effective_shear_modulus(gangue(), gangue()), 1.7410e9, 1e5);
  EXPECT_NEAR(effective_youngs_modulus(gangue(), steel()), 1.44854e10, 1e5);
  EXPECT_NEAR(effective_shear_modulus(gangue(), steel()), 3.22579e9, 1e5);
}

TEST(Material, ShearModulusFollowsFromYoungsModulusAndBack) {
  const Material g = gangue();
  EXPECT_NEAR(g.shear_modulus, 15e9 / (2 * 1.19), 1.0);
  const Material from_g = resolved({"x", 2700.0, 0.0, 6e9, 0.19});
  EXPECT_NEAR(from_g.youngs_modulus, 6e9 * 2.38, 1.0);
}

TEST(Material, InconsistentModuliAreRefusedNamingTheMaterial) {
  // The source study lists G = 6 GPa beside E = 15 GPa, nu = 0.19: 5 % apart.
  try {
    resolved({"gangue", 2700.0, 15e9, 6e9, 0.19});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gangue"), std::string::npos);
  }
}

TEST(Material, NonPhysicalValuesAreRefused) {
  EXPECT_THROW(resolved({"a", -1.0, 15e9, 0.0, 0.2}), std::invalid_argument);
  EXPECT_THROW(resolved({"a", 2700.0, 15e9, 0.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(resolved({"a", 2700.0, 15e9, 0.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(resolved({"a", 2700.0, 0.0, 0.0, 0.2}), std::invalid_argument);
  EXPECT_THROW(validate(Interaction{0.0, 0.4, 0.0}, "a-a"), std::invalid_argument);
  EXPECT_THROW(validate(Interaction{1.2, 0.4, 0.0}, "a-a"), std::invalid_argument);
  EXPECT_THROW(validate(Interaction{0.5, -0.1, 0.0}, "a-a"), std::invalid_argument);
  EXPECT_NO_THROW(validate(Interaction{1.0, 0.0, 0.0}, "a-a"));
}

TEST(Material, DampingBetaIsZeroForElasticAndNegativeOtherwise) {
  EXPECT_DOUBLE_EQ(damping_beta(1.0), 0.0);
  const double b = damping_beta(0.5);
  EXPECT_NEAR(b, std::log(0.5) / std::sqrt(std::log(0.5) * std::log(0.5) + M_PI * M_PI), 1e-15);
  EXPECT_LT(b, 0.0);
}

TEST(Material, TableRequiresEveryInteraction) {
  MaterialTable t;
  const int a = t.add({"a", 2700.0, 15e9, 0.0, 0.2});
  t.add({"b", 7850.0, 193e9, 0.0, 0.28});
  t.set_interaction(a, a, {0.5, 0.5, 0.0});
  t.mix();
  EXPECT_TRUE(t.has_interaction(0, 0));
  EXPECT_FALSE(t.has_interaction(0, 1));
  EXPECT_THROW(t.index("c"), std::invalid_argument);
  EXPECT_THROW(t.add({"a", 1.0, 1e9, 0.0, 0.2}), std::invalid_argument);
}

}  // namespace
}  // namespace dem

// The model seam: a law's name round-trips, the dispatch picks its model, and the model's
// energy and stiffness are those of its kernel.
#include "dem/contact_model.hpp"

#include <gtest/gtest.h>

#include <type_traits>

namespace dem {
namespace {

PairParams steel_on_gangue() { return make_pair_params(1.0e10, 4.0e9, 0.5, 0.4, 0.0); }

TEST(ContactModel, NameRoundTripsAndUnknownNamesAreRefused) {
  EXPECT_EQ(contact_law_from_name(contact_law_name(ContactLaw::kHertzMindlin)),
            ContactLaw::kHertzMindlin);
  try {
    contact_law_from_name("hertz_mindlinn");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hertz_mindlinn"), std::string::npos);
  }
}

TEST(ContactModel, DispatchPicksTheModelTypeOnce) {
  const bool hm = with_contact_model(ContactLaw::kHertzMindlin, [](auto model) {
    return std::is_same_v<decltype(model), HertzMindlinModel>;
  });
  EXPECT_TRUE(hm);
}

TEST(ContactModel, HertzMindlinStiffnessIsTheDerivativeOfTheForce) {
  const PairParams p = steel_on_gangue();
  const double r = 2e-3, d = 3e-6, h = 1e-10;
  const double numeric =
      (hertz_normal_force(d + h, r, p.e_star) - hertz_normal_force(d - h, r, p.e_star)) / (2 * h);
  EXPECT_NEAR(HertzMindlinModel::normal_stiffness(d, r, p), numeric, 1e-6 * numeric);
}

TEST(ContactModel, HertzMindlinEnergyIsTheWorkOfTheSprings) {
  const PairParams p = steel_on_gangue();
  const double r = 2e-3, d = 3e-6;
  const Vec3 spring{1e-7, 0, 0};
  const ContactEnergy e = HertzMindlinModel::energy(d, r, p, spring);
  // Normal: integral of 4/3 E* sqrt(R) x^1.5 dx from 0 to d = 8/15 E* sqrt(R) d^2.5.
  EXPECT_NEAR(e.normal, 8.0 / 15.0 * p.e_star * std::sqrt(r) * std::pow(d, 2.5), 1e-12 * e.normal);
  // Tangential: 1/2 S_t xi^2, S_t = 8 G* sqrt(R d).
  EXPECT_NEAR(e.tangential, 0.5 * 8 * p.g_star * std::sqrt(r * d) * 1e-14, 1e-12 * e.tangential);
}

}  // namespace
}  // namespace dem

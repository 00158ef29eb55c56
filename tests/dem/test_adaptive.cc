// The adaptive contact model (Paper 1, Fig. 3 and Table 1): first-touch values kept for the life
// of a contact and discarded after it, switched-off law equal to the constant model, and drops
// whose rebound and peak force follow E(h) and e(h) of the impact law.
#include "test_util.h"

#include "dem/contact_law.h"
#include "dem/impact_law.h"

#include <cmath>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

TEST(Adaptive, Paper1TableInterpolatesInLogHeight)
{
  const ImpactLaw l = ImpactLaw::paper1_default();
  auto at_h = [&](double h) { return l.at_speed(std::sqrt(2 * 9.81 * h)); };
  EXPECT_NEAR(at_h(0.02).first, 2.7e6, 1);
  EXPECT_NEAR(at_h(0.02).second, 0.66, 1e-12);
  EXPECT_NEAR(at_h(0.5).second, 0.56, 1e-12);
  EXPECT_NEAR(at_h(0.1).first, 4.2e6, 1) << "midpoint in ln h";
  EXPECT_NEAR(at_h(0.1).second, 0.61, 1e-12);
  EXPECT_NEAR(at_h(0.001).second, 0.66, 1e-12) << "constant beyond the table";
  EXPECT_NEAR(at_h(5.0).first, 5.7e6, 1);
}

namespace
{
MaterialTable adaptive_table(bool adaptive)
{
  Material tuber{"tuber", 4e6, 0.41, 1080, {}};
  if (adaptive)
    tuber.impact = ImpactLaw::paper1_default();
  Material steel{"steel", 2.1e11, 0.3, 7850, {}};
  std::vector<InteractionProperties> ip(4, {0.6, 0.4, 0.0});
  return MaterialTable({tuber, steel}, ip, RestitutionMapping::exact);
}

ContactKinematics approach(double v)
{
  ContactKinematics k;
  k.n = {0, 0, -1};
  k.overlap = 1e-5;
  k.v_rel = {0, 0, v}; // wall moving up relative to the tuber: approach speed v
  k.R_eff = 0.03, k.m_eff = 0.12;
  return k;
}
} // namespace

TEST(Adaptive, FirstTouchValuesAreKeptAndResetAfterSeparation)
{
  const MaterialTable t = adaptive_table(true);
  ContactOptions o;
  o.dt = 1e-5;
  o.beta_table = std::make_shared<const BetaTable>(RestitutionMapping::exact, true);
  const ContactLaw<HertzNormal, NoRolling, true> law{o};
  double h[6] = {0, 0, 0, 0, 0, 0};
  const double v1 = std::sqrt(2 * 9.81 * 0.02), v2 = std::sqrt(2 * 9.81 * 0.5);
  law(approach(v1), t(0, 1), h);
  const double E1 = h[3], b1 = h[5];
  const auto [E_h, e_h] = ImpactLaw::paper1_default().at_speed(v1);
  EXPECT_NEAR(E1, 1 / ((1 - 0.41 * 0.41) / E_h + (1 - 0.09) / 2.1e11), 1e-6 * E1) << "E* from E(h)";
  EXPECT_NEAR(b1, beta_exact_hertz(e_h, true), 1e-4) << "beta from e(h)";
  law(approach(v2), t(0, 1), h); // same contact, faster now: values kept
  EXPECT_EQ(h[3], E1);
  EXPECT_EQ(h[5], b1);
  for (double& x : h) // the contact ends: the solver discards its history
    x = 0;
  law(approach(v2), t(0, 1), h);
  EXPECT_GT(h[3], 1.5 * E1) << "a new contact gets the values of its own impact";
}

TEST(Adaptive, SwitchedOffLawEqualsTheConstantModel)
{
  const MaterialTable t = adaptive_table(false);
  ContactOptions o;
  o.dt = 1e-5;
  o.beta_table = std::make_shared<const BetaTable>(RestitutionMapping::exact, true);
  const ContactLaw<HertzNormal, ConstantTorqueRolling, true> adaptive{o};
  const ContactLaw<HertzNormal, ConstantTorqueRolling, false> constant{o};
  double ha[6] = {}, hc[3] = {};
  for (int k = 0; k < 50; ++k)
  {
    ContactKinematics c = approach(1.0 - 0.04 * k);
    c.overlap = 1e-5 * (1 + k);
    c.v_rel.x = 0.01 * k;
    c.w_rel = {1, 2, 0};
    const ContactResult a = adaptive(c, t(0, 1), ha), b = constant(c, t(0, 1), hc);
    ASSERT_EQ(a.force_on_a.x, b.force_on_a.x);
    ASSERT_EQ(a.force_on_a.z, b.force_on_a.z);
    ASSERT_EQ(a.rolling_torque_on_a.y, b.rolling_torque_on_a.y);
  }
}

TEST(Adaptive, DropsReboundWithTheRestitutionOfTheirHeight)
{
  // A tuber-sized sphere dropped onto steel from 20 mm and 500 mm: the rebound restitution is
  // e(h) of the law (1 %) and the peak force follows Hertz with E(h) (1 %).
  for (double h : {0.02, 0.5})
  {
    System s;
    s.mapping = RestitutionMapping::exact;
    const int m = s.material("tuber", 4e6, 0.41, 1080);
    s.materials[m].impact = ImpactLaw::paper1_default();
    const int w = s.material("steel", 2.1e11, 0.3, 7850);
    s.interaction(m, w, 0.6, 0.0);
    const double R = 0.03, v = std::sqrt(2 * 9.81 * h);
    s.params.time_step = 2e-6;
    s.domain = {{-0.1, -0.1, -0.1}, {0.1, 0.1, 0.2}, {false, false, false}};
    s.walls.emplace_back("plane", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, w, Kinematics{});
    s.sphere(1, m, R, {0, 0, R + v * s.params.time_step}, {0, 0, -v});
    auto solver = s.build();
    double f_max = 0;
    for (int k = 0; k < 200000; ++k)
    {
      solver->step();
      f_max = std::max(f_max, solver->particles().f[0].z);
      if (solver->particles().x[0].z > R + 1e-4 && solver->particles().v[0].z > 0)
        break;
    }
    const auto [E, e] = ImpactLaw::paper1_default().at_speed(v);
    EXPECT_NEAR(solver->particles().v[0].z / v / e, 1.0, 0.01) << "h = " << h;
    const double Es = 1 / ((1 - 0.41 * 0.41) / E + (1 - 0.09) / 2.1e11);
    const double mass = s.mass(m, R);
    // Damped peak force is below the elastic Hertz value; bound it from both sides.
    const double d_max = std::pow(15 * mass * v * v / (16 * Es * std::sqrt(R)), 0.4);
    const double f_elastic = 4.0 / 3.0 * Es * std::sqrt(R) * std::pow(d_max, 1.5);
    EXPECT_LT(f_max, 1.01 * f_elastic) << "h = " << h;
    EXPECT_GT(f_max, 0.7 * f_elastic) << "h = " << h;
  }
}

// The per-process tables (BetaTable::shared, beta_exact_hertz's memory) are a cache, not a
// different computation: the same object for the same key, the same bits as a table built
// afresh, and the remembered beta the one that reproduces e through the contact ODE.
TEST(Adaptive, SharedBetaTableIsTheFreshTable)
{
  const auto shared = BetaTable::shared(RestitutionMapping::exact, true);
  EXPECT_EQ(shared.get(), BetaTable::shared(RestitutionMapping::exact, true).get());
  EXPECT_NE(shared.get(), BetaTable::shared(RestitutionMapping::edem, true).get());
  const BetaTable fresh(RestitutionMapping::exact, true);
  for (const double e : {0.05, 0.3, 0.5, 0.77, 0.95})
    EXPECT_EQ((*shared)(e), fresh(e)) << "e = " << e;
  for (const double e : {0.2, 0.6})
  {
    const double first = beta_exact_hertz(e, true), again = beta_exact_hertz(e, true);
    EXPECT_EQ(first, again);
    EXPECT_NEAR(hertz_restitution_from_beta(first, true), e, 1e-6); // bisection + RK4 tolerance
  }
}

// The stored table (dem/src/beta_table_data.h, which every run uses) is the one the contact ODE
// gives today: a changed ODE, step or grid without a regenerated table fails here. 1e-12 in e
// admits only rounding (a build with -march=native may contract to FMA); the table's own error
// against the exact map is ~1e-9 from RK4 and ~1e-4 in beta from the interpolation.
TEST(Adaptive, StoredBetaTableIsTheIntegratedOne)
{
  for (const bool limit : {true, false})
  {
    const BetaTable stored(RestitutionMapping::exact, limit);
    const BetaTable integrated = BetaTable::integrated(RestitutionMapping::exact, limit);
    ASSERT_EQ(stored.restitutions().size(), integrated.restitutions().size());
    for (std::size_t i = 0; i < stored.restitutions().size(); ++i)
      ASSERT_NEAR(stored.restitutions()[i], integrated.restitutions()[i], 1e-12)
          << "limit = " << limit << ", entry " << i
          << ": regenerate with build/dem/tuberflow_generate_beta_table > "
             "dem/src/beta_table_data.h";
    for (const double e : {0.05, 0.3, 0.5, 0.77, 0.95})
      EXPECT_NEAR(stored(e), integrated(e), 1e-11) << "e = " << e;
  }
}

// Without the force limit the Tsuji dashpot on a Hertz spring gives exactly the EDEM map,
// e = exp(beta pi / sqrt(1 - beta^2)) for -1 < beta <= 0, and no rebound (the contact sticks)
// for beta <= -1. The exact table without the limit must reproduce it (to its interpolation
// error, ~1e-4 in beta) and a sticking contact must come out as e = 0; that table had taken
// ~100 s to build while every sticking point ran to the ODE's step cap.
TEST(Adaptive, UnlimitedExactTableIsTheAnalyticMap)
{
  const BetaTable table(RestitutionMapping::exact, false);
  for (const double e : {0.02, 0.05, 0.2, 0.5, 0.8, 0.95})
    EXPECT_NEAR(table(e), beta_edem(e), 2e-4) << "e = " << e;
  for (const double beta : {-0.3, -0.6, -0.9})
    EXPECT_NEAR(hertz_restitution_from_beta(beta, false), std::exp(beta * pi / std::sqrt(1 - beta * beta)), 1e-5)
        << "beta = " << beta;
  EXPECT_EQ(hertz_restitution_from_beta(-1.5, false), 0.0) << "beta <= -1 sticks";
  EXPECT_EQ(hertz_restitution_from_beta(-4.0, false), 0.0) << "beta <= -1 sticks";
}

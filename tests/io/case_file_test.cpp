// Case files: every refusal the engine promises, each naming the file, the key and the
// reason; defaults; --set overrides; the resolved case reproduces the scene.
#include "io/case_file.hpp"

#include "engine/liquid/bridge_model.hpp"

#include <algorithm>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace wetbed::io {
namespace {

const std::string valid_case = R"(
[box]
size = [0.044, 0.010, 0.120]
[particles]
count = 100
diameter = 1.2e-3
density = 1000.0
[material]
normal_stiffness = 800.0
tangential_stiffness = 229.0
restitution = 0.97
friction = 0.1
[run]
duration = 0.01
)";

// The problems reported for `text` with `overrides`, or none.
std::vector<std::string> problems(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_case_text(text, "bad.toml", overrides);
  } catch (const CaseError& e) {
    return e.problems();
  }
  return {};
}

// Exactly one problem, which names the file and the key and matches `reason`.
void expect_refused(const std::vector<std::string>& overrides, const std::string& key,
                    const std::string& reason) {
  const auto p = problems(valid_case, overrides);
  ASSERT_EQ(p.size(), 1u) << "for " << key << (p.empty() ? ": accepted" : ": " + p[0]);
  EXPECT_EQ(p[0].rfind("bad.toml: " + key, 0), 0u) << p[0];
  // POSIX extended regular expressions (gtest), not std::regex: GCC 12 under the
  // sanitizers warns inside <regex>.
  EXPECT_THAT(p[0], testing::ContainsRegex(reason));
}

TEST(CaseFile, ValidCaseResolvesWithDefaults) {
  const ResolvedCase rc = load_case_text(valid_case, "cases/x/my_case.toml");
  EXPECT_EQ(rc.name, "my_case");
  EXPECT_EQ(rc.scene.particle_count, 100);
  EXPECT_DOUBLE_EQ(rc.scene.wall_material.friction, 0.1);  // walls default to the particles
  EXPECT_DOUBLE_EQ(rc.scene.skin, 0.12e-3);                // 0.1 d
  EXPECT_DOUBLE_EQ(rc.scene.gravity.z(), -9.81);
  // Automatic dt: t_c/20 of the particle-particle contact (7.47e-5 s).
  EXPECT_NEAR(rc.scene.dt, 7.471e-5 / 20.0, 1e-9);
  EXPECT_EQ(rc.scene.dt_bound, TimeStepBound::Contact);
  ASSERT_FALSE(rc.notes.empty());
  EXPECT_NE(rc.notes[0].find("t_c/20"), std::string::npos);
}

TEST(CaseFile, ResolvedCaseReproducesTheScene) {
  const ResolvedCase a = load_case_text(valid_case, "a.toml", {"packing.seed=42"});
  const ResolvedCase b = load_case_text(a.resolved_toml, "a.resolved.toml");
  EXPECT_EQ(b.scene.packing.seed, 42u);
  EXPECT_EQ(b.scene.dt, a.scene.dt);
  EXPECT_EQ(b.scene.skin, a.scene.skin);
  EXPECT_EQ(b.scene.packing.region_max, a.scene.packing.region_max);
  EXPECT_EQ(b.scene.snapshot_interval, a.scene.snapshot_interval);
  EXPECT_EQ(b.resolved_toml.substr(b.resolved_toml.find('\n')),
            a.resolved_toml.substr(a.resolved_toml.find('\n')));
}

TEST(CaseFile, OverridesTakeTomlValuesAndBareWords) {
  const ResolvedCase rc = load_case_text(valid_case, "a.toml",
                                         {"run.duration=0.5", "packing.method=lattice",
                                          "packing.lattice_spacing=1.25e-3", "box.size=[0.05, 0.02, 0.1]"});
  EXPECT_DOUBLE_EQ(rc.scene.duration, 0.5);
  EXPECT_EQ(rc.scene.packing.method, PackingMethod::Lattice);
  EXPECT_DOUBLE_EQ(rc.scene.box.y(), 0.02);
}

TEST(CaseFile, RefusesUnknownKeysWithASuggestion) {
  expect_refused({"particles.diamter=1e-3"}, "particles.diamter",
                 "unknown key \\(did you mean particles.diameter\\?\\)");
  expect_refused({"colour=1"}, "colour", "unknown key");
  // Where it came from is said, for keys given on the command line.
  EXPECT_NE(problems(valid_case, {"colour=1"})[0].find("(from --set)"), std::string::npos);
}

TEST(CaseFile, RefusesMissingRequiredKeys) {
  std::string without_density = valid_case;
  without_density.erase(without_density.find("density = 1000.0\n"), 17);
  const auto p = problems(without_density);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "bad.toml: particles.density: is required (a number, in kg/m^3)");
}

TEST(CaseFile, RefusesNonPhysicalValues) {
  expect_refused({"particles.diameter=-1.2e-3"}, "particles.diameter", "must be > 0 m \\(got -0.0012\\)");
  expect_refused({"particles.diameter=0"}, "particles.diameter", "must be > 0 m");
  expect_refused({"particles.density=0"}, "particles.density", "must be > 0 kg/m\\^3");
  expect_refused({"material.normal_stiffness=-800"}, "material.normal_stiffness", "must be > 0 N/m");
  expect_refused({"material.tangential_stiffness=0"}, "material.tangential_stiffness", "must be > 0 N/m");
  expect_refused({"walls.normal_stiffness=0"}, "walls.normal_stiffness", "must be > 0 N/m");
  expect_refused({"material.restitution=0"}, "material.restitution", "must lie in \\(0, 1\\]");
  expect_refused({"material.restitution=1.2"}, "material.restitution",
                 "must lie in \\(0, 1\\] \\(got 1.2\\)");
  expect_refused({"material.friction=-0.1"}, "material.friction", "must be >= 0");
  expect_refused({"particles.count=0"}, "particles.count", "must be between 1 and");
  expect_refused({"particles.count=1.5"}, "particles.count", "must be an integer");
  expect_refused({"run.duration=-1"}, "run.duration", "must be > 0 s");
  expect_refused({"particles.diameter=\"big\""}, "particles.diameter", "must be a number, in m");
}

TEST(CaseFile, RefusesMoreParticlesThanFitTheInsertionRegion) {
  expect_refused({"particles.count=200000"}, "particles.count",
                 "would fill .* % of packing.region; random insertion places at most 30 %");
  // 8 x 7 x 8 = 448 sites for 1000 particles.
  expect_refused({"particles.count=1000", "packing.method=lattice", "packing.lattice_spacing=1.25e-3",
                  "packing.region_max=[0.01, 0.009, 0.01]"},
                 "particles.count", "do not fit the .* sites of the lattice");
  expect_refused({"packing.method=lattice", "packing.lattice_spacing=1.0e-3"}, "packing.lattice_spacing",
                 "must be at least the particle diameter");
  expect_refused({"packing.region_min=[0.0001, 0.0006, 0.0006]"}, "packing.region_min",
                 "must stay one radius .* inside the box along x");
}

TEST(CaseFile, RefusesATimeStepAboveTheStabilityBound) {
  // t_c(pp) = 7.47e-5 s, so the bound t_c/5 is 1.49e-5 s.
  expect_refused({"run.dt=2e-5"}, "run.dt",
                 "2e-05 s is above the stability bound t_c/5 = 1.49421e-05 s .*particle-particle.* "
                 "use at most 3.73552e-06 s, or \"auto\"");
  expect_refused({"run.dt=0"}, "run.dt", "must be > 0 s");
  expect_refused({"run.dt_factor=2"}, "run.dt_factor", "must be >= 5");
  // Accepted, with a warning, between t_c/10 and t_c/5.
  const ResolvedCase rc = load_case_text(valid_case, "ok.toml", {"run.dt=1e-5"});
  ASSERT_EQ(rc.warnings.size(), 1u);
  EXPECT_NE(rc.warnings[0].find("above t_c/10"), std::string::npos);
  // A case that cites where its step was shown accurate gets a note instead.
  const ResolvedCase cited =
      load_case_text(valid_case, "ok.toml", {"run.dt=1e-5", "run.dt_evidence=\"docs/accuracy.md\""});
  EXPECT_TRUE(cited.warnings.empty());
  EXPECT_TRUE(std::any_of(cited.notes.begin(), cited.notes.end(), [](const std::string& n) {
    return n.find("above t_c/10") != std::string::npos && n.find("docs/accuracy.md") != std::string::npos;
  }));
  expect_refused({"run.dt_evidence=\"\""}, "run.dt_evidence", "must be a non-empty string");
  expect_refused({"run.dt_evidence=3"}, "run.dt_evidence", "must be a non-empty string");
}

TEST(CaseFile, RefusesABoxTooSmallForTheParticles) {
  expect_refused({"box.size=[0.044, 0.002, 0.12]"}, "box.size", "at least two particle diameters");
  expect_refused({"box.size=[0.044, 0.01]"}, "box.size", "must be an array of three numbers, in m");
}

TEST(CaseFile, ReportsEveryProblemAtOnceAndSyntaxErrorsWithLine) {
  const auto p = problems(valid_case, {"particles.density=-1", "material.friction=-1"});
  EXPECT_EQ(p.size(), 2u);
  const auto syntax = problems("[box]\nsize = [0.1, 0.1\n");
  ASSERT_EQ(syntax.size(), 1u);
  EXPECT_EQ(syntax[0].rfind("bad.toml:", 0), 0u);
  EXPECT_THAT(syntax[0], testing::ContainsRegex("^bad.toml:[23]:[0-9]+: "));
}

TEST(CaseFile, MissingFileIsNamed) {
  try {
    load_case("/nonexistent/case.toml");
    FAIL() << "accepted a missing file";
  } catch (const CaseError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/case.toml: cannot open the case file");
  }
}

}  // namespace
}  // namespace wetbed::io

namespace wetbed::io {
namespace {

// [liquid]: bad values refused with file, key and reason.
TEST(CaseFile, OverlapGuardDefaultsToFivePercent) {
  EXPECT_DOUBLE_EQ(load_case_text(valid_case, "a.toml").scene.max_overlap, 0.05);
  EXPECT_DOUBLE_EQ(load_case_text(valid_case, "a.toml", {"guards.max_overlap=0"}).scene.max_overlap, 0.0);
  expect_refused({"guards.max_overlap=1.5"}, "guards.max_overlap", "must lie in \\[0, 1\\)");
}

TEST(CaseFile, RefusesNonPhysicalLiquid) {
  expect_refused({"liquid.relative_volume=-1e-4"}, "liquid.relative_volume", "must lie in \\[0, 1\\)");
  expect_refused({"liquid.relative_volume=1.0"}, "liquid.relative_volume",
                 "must lie in \\[0, 1\\).*got 1\\)");
  expect_refused({"liquid.surface_tension=-0.07"}, "liquid.surface_tension", "must be >= 0 N/m");
  expect_refused({"liquid.viscosity=-1e-3"}, "liquid.viscosity", "must be >= 0 Pa s");
  expect_refused({"liquid.contact_angle=-0.1"}, "liquid.contact_angle", "must lie in \\[0, pi/2\\] rad");
  expect_refused({"liquid.contact_angle=1.6"}, "liquid.contact_angle",
                 "must lie in \\[0, pi/2\\] rad \\(got 1.6\\)");
  expect_refused({"liquid.h_min=0"}, "liquid.h_min", "must be > 0 m");
  expect_refused({"liquid.formation=\"always\""}, "liquid.formation",
                 "must be one of \"paper\", \"contact\"");
  expect_refused({"liquid.lubrication_radius=\"half\""}, "liquid.lubrication_radius",
                 "must be one of \"paper\", \"reduced\"");
  expect_refused({"liquid.bridge_volume_fraction=0"}, "liquid.bridge_volume_fraction",
                 "must lie in \\(0, 0.5\\]");
  expect_refused({"liquid.bridge_volume_fraction=0.6"}, "liquid.bridge_volume_fraction", "got 0.6\\)");
}

// The bridge volume fraction (MODEL.md 9): the paper's 1/12 by default, with the bits of
// the division by 12 it replaces; LIGGGHTS' 5 % of both particles' liquid as 0.05.
TEST(CaseFile, BridgeVolumeFractionSetsTheBridgeVolumes) {
  const ResolvedCase paper = load_case_text(valid_case, "wet.toml", {"liquid.relative_volume=1e-4"});
  EXPECT_EQ(paper.scene.liquid.bridge_volume_fraction, 1.0 / 12.0);
  const BridgeConstants c = BridgeConstants::from(paper.scene.liquid);
  const double r = 0.6e-3, v_liq = c.particle_liquid(r);
  EXPECT_EQ(c.pair_volume(r, r), (v_liq + v_liq) / 12.0);
  EXPECT_EQ(c.wall_volume(r), v_liq / 12.0);
  // The resolved case, read again, gives the same bits.
  const ResolvedCase again = load_case_text(paper.resolved_toml, "resolved.toml");
  EXPECT_EQ(BridgeConstants::from(again.scene.liquid).pair_volume(r, r), c.pair_volume(r, r));
  const ResolvedCase ligggths = load_case_text(
      valid_case, "wet.toml", {"liquid.relative_volume=1e-4", "liquid.bridge_volume_fraction=0.05"});
  const BridgeConstants l = BridgeConstants::from(ligggths.scene.liquid);
  EXPECT_NEAR(l.pair_volume(r, r), 0.05 * 2.0 * v_liq, 1e-15 * v_liq);
  EXPECT_NEAR(l.wall_volume(r), 0.05 * v_liq, 1e-15 * v_liq);
}

// A stopped run continues under a build that added a key (its default keeps the earlier
// behaviour): the run's recorded case, without the key, is the same case; a recorded case
// that differs in a value, or names the key with another value, is not.
TEST(CaseFile, ARecordedCaseWithoutANewKeyIsTheSameCase) {
  const ResolvedCase now = load_case_text(valid_case, "wet.toml", {"liquid.relative_volume=1e-4"});
  const std::string key = "bridge_table = false\n";
  const std::size_t at = now.resolved_toml.find(key);
  ASSERT_NE(at, std::string::npos) << now.resolved_toml;
  std::string older = now.resolved_toml;
  older.erase(at, key.size());
  EXPECT_TRUE(same_resolved_case(now.resolved_toml, now));
  EXPECT_TRUE(same_resolved_case(older, now));
  std::string other = now.resolved_toml;
  other.replace(at, key.size(), "bridge_table = true\n");
  EXPECT_FALSE(same_resolved_case(other, now));
  const ResolvedCase wetter = load_case_text(valid_case, "wet.toml", {"liquid.relative_volume=1e-3"});
  EXPECT_FALSE(same_resolved_case(wetter.resolved_toml, now));
  EXPECT_FALSE(same_resolved_case("not = [toml", now));
}

// A run note where the wall bridges' H_cr <= H_min (MODEL.md 2): at V* = 1e-5 their
// rupture distance (V_lb = V_liq/12: H_cr = (pi d^3/6 1e-5 / 12)^(1/3) = 9.1 um) lies below
// the 10 um H_min, the pair's (11.5 um) above; at V* = 1e-4 both lie above. An H_min at or
// above the pair bridges' H_cr is refused (no bridge would act outside the clamp).
TEST(CaseFile, NotesBridgesThatRuptureInsideHmin) {
  auto notes_with = [](const std::string& v, const char* what) {
    const ResolvedCase rc = load_case_text(valid_case, "wet.toml", {"liquid.relative_volume=" + v});
    int n = 0;
    for (const auto& note : rc.notes)
      n += note.find(std::string("the ") + what + " rupture distance") != std::string::npos;
    return n;
  };
  EXPECT_EQ(notes_with("1e-5", "particle-wall"), 1);
  EXPECT_EQ(notes_with("1e-5", "particle-particle"), 0);
  EXPECT_EQ(notes_with("1e-4", "particle-wall"), 0);
  EXPECT_EQ(notes_with("1e-5", "particle-particle"), 0);
  expect_refused({"liquid.relative_volume=1e-5", "liquid.h_min=2e-5"}, "liquid.h_min",
                 "not below the pair bridges' rupture distance H_cr = 1.1[0-9]*e-05 m");
  expect_refused({"liquid.relative_volume=1e-4", "liquid.h_min=1e300"}, "liquid.h_min",
                 "1e\\+300 m is not below");
}

// The pendular bridge model's bound (MODEL.md 2): a half-filling angle at contact
// phi = (4 V/(pi R^3))^(1/4) = (8 V*/9)^(1/4) with 12 half-bridges, refused above 30
// degrees (V* > 9/8 (pi/6)^4 = 0.0847), warned above 15 degrees (V* > 0.0053).
TEST(CaseFile, RefusesBridgesBeyondThePendularRegime) {
  expect_refused({"liquid.relative_volume=0.999"}, "liquid.relative_volume",
                 "half-filling angle of 56 degrees.*below 30 degrees.*V\\* < 0.085");
  expect_refused({"liquid.relative_volume=0.086"}, "liquid.relative_volume", "of 30 degrees");
  EXPECT_TRUE(problems(valid_case, {"liquid.relative_volume=0.084"}).empty());
  const ResolvedCase big = load_case_text(valid_case, "wet.toml", {"liquid.relative_volume=0.01"});
  ASSERT_EQ(big.warnings.size(), 1u);
  EXPECT_THAT(big.warnings[0], testing::HasSubstr("fill 18 degrees"));
  EXPECT_TRUE(load_case_text(valid_case, "wet.toml", {"liquid.relative_volume=0.005"}).warnings.empty());
  // With half the liquid per bridge the bound doubles.
  EXPECT_TRUE(
      problems(valid_case, {"liquid.relative_volume=0.15", "liquid.bridge_volume_fraction=0.04"}).empty());
}

TEST(CaseFile, LiquidDefaultsFollowModelMd) {
  const ResolvedCase dry = load_case_text(valid_case, "dry.toml");
  EXPECT_FALSE(dry.scene.liquid.wet());
  const ResolvedCase wet = load_case_text(valid_case, "wet.toml", {"liquid.relative_volume=1e-4"});
  const Liquid& q = wet.scene.liquid;
  EXPECT_TRUE(q.wet());
  EXPECT_EQ(q.surface_tension, 0.0728);
  EXPECT_EQ(q.contact_angle, 0.0);
  EXPECT_EQ(q.viscosity, 1.0e-3);
  EXPECT_EQ(q.h_min, 1.0e-5);
  EXPECT_EQ(q.formation, BridgeFormation::Paper);
  EXPECT_EQ(q.lubrication_radius, LubricationRadius::Paper);
  EXPECT_NE(wet.resolved_toml.find("[liquid]"), std::string::npos);
  EXPECT_NE(wet.resolved_toml.find("relative_volume = 1e-04"), std::string::npos);
  // Water's lubrication is slower than the contact: dt stays t_c/20 of the contact.
  EXPECT_EQ(wet.scene.dt, dry.scene.dt);
  EXPECT_EQ(wet.scene.dt_bound, TimeStepBound::Contact);
}

// A viscous liquid with explicit lubrication makes the viscous force the fastest time scale: the
// automatic dt follows it (10 m_eff/c_n at H_min, MODEL.md 6 in spirit), and an explicit
// dt above its stability limit 2 m_eff/c_n is refused.
TEST(CaseFile, ViscousLiquidBoundsTheTimeStep) {
  // With explicit lubrication the viscous force bounds the step (10 m_eff/c_n(H_min)/20).
  const double r = 0.6e-3, m = 1000.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double c_n = 6.0 * std::numbers::pi * 1.0 * r * r / 1e-5;  // mu = 1 Pa s
  const ResolvedCase rc =
      load_case_text(valid_case, "honey.toml",
                     {"liquid.relative_volume=1e-4", "liquid.viscosity=1.0", "liquid.lubrication=explicit"});
  EXPECT_EQ(rc.scene.dt_bound, TimeStepBound::Viscous);
  EXPECT_FALSE(rc.scene.liquid.implicit_lubrication);
  EXPECT_NEAR(rc.scene.dt, 10.0 * 0.5 * m / c_n / 20.0, 1e-12 * rc.scene.dt);
  expect_refused(
      {"liquid.relative_volume=1e-4", "liquid.viscosity=1.0", "liquid.lubrication=explicit", "run.dt=2e-6"},
      "run.dt", "above the stability bound .*lubrication");
}

TEST(CaseFile, AutoLubricationGoesImplicitOnlyWhenTheViscousBoundWouldBind) {
  // mu = 1 Pa s: implicit, and the step is the contact's t_c/20 (with a note saying why).
  const ResolvedCase honey =
      load_case_text(valid_case, "honey.toml", {"liquid.relative_volume=1e-4", "liquid.viscosity=1.0"});
  EXPECT_TRUE(honey.scene.liquid.implicit_lubrication);
  EXPECT_EQ(honey.scene.dt_bound, TimeStepBound::Contact);
  const ResolvedCase dry = load_case_text(valid_case, "dry.toml");
  EXPECT_DOUBLE_EQ(honey.scene.dt, dry.scene.dt);
  bool noted = false;
  for (const auto& n : honey.notes) noted |= n.find("lubrication implicit") != std::string::npos;
  EXPECT_TRUE(noted);
  // Water (the paper's): explicit, as before.
  const ResolvedCase water = load_case_text(valid_case, "water.toml", {"liquid.relative_volume=1e-4"});
  EXPECT_FALSE(water.scene.liquid.implicit_lubrication);
  // Asked for: implicit even for water.
  const ResolvedCase asked = load_case_text(valid_case, "water.toml",
                                            {"liquid.relative_volume=1e-4", "liquid.lubrication=implicit"});
  EXPECT_TRUE(asked.scene.liquid.implicit_lubrication);
}

}  // namespace
}  // namespace wetbed::io

namespace wetbed::io {
namespace {

const std::string gas_case = valid_case + R"(
[gas]
cells = [12, 3, 24]
superficial_velocity = 0.9
)";

TEST(CaseFile, GasDefaultsFollowModelMd) {
  const ResolvedCase rc = load_case_text(gas_case, "gas.toml");
  const Gas& g = rc.scene.gas;
  EXPECT_TRUE(g.enabled);
  EXPECT_EQ(g.cells[0], 12);
  EXPECT_EQ(g.cells[2], 24);
  EXPECT_DOUBLE_EQ(g.density, 1.205);
  EXPECT_DOUBLE_EQ(g.viscosity, 1.8e-5);
  EXPECT_DOUBLE_EQ(g.dt, 1e-4);
  EXPECT_DOUBLE_EQ(g.eps_min, 0.3);
  EXPECT_EQ(g.drag, DragLaw::Paper);
  EXPECT_EQ(g.void_fraction, VoidFraction::Trilinear);
  EXPECT_FALSE(g.free_slip_y);
  EXPECT_DOUBLE_EQ(g.max_cfl, 0.5);
  EXPECT_DOUBLE_EQ(g.superficial_velocity(3.0), 0.9);
  // t_c/20 = 3.7355e-6 s is rounded down to 1e-4/27 so that 27 steps make a gas step.
  EXPECT_EQ(g.substeps, 27);
  EXPECT_DOUBLE_EQ(rc.scene.dt, 1e-4 / 27);
  // Without [gas] there is none.
  EXPECT_FALSE(load_case_text(valid_case, "dry.toml").scene.gas.enabled);
}

TEST(CaseFile, InflowScheduleIsPiecewiseLinear) {
  const ResolvedCase rc = load_case_text(
      valid_case + "[gas]\ncells = [12, 3, 24]\ninflow = [[0.0, 0.9], [15.0, 0.9], [25.0, 0.0]]\n",
      "ramp.toml");
  const Gas& g = rc.scene.gas;
  EXPECT_DOUBLE_EQ(g.superficial_velocity(10.0), 0.9);
  EXPECT_DOUBLE_EQ(g.superficial_velocity(20.0), 0.45);
  EXPECT_DOUBLE_EQ(g.superficial_velocity(30.0), 0.0);
}

TEST(CaseFile, RefusesBadGasInput) {
  auto refused = [](const std::string& extra, const std::string& key, const std::string& reason) {
    const auto p = problems(valid_case + "[gas]\n" + extra);
    ASSERT_EQ(p.size(), 1u) << extra << (p.empty() ? ": accepted" : ": " + p[0]);
    EXPECT_EQ(p[0].rfind("bad.toml: " + key, 0), 0u) << p[0];
    EXPECT_THAT(p[0], testing::ContainsRegex(reason));
  };
  refused("superficial_velocity = 0.9\n", "gas.cells", "is required");
  refused("cells = [12, 3]\n", "gas.cells", "three integers");
  refused("cells = [12, 1, 24]\n", "gas.cells", "three integers >= 2");
  refused("cells = [100, 3, 24]\n", "gas.cells", "smaller than a particle");
  refused("cells = [12, 3, 24]\nviscosity = -1.0\n", "gas.viscosity", "must be > 0");
  refused("cells = [12, 3, 24]\neps_min = 1.5\n", "gas.eps_min", "must lie in");
  refused("cells = [12, 3, 24]\ndrag = \"stokes\"\n", "gas.drag", "must be one of");
  refused("cells = [12, 3, 24]\ninflow = [[1.0, 0.9], [0.5, 0.0]]\n", "gas.inflow", "increasing times");
  refused("cells = [12, 3, 24]\ninflow = [[0.0, 0.9]]\nsuperficial_velocity = 0.9\n", "gas.inflow",
          "not both");
  refused("cells = [12, 3, 24]\nsolverr = \"cg\"\n", "gas.solverr", "did you mean gas.solver");
  refused("cells = [12, 3, 24]\nmax_cfl = -0.5\n", "gas.max_cfl", "must be >= 0");
  // A given particle step must divide the gas step.
  const auto p = problems(gas_case, {"run.dt=3e-6"});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_THAT(p[0], testing::ContainsRegex("bad.toml: run.dt \\(from --set\\): .*whole number"));
  EXPECT_TRUE(problems(gas_case, {"run.dt=2.5e-6"}).empty());
  // Tiny light spheres relax to the gas within ~1e-5 s: a gas step of 1e-4 s is refused.
  const auto q = problems(gas_case, {"particles.diameter=2e-5", "particles.count=10"});
  ASSERT_EQ(q.size(), 1u);
  EXPECT_THAT(q[0], testing::ContainsRegex("bad.toml: gas.dt: .*drag relaxation time"));
}

}  // namespace
}  // namespace wetbed::io

namespace wetbed::io {
namespace {

// The vibrating floor (the protocol's vib segment): resolved into the scene; refused where the
// engine cannot honour it, naming the key.
TEST(CaseFile, FloorVibrationResolvesAndIsRefusedWhereItCannotWork) {
  const ResolvedCase rc = load_case_text(
      valid_case, "vib.toml",
      {"walls.vibration_amplitude=3e-4", "walls.vibration_period=0.02", "walls.vibration_start=0.1"});
  EXPECT_EQ(rc.scene.floor_vibration.amplitude, 3e-4);
  EXPECT_EQ(rc.scene.floor_vibration.period, 0.02);
  EXPECT_EQ(rc.scene.floor_vibration.start, 0.1);
  EXPECT_FALSE(load_case_text(valid_case, "still.toml").scene.floor_vibration.enabled());
  expect_refused({"walls.vibration_amplitude=3e-4"}, "walls.vibration_period", "is required");
  expect_refused(
      {"walls.vibration_amplitude=3e-4", "walls.vibration_period=0.02", "walls.vibration_start=-1"},
      "walls.vibration_start", "must be >= 0 s");
  expect_refused({"walls.vibration_amplitude=0.03", "walls.vibration_period=0.02"},
                 "walls.vibration_amplitude", "too large for the box");
  expect_refused({"walls.vibration_period=0.02"}, "walls.vibration_period",
                 "needs walls.vibration_amplitude > 0");
  expect_refused(
      {"walls.vibration_amplitude=3e-4", "walls.vibration_period=0.02", "liquid.relative_volume=1e-4"},
      "walls.vibration_amplitude", "dry scenes without gas only");
}

}  // namespace
}  // namespace wetbed::io

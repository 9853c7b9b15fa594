// The scenario loader, the run loop and its files: bad input gives one clear
// message (file, line, key, value, expectation) and exit code 2; runs are
// bitwise deterministic for a thread count; a resumed run equals an
// uninterrupted one bitwise; the mass ledger closes with inlets, outlets and
// particles that leave the domain.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "app/runner.hpp"
#include "app/health.hpp"
#include "io/run_output.hpp"
#include "app/scenario.hpp"
#include "dem/simulation.hpp"
#include "machine/mass_properties.hpp"
#include "hdf5.h"

namespace fs = std::filesystem;
using augur::app::parse_scenario;
using augur::app::Scenario;
using augur::app::ScenarioError;

namespace {

// A small valid scenario; tests replace one line at a time.
const std::string kBase = R"(augur: 1
name: base
seed: 3
time:
  end_s: 0.01
  rayleigh_fraction: 0.2
contact: {normal: hertz, damping: restitution, tangential: mindlin, rolling: none}
materials:
  - name: grains
    youngs_modulus_Pa: 5.0e6
    poisson_ratio: 0.3
    density_kg_m3: 1000
interactions:
  default: {friction: 0.5, restitution: 0.5}
domain:
  lo_m: [0, 0, 0]
  hi_m: [0.02, 0.02, 0.04]
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - name: bed
    region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}}
    count: 300
    material: grains
    size: {diameter_m: 0.002}
    pattern: random
    velocity_jitter_m_s: 0.1
output:
  snapshot_interval_s: 0.005
  series_interval_s: 0.001
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in the base scenario");
  return text.replace(at, from.size(), to);
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("augur_test_app_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string error_of(const std::string& text, const std::string& path = "case.yaml",
                     const std::vector<std::string>& sets = {}) {
  try {
    parse_scenario(text, path, sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

struct BadCase {
  const char* what;
  std::string from, to;       // edit of the base scenario
  std::string expect;         // regular expression the message must match
};

// One row per kind of bad input.  Each message must name the file and line,
// the key and the value, and say what is expected.
TEST(ScenarioLoader, BadInputsGiveOneClearMessage) {
  const std::vector<BadCase> cases = {
      {"unknown key", "seed: 3", "seed: 3\nsede: 4", R"(^case\.yaml:4: sede: unknown key; expected one of .*seed)"},
      // the run name names the folder runs/<name> (issue 8 part 3, item 6)
      {"run name leaving runs/", "name: base", "name: ../../esc",
       R"(^case\.yaml:2: name: '\.\./\.\./esc'; expected a run name of letters, digits and _ \. \+ - other than '\.' and '\.\.' \(it names the folder runs/<name>\))"},
      {"empty run name", "name: base", "name: ''", R"(^case\.yaml:2: name: ''; expected a run name of letters)"},
      {"run name '..'", "name: base", "name: ..", R"(^case\.yaml:2: name: '\.\.'; expected a run name of letters)"},
      {"Latin-1 run name", "name: base", "name: caf\xe9", R"(^case\.yaml:2: name: .*; expected a run name of letters)"},
      {"unknown nested key", "    poisson_ratio: 0.3", "    poisson_ratio: 0.3\n    poison: 1",
       R"(^case\.yaml:12: materials\[0\]\.poison: unknown key; expected one of .*poisson_ratio)"},
      {"wrong type", "  end_s: 0.01", "  end_s: soon", R"(^case\.yaml:5: time\.end_s: 'soon'; expected a number)"},
      {"steady window after the end", "  end_s: 0.01", "  end_s: 0.01\n  steady_from_s: 0.01",
       R"(^case\.yaml:\d+: time\.steady_from_s: '0\.01'; expected a start of the steady-state window in \[0, end_s\))"},
      {"wrong type list", "lo_m: [0, 0, 0]\n  hi_m", "lo_m: 0\n  hi_m", R"(^case\.yaml:16: domain\.lo_m: '0'; expected a list of three numbers)"},
      {"missing required", "    density_kg_m3: 1000\n", "",
       R"(^case\.yaml:9: materials\[0\]\.density_kg_m3: \(nothing\); expected a number \(required\))"},
      {"missing section", "domain:\n  lo_m: [0, 0, 0]\n  hi_m: [0.02, 0.02, 0.04]\n", "",
       R"(^case\.yaml:1: domain: \(nothing\); expected a mapping \(required\))"},
      {"missing version", "augur: 1\n", "", R"(augur: \(nothing\); expected the scenario format version)"},
      {"restitution above 1", "restitution: 0.5}", "restitution: 1.5}",
       R"(^case\.yaml:14: interactions\.default\.restitution: '1\.5'; expected a coefficient of restitution in \(0, 1\])"},
      {"restitution zero", "restitution: 0.5}", "restitution: 0}", R"(restitution: '0'; expected a coefficient of restitution in \(0, 1\])"},
      {"poisson 0.5", "poisson_ratio: 0.3", "poisson_ratio: 0.5",
       R"(^case\.yaml:11: materials\[0\]\.poisson_ratio: '0\.5'; expected a Poisson ratio in \(-1, 0\.5\))"},
      {"poisson -1", "poisson_ratio: 0.3", "poisson_ratio: -1", R"(poisson_ratio: '-1'; expected a Poisson ratio in \(-1, 0\.5\))"},
      {"negative diameter", "diameter_m: 0.002", "diameter_m: -0.002",
       R"(^case\.yaml:25: fill\[0\]\.size\.diameter_m: '-0\.002'; expected a diameter > 0)"},
      {"zero diameter", "diameter_m: 0.002", "diameter_m: 0", R"(fill\[0\]\.size\.diameter_m: '0'; expected a diameter > 0)"},
      {"zero modulus", "youngs_modulus_Pa: 5.0e6", "youngs_modulus_Pa: 0",
       R"(^case\.yaml:10: materials\[0\]\.youngs_modulus_Pa: '0'; expected a Young's modulus > 0 \(Pa\))"},
      {"negative density", "density_kg_m3: 1000", "density_kg_m3: -5",
       R"(^case\.yaml:12: materials\[0\]\.density_kg_m3: '-5'; expected a density > 0)"},
      {"step over the bound", "  rayleigh_fraction: 0.2", "  step_s: 1.0e-4",
       R"(^case\.yaml:6: time\.step_s: '1\.0e-4'; expected a time step in \(0, .*\] s; the bound is min\(0\.5 t_R, t_H/10\) = .* Rayleigh time)"},
      {"fraction over the bound", "  rayleigh_fraction: 0.2", "  rayleigh_fraction: 0.9",
       R"(time\.rayleigh_fraction: '0\.9'; expected a fraction in \(0, 0\.5\] of the Rayleigh time)"},
      {"both step forms", "  rayleigh_fraction: 0.2", "  rayleigh_fraction: 0.2\n  step_s: 1.0e-6",
       R"(time\.step_s: '1\.0e-6'; expected exactly one of step_s)"},
      {"unknown material", "    material: grains\n    size", "    material: sand\n    size",
       R"(^case\.yaml:24: fill\[0\]\.material: 'sand'; expected a material defined under materials: grains)"},
      {"unknown contact law", "normal: hertz", "normal: hertzian", R"(contact\.normal: 'hertzian'; expected one of hertz)"},
      {"duplicate material", "interactions:", "  - {name: grains, youngs_modulus_Pa: 1.0e6, poisson_ratio: 0.3, density_kg_m3: 1}\ninteractions:",
       R"(^case\.yaml:13: materials\[1\]\.name: 'grains'; expected a material name not used before)"},
      {"bad domain", "hi_m: [0.02, 0.02, 0.04]\nwalls", "hi_m: [0.02, -0.02, 0.04]\nwalls",
       R"(domain\.hi_m: a list; expected every component larger than lo_m's)"},
      {"count and mass", "    count: 300", "    count: 300\n    mass_kg: 1", R"(fill\[0\]\.count: '300'; expected exactly one of count)"},
      {"mesh without unit", "walls:\n", "walls:\n  - {name: m, type: mesh, material: grains, file: floor.stl}\n",
       R"(walls\[0\]\.unit_scale: \(nothing\); expected a number \(required\): a factor > 0 from file units to metres .*carry no units)"},
      {"missing mesh", "walls:\n", "walls:\n  - {name: m, type: mesh, material: grains, file: nowhere.stl, unit_scale: 0.001}\n",
       R"(^case\.yaml:19: walls\[0\]\.file: 'nowhere\.stl'; expected a readable mesh or CAD file .*(does not exist|no such))"},
      {"yaml syntax", "  end_s: 0.01", "  end_s: [0.01", R"(^case\.yaml:\d+: not valid YAML)"},
      {"deep nesting", "seed: 3", "seed: " + std::string(200, '['), R"(nesting deeper than 64 levels)"},
      // a region wholly on a wall's solid side: nothing can be placed there (issue 10 item 5)
      {"fill behind a plane", "walls:\n",
       "walls:\n  - {name: lid, type: plane, material: grains, point_m: [0, 0, 0.05], normal: [0, 0, 1]}\n",
       R"(^case\.yaml:\d+: fill\[0\]\.region: .*expected a region on the particles' side of wall 'lid': every point of it lies on the wall's far side)"},
      {"tube with inside", "walls:\n",
       "walls:\n  - {name: t, type: cylinder, material: grains, axis_point_m: [0.01, 0.01, 0], radius_m: 0.005, thickness_m: 0.001, inside: true}\n",
       R"(^case\.yaml:\d+: walls\[0\]\.inside: .*no 'inside' with thickness_m: a tube has particles on both sides)"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(replace(kBase, c.from, c.to));
    EXPECT_TRUE(std::regex_search(msg, std::regex(c.expect))) << c.what << ":\n  got      " << msg << "\n  expected " << c.expect;
  }
}

// The base scenario with a parametric screw turned by a drive train.
const std::string kMachine = replace(replace(kBase, "walls:\n", R"(walls:
  - name: auger
    type: screw
    material: grains
    params: {outer_diameter_m: 0.016, shaft_diameter_m: 0.006, pitch_m: 0.012, flight_thickness_m: 0.002, length_m: 0.03,
             axis_point_m: [0.01, 0.01, 0.005], axis: [0, 0, 1]}
    motion: {type: external}
)"), "output:\n", R"(machine:
  shaft: {wall: auger, axis_point_m: [0.01, 0.01, 0], axis: [0, 0, -1], inertia_kg_m2: 1.0e-5}
  gearbox: {ratio: 10, efficiency: 0.9}
  coupling: {stiffness_Nm_rad: 1.0, damping_Nm_s_rad: 1.0e-4, interval_steps: 10}
  drive: {type: speed, rpm: 30, rotor_inertia_kg_m2: 1.0e-6}
output:
)");
const std::string kSpeedDrive = "drive: {type: speed, rpm: 30, rotor_inertia_kg_m2: 1.0e-6}";
std::string nameplate(const std::string& edit_from = "", const std::string& edit_to = "") {
  std::string np = "drive: {type: induction, nameplate: {power_W: 3730, voltage_V: 460, frequency_Hz: 60, poles: 4, "
                   "rated_speed_rpm: 1750, breakdown_torque_ratio: 2.5, locked_rotor_torque_ratio: 1.8, rated_current_A: 5.8, "
                   "rotor_inertia_kg_m2: 0.0131}}";
  return edit_from.empty() ? np : replace(np, edit_from, edit_to);
}

// Bad machine input (#4): each one message naming the key, its value and the fix.
TEST(ScenarioLoader, BadMachineInputsGiveOneClearMessage) {
  ASSERT_EQ(error_of(kMachine), "(no error)");
  const std::vector<BadCase> cases = {
      {"axis across the screw", "axis: [0, 0, -1], inertia", "axis: [0, 1, 0], inertia",
       R"(^case\.yaml:\d+: machine\.shaft\.axis: a list; expected the axis of wall 'auger' within 1 degree, but \[0, 1, 0\] is 90 degrees off the rotation axis found in its mesh \(through \[0\.01, 0\.01, 0\.005\] m along \[0, 0, 1\]\); set axis_point_m and axis to that axis)"},
      {"axis beside the screw", "axis_point_m: [0.01, 0.01, 0], axis: [0, 0, -1]", "axis_point_m: [0.012, 0.01, 0], axis: [0, 0, -1]",
       R"(machine\.shaft\.axis_point_m: a list; expected the axis of wall 'auger' within half the smallest particle radius \(0\.0005 m\), but the axis through \[0\.012, 0\.01, 0\] passes 0\.002 m \(at the wall's end\) from the rotation axis found in its mesh)"},
      {"gearbox ratio zero", "ratio: 10", "ratio: 0", R"(^case\.yaml:\d+: machine\.gearbox\.ratio: '0'; expected a gear ratio > 0 \(motor speed / shaft speed)"},
      {"gearbox ratio negative", "ratio: 10", "ratio: -10", R"(machine\.gearbox\.ratio: '-10'; expected a gear ratio > 0)"},
      {"breakdown torque below rated", kSpeedDrive, nameplate("breakdown_torque_ratio: 2.5", "breakdown_torque_ratio: 0.8"),
       R"(machine\.drive\.nameplate\.breakdown_torque_ratio: '0\.8'; expected T_b/T_N > 1: the breakdown torque above the rated torque)"},
      {"rated speed at synchronous", kSpeedDrive, nameplate("rated_speed_rpm: 1750", "rated_speed_rpm: 1800"),
       R"(^case\.yaml:\d+: machine\.drive\.nameplate\.rated_speed_rpm: '1800'; expected a consistent nameplate: .*below the synchronous speed 1800 rpm \(4 poles, 60 Hz\))"},
      {"rated speed above synchronous", kSpeedDrive, nameplate("rated_speed_rpm: 1750", "rated_speed_rpm: 1900"),
       R"(machine\.drive\.nameplate\.rated_speed_rpm: '1900'; expected a consistent nameplate: .*below the synchronous speed)"},
      {"locked-rotor torque zero", kSpeedDrive, nameplate("locked_rotor_torque_ratio: 1.8", "locked_rotor_torque_ratio: 0"),
       R"(machine\.drive\.nameplate\.locked_rotor_torque_ratio: '0'; expected T_LR/T_N > 0: a motor that starts)"},
      {"locked-rotor torque above breakdown", kSpeedDrive, nameplate("locked_rotor_torque_ratio: 1.8", "locked_rotor_torque_ratio: 3"),
       R"(machine\.drive\.nameplate\.locked_rotor_torque_ratio: '3'; expected a consistent nameplate: .*below the breakdown torque ratio 2\.5)"},
      {"rated speed missing", kSpeedDrive, nameplate("rated_speed_rpm: 1750, ", ""),
       R"(machine\.drive\.nameplate\.rated_speed_rpm: \(nothing\); expected a number \(required\): the rated speed)"},
      {"dc motor without its torque constant", kSpeedDrive, "drive: {type: dc, voltage_V: 12, resistance_ohm: 2}",
       R"(machine\.drive\.torque_constant_Nm_A: \(nothing\); expected a number \(required\))"},
      {"coupling too stiff for the interval", "stiffness_Nm_rad: 1.0,", "stiffness_Nm_rad: 1000.0,",
       R"(^case\.yaml:\d+: machine\.coupling\.interval_steps: '10'; expected an exchange interval short against the torsional mode: omega_c K dt = 1\.5\d* > 0\.2 .*; lower interval_steps to 1, lower stiffness_Nm_rad to 16\.\d*, or use type: rigid)"},
      {"rigid coupling with a stiffness", "coupling: {stiffness_Nm_rad", "coupling: {type: rigid, stiffness_Nm_rad",
       R"(machine\.coupling\.stiffness_Nm_rad: '1\.0'; expected no torsional parameters with type: rigid)"},
      {"inertia and density", "inertia_kg_m2: 1.0e-5}", "inertia_kg_m2: 1.0e-5, density_kg_m3: 7800}",
       R"(machine\.shaft\.density_kg_m3: '7800'; expected no density with inertia_kg_m2 given)"},
      {"screw too coarse for the particles", "axis: [0, 0, 1]}", "axis: [0, 0, 1], target_edge_m: 0.004}\n    # fine particles",
       R"(machine\.shaft\.wall: 'auger'; expected a mesh fine enough for the particles, but wall 'auger''s facets cut .* m inside its surface of revolution .*; refine it to edges <= )"},
  };
  for (const auto& c : cases) {
    std::string text = replace(kMachine, c.from, c.to);
    if (c.to.find("# fine particles") != std::string::npos) text = replace(text, "diameter_m: 0.002", "diameter_m: 0.0002");
    const std::string msg = error_of(text);
    EXPECT_TRUE(std::regex_search(msg, std::regex(c.expect))) << c.what << ":\n  got      " << msg << "\n  expected " << c.expect;
  }
}

// The shaft's inertia from its wall's closed mesh and a density (machine/mass_properties.hpp);
// an open mesh encloses no volume and is refused.
TEST(ScenarioLoader, MachineShaftInertiaFromMesh) {
  // a light screw (J ~ 3e-8 kg m^2 in water-dense material): a soft coupling keeps omega_c K dt small
  const std::string no_J = replace(replace(kMachine, ", inertia_kg_m2: 1.0e-5}", "}"), "stiffness_Nm_rad: 1.0,", "stiffness_Nm_rad: 0.001,");
  const Scenario a = parse_scenario(no_J, "case.yaml");
  const Scenario b = parse_scenario(replace(no_J, "axis: [0, 0, -1]}", "axis: [0, 0, -1], density_kg_m3: 7800}"), "case.yaml");
  ASSERT_TRUE(a.machine && b.machine);
  const auto& mesh = *a.model.walls[0].mesh;
  const auto mp = augur::machine::mesh_mass_properties(mesh.vertices(), mesh.triangles());
  const double J = augur::machine::moment_about_axis_kg_m2(mp, 1000, {0.01, 0.01, 0}, {0, 0, 1});
  EXPECT_NEAR(a.machine->train.screw_inertia_kg_m2, J, 1e-12 * J) << "default: the wall material's density";
  EXPECT_NEAR(b.machine->train.screw_inertia_kg_m2, 7.8 * J, 1e-12 * J);
  EXPECT_NEAR(b.machine->shaft_mass_kg, 7800 * mp.volume_m3, 1e-12);
  // a driven sheet (two triangles, open): no volume, no inertia
  const fs::path dir = scratch("open_shaft");
  std::ofstream(dir / "sheet.stl") << "solid s\nfacet normal 0 0 1\nouter loop\nvertex 2 2 10\nvertex 18 2 10\nvertex 18 18 10\n"
                                      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 2 2 10\nvertex 18 18 10\nvertex 2 18 10\n"
                                      "endloop\nendfacet\nendsolid s\n";
  std::string sheet = replace(no_J, "    type: screw\n", "    type: mesh\n    file: sheet.stl\n    unit_scale: 0.001\n");
  sheet = replace(sheet, "    params: {outer_diameter_m: 0.016, shaft_diameter_m: 0.006, pitch_m: 0.012, flight_thickness_m: 0.002, length_m: 0.03,\n"
                         "             axis_point_m: [0.01, 0.01, 0.005], axis: [0, 0, 1]}\n", "");
  const std::string msg = error_of(sheet, (dir / "case.yaml").string());
  EXPECT_TRUE(std::regex_search(msg, std::regex(R"(machine\.shaft\.inertia_kg_m2: \(nothing\); expected a closed mesh to compute the inertia from, but wall 'auger' has 4 edges without their opposite .*give inertia_kg_m2)")))
      << msg;
}

TEST(ScenarioLoader, BadMeshesAreNamed) {
  const fs::path dir = scratch("meshes");
  // garbage bytes: assimp cannot parse it
  std::ofstream(dir / "garbage.stl") << "this is not a mesh\n\x01\x02";
  // a degenerate triangle (all three vertices on a line)
  std::ofstream(dir / "degenerate.stl") << "solid d\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\n"
                                           "endloop\nendfacet\nendsolid d\n";
  // two triangles sharing an edge with the same orientation (inconsistent winding)
  std::ofstream(dir / "flipped.stl") << "solid f\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                                        "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n"
                                        "endloop\nendfacet\nendsolid f\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"garbage.stl", R"(walls\[0\]\.file: 'garbage\.stl'; expected a readable mesh or CAD file .*)"},
      {"degenerate.stl", R"(walls\[0\]\.file: 'degenerate\.stl'; expected a clean mesh, but .* degenerate)"},
      {"flipped.stl", R"(walls\[0\]\.file: 'flipped\.stl'; expected a clean mesh, but .*(winding|orient))"},
  };
  for (const auto& [file, expect] : cases) {
    const std::string text = replace(kBase, "walls:\n", "walls:\n  - {name: m, type: mesh, material: grains, file: " + file +
                                                            ", unit_scale: 0.001}\n");
    const std::string msg = error_of(text, (dir / "case.yaml").string());
    EXPECT_TRUE(std::regex_search(msg, std::regex(expect))) << file << ": " << msg;
    EXPECT_NE(msg.find("case.yaml:19"), std::string::npos) << msg;
  }
}

// Issue 8 part 3, items 4, 7 and 8: YAML that yaml-cpp accepts silently (a
// repeated key, a second document), a text far larger than a scenario, and
// meshes that cost unbounded memory or time or cannot be meant (a FIFO, a
// part 250 times the domain, a unit scale contradicting a STEP file's own).
TEST(ScenarioLoader, StrictYamlAndBoundedInputs) {
  const std::vector<BadCase> cases = {
      {"repeated key", "seed: 3", "seed: 3\nseed: 4",
       R"(^case\.yaml:4: seed: duplicate key \(first given at line 3; .*\); remove one of them)"},
      {"repeated nested key", "    poisson_ratio: 0.3", "    poisson_ratio: 0.3\n    poisson_ratio: 0.25",
       R"(^case\.yaml:12: materials\[0\]\.poisson_ratio: duplicate key \(first given at line 11)"},
      {"repeated key in a flow mapping", "restitution: 0.5}", "restitution: 0.5, friction: 0.2}",
       R"(^case\.yaml:14: interactions\.default\.friction: duplicate key \(first given at line 14)"},
      {"second document", "  series_interval_s: 0.001\n", "  series_interval_s: 0.001\n---\nseed: 5\n",
       R"(^case\.yaml:3[0-9]: a second YAML document \(after '---'\); a scenario is one document)"},
      {"a 2 MB scenario", "  series_interval_s: 0.001\n", "  series_interval_s: 0.001\n#" + std::string(2 << 20, 'x') + "\n",
       R"(^case\.yaml: 209\d{4} bytes; a scenario is at most 1024 kB)"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(replace(kBase, c.from, c.to));
    EXPECT_TRUE(std::regex_search(msg, std::regex(c.expect))) << c.what << ":\n  got      " << msg << "\n  expected " << c.expect;
  }
  // found by fuzz_scenario: yaml-cpp's event parser returns empty documents without end on ",<2"
  // (the strict check looped forever); the loader's own parse then says what is wrong
  EXPECT_NE(error_of(",<2").find("case.yaml:1: expected a mapping of keys"), std::string::npos) << error_of(",<2");
  // what stays valid: a document end marker, equal keys in different mappings
  EXPECT_EQ(error_of(kBase + "...\n"), "(no error)");
  EXPECT_EQ(error_of(replace(kBase, "restitution: 0.5}", "restitution: 0.5, rolling: {friction: 0.1}}")).find("duplicate"),
            std::string::npos);

  // meshes (walls[0] on line 19)
  const fs::path dir = scratch("bounded");
  ASSERT_EQ(mkfifo((dir / "pipe.stl").c_str(), 0600), 0);
  {  // a 10 mm cube written in millimetres
    std::ofstream f(dir / "cube_mm.stl");
    f << "solid c\n";
    const double q[8][3] = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {10, 10, 0}, {0, 0, 10}, {10, 0, 10}, {0, 10, 10}, {10, 10, 10}};
    const int t[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                          {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& tri : t) {
      f << "facet normal 0 0 0\nouter loop\n";
      for (int k : tri) f << "vertex " << q[k][0] << " " << q[k][1] << " " << q[k][2] << "\n";
      f << "endloop\nendfacet\n";
    }
    f << "endsolid c\n";
  }
  // the 190-byte PLY of the report: a header claiming 1e9 vertices (it took 11.8 GB)
  std::ofstream(dir / "huge.ply") << "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                                     "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                     "end_header\n" << std::string(40, '\0');
  const std::string step = std::string(AUGUR_SOURCE_DIR) + "/assets/screw_sample.step";
  const std::vector<std::pair<std::string, std::string>> meshes = {
      {"file: pipe.stl, unit_scale: 0.001", R"(walls\[0\]\.file: .*pipe\.stl.*(not a regular file|a folder or a device))"},
      {"file: cube_mm.stl, unit_scale: 1",
       R"(^.*case\.yaml:19: walls: 'm' \(cube_mm\.stl\): the mesh is 10 m across, 250 times the domain \(0\.04 m\): far larger than the domain; check unit_scale)"},
      {"file: huge.ply, unit_scale: 0.001",
       R"(walls\[0\]\.file: .*huge\.ply.*claims 1000000000 vertex, 1 face \(at least 12000000001 bytes\) but the file holds 40 bytes)"},
      {"file: " + step + ", unit_scale: 1",
       R"(walls\[0\]\.file: .*screw_sample\.step.*a unit scale of 1 m per unit \(unit_scale:, --unit\) contradicts the file's own unit \(0\.001 m\); STEP carries its units)"},
      {"file: " + step + ", deflection_m: 1.0e-9",
       R"(walls\[0\]\.file: .*screw_sample\.step.*a tessellation deflection of 1e-09 m would give about .* triangles \(more than 1000000\); give a deflection of at least)"},
  };
  for (const auto& [wall, expect] : meshes) {
    const std::string text =
        replace(kBase, "walls:\n", "walls:\n  - {name: m, type: mesh, material: grains, " + wall + "}\n");
    const auto t0 = std::chrono::steady_clock::now();
    const std::string msg = error_of(text, (dir / "case.yaml").string());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(std::regex_search(msg, std::regex(expect))) << wall << ":\n  got      " << msg << "\n  expected " << expect;
    EXPECT_NE(msg.find("case.yaml:19"), std::string::npos) << msg;
    EXPECT_LT(s, 60) << wall << ": refused only after " << s << " s";  // a hang guard, not a timing
  }
  // a unit scale equal to the STEP file's own (millimetres) is accepted
  const std::string same = replace(kBase, "walls:\n", "walls:\n  - {name: m, type: mesh, material: grains, file: " + step +
                                                          ", unit_scale: 0.001}\n");
  EXPECT_EQ(error_of(same, (dir / "case.yaml").string()).find("unit scale"), std::string::npos);
}

// Parametric screws and housings named in the scenario are built at load time;
// a mesh in the wrong unit is refused with the wall's line.
TEST(ScenarioLoader, ParametricGeometryAndMeshSize) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_conveyor.yaml";
  const Scenario sc = augur::app::load_scenario(file);
  ASSERT_GE(sc.model.walls.size(), 2u);
  EXPECT_EQ(sc.model.walls[0].kind, augur::dem::Wall::Kind::mesh);
  EXPECT_GT(sc.model.walls[0].mesh->num_triangles(), 1000u);
  EXPECT_EQ(sc.model.walls[0].mesh->num_open_edges(), 0);
  EXPECT_NEAR(sc.model.walls[0].mesh->bounds_hi().x - sc.model.walls[0].mesh->bounds_lo().x, 0.234, 1e-9);
  auto msg = [&](const std::vector<std::string>& sets) {
    try {
      augur::app::load_scenario(file, sets);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(msg({"walls[0].params.pitch_m=-1"}).find("walls[0].params"), std::string::npos);
  EXPECT_NE(msg({"walls[0].params.pich_m=0.05"}).find("pich_m"), std::string::npos);
  // found by the fuzzer: a housing a metre wide meshed at 4 mm (its end plates) took over 10 s
  EXPECT_NE(msg({"walls[1].params.clearance_m=1.004"}).find("too small for the housing size"), std::string::npos)
      << msg({"walls[1].params.clearance_m=1.004"});
  // found by the fuzzer: a number of starts far outside int was cast before the range check
  EXPECT_NE(msg({"walls[0].params.starts=1.0e108"}).find("must be 1, 2 or 3"), std::string::npos);
  // found by the fuzzer: a 1 m screw meshed at 4 mm took over 10 s to build; refused up front now
  EXPECT_NE(msg({"walls[0].params.outer_diameter_m=1.06"}).find("about 1e6 triangles): raise it"), std::string::npos)
      << msg({"walls[0].params.outer_diameter_m=1.06"});
  // the fish feeder's STL in metres instead of millimetres: 1000 times too large
  const std::string ff = std::string(AUGUR_SOURCE_DIR) + "/scenarios/fish_feeder.yaml";
  const std::string e1 = [&] {
    try {
      augur::app::load_scenario(ff, {"walls[0].unit_scale=1"});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  }();
  EXPECT_NE(e1.find("fish_feeder.yaml:24: walls: 'body'"), std::string::npos) << e1;
  EXPECT_NE(e1.find("far too large for the particles; check unit_scale"), std::string::npos) << e1;
}

TEST(ScenarioLoader, SetOverridesAndItsErrors) {
  const Scenario sc = parse_scenario(kBase, "case.yaml", {"time.end_s=0.02", "materials[0].poisson_ratio=0.25"});
  EXPECT_DOUBLE_EQ(sc.end_s, 0.02);
  EXPECT_DOUBLE_EQ(sc.steady_from_s, 0.01);  // default: the second half
  EXPECT_DOUBLE_EQ(parse_scenario(kBase, "case.yaml", {"time.steady_from_s=0.004"}).steady_from_s, 0.004);
  EXPECT_DOUBLE_EQ(sc.model.materials.material(0).poisson_ratio, 0.25);
  EXPECT_NE(error_of(kBase, "case.yaml", {"time.end_s=-1"}).find("--set time.end_s: time.end_s: '-1'; expected"), std::string::npos);
  EXPECT_NE(error_of(kBase, "case.yaml", {"tiem.end_s=1"}).find("the scenario has no 'tiem'"), std::string::npos);
  EXPECT_NE(error_of(kBase, "case.yaml", {"materials[3].poisson_ratio=0.2"}).find("no 'materials[3]'"), std::string::npos);
  EXPECT_NE(error_of(kBase, "case.yaml", {"noequals"}).find("expected key.path=value"), std::string::npos);
}

TEST(ScenarioLoader, DerivedTimeStep) {
  const Scenario sc = parse_scenario(kBase, "case.yaml");
  // t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu))
  const double G = 5e6 / 2.6, tR = M_PI * 0.001 * std::sqrt(1000 / G) / (0.1631 * 0.3 + 0.8766);
  EXPECT_NEAR(sc.step_bound.rayleigh_time_s, tR, 1e-12 * tR);
  EXPECT_NEAR(sc.model.dt_s, 0.2 * tR, 1e-12 * tR);
  EXPECT_LE(sc.model.dt_s, sc.step_bound.bound_s);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string run_to(const std::string& text, const fs::path& dir, int threads, std::int64_t interrupt_after = -1) {
  const Scenario sc = parse_scenario(text, (dir / "in.yaml").string());
  augur::app::RunOptions opt;
  opt.out_dir = dir.string();
  opt.threads = threads;
  opt.progress = false;
  opt.interrupt_after_steps = interrupt_after;
  const int rc = augur::app::run_scenario(sc, opt);
  EXPECT_EQ(rc, interrupt_after >= 0 ? augur::app::kExitInterrupted : augur::app::kExitOk);
  return slurp(dir / "summary.json");
}

std::string hash_of(const std::string& summary) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(summary, m, std::regex(R"re("state_hash": "([0-9a-f]+)")re")));
  return m.size() > 1 ? m[1].str() : "";
}

TEST(Run, BitwiseDeterministicPerThreadCount) {
  const std::string text = replace(kBase, "count: 300", "count: 600");
  const std::string h1a = hash_of(run_to(text, scratch("det1a"), 1));
  const std::string h1b = hash_of(run_to(text, scratch("det1b"), 1));
  const std::string h2a = hash_of(run_to(text, scratch("det2a"), 2));
  const std::string h2b = hash_of(run_to(text, scratch("det2b"), 2));
  EXPECT_EQ(h1a, h1b);
  EXPECT_EQ(h2a, h2b);
  EXPECT_EQ(slurp(scratch("det1a").parent_path() / "det2a" / "series.csv"),
            slurp(scratch("det1a").parent_path() / "det2b" / "series.csv"));
}

TEST(Run, ResumedRunEqualsUninterruptedBitwise) {
  for (int threads : {1, 2}) {
    const fs::path a = scratch("whole" + std::to_string(threads)), b = scratch("resumed" + std::to_string(threads));
    const std::string whole = run_to(kBase, a, threads);
    run_to(kBase, b, threads, 137);  // stop mid-run, between series rows
    EXPECT_NE(slurp(b / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
    augur::app::RunOptions opt;
    opt.threads = 0;  // the saved count
    opt.progress = false;
    ASSERT_EQ(augur::app::resume_run(b.string(), opt), augur::app::kExitOk);
    EXPECT_EQ(hash_of(whole), hash_of(slurp(b / "summary.json"))) << threads << " threads";
    EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv")) << threads << " threads";
    EXPECT_EQ(slurp(a / "run.xmf"), slurp(b / "run.xmf"));
  }
}

// Resume rebuilds the output from the checkpoint and what survived: with run.h5
// destroyed (it printed 40 lines of HDF5 diagnostics and failed before) and
// run.xmf gone, the resumed run still ends with the files of an uninterrupted one.
TEST(Run, ResumeRebuildsADestroyedRunH5) {
  const fs::path a = scratch("rebuild_whole"), b = scratch("rebuild_resumed");
  const std::string whole = run_to(kBase, a, 1);
  run_to(kBase, b, 1, 137);
  std::ofstream(b / "run.h5", std::ios::trunc) << "destroyed";
  fs::remove(b / "run.xmf");
  augur::app::RunOptions opt;
  opt.threads = 0;
  opt.progress = false;
  testing::internal::CaptureStderr();
  const int rc = augur::app::resume_run(b.string(), opt);
  const std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(rc, augur::app::kExitOk) << err;
  EXPECT_EQ(err.find("HDF5-DIAG"), std::string::npos) << err;
  EXPECT_EQ(hash_of(whole), hash_of(slurp(b / "summary.json")));
  EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv"));
  EXPECT_EQ(slurp(a / "run.xmf"), slurp(b / "run.xmf"));
  const hid_t f = H5Fopen((b / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  if (f >= 0) H5Fclose(f);
}

// With a drive train coupled to the drum, the checkpoint carries the Bullet
// state and the coupling's accumulators: the resumed run is still bitwise equal.
TEST(Run, MachineRunResumesBitwise) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/drum.yaml";
  const std::vector<std::string> sets = {"time.end_s=0.03", "fill[0].count=300", "machine.drive.start_s=0",
                                         "machine.drive.ramp_s=0.01", "output.series_interval_s=0.001"};
  // the demo's torsional coupling, and a rigid one (with a slip clutch)
  const std::string drum = slurp(file);
  for (const std::string coupling : {"", "  coupling: {type: rigid, interval_steps: 10, limiter: {type: slip_clutch, limit_Nm: 0.05}}\n"}) {
    const std::string text = coupling.empty() ? drum : replace(drum, "  coupling: {stiffness_Nm_rad: 20, damping_Nm_s_rad: 0.1, interval_steps: 10}\n", coupling);
    const Scenario sc = parse_scenario(text, file, sets);
    ASSERT_TRUE(sc.machine.has_value());
    EXPECT_EQ(sc.machine->train.coupling.compliant, coupling.empty());
    const fs::path a = scratch("machine_whole"), b = scratch("machine_resumed");
    augur::app::RunOptions opt;
    opt.progress = false;
    opt.threads = 1;
    opt.out_dir = a.string();
    ASSERT_EQ(augur::app::run_scenario(sc, opt), 0);
    opt.out_dir = b.string();
    opt.interrupt_after_steps = 777;  // not a multiple of the coupling interval
    ASSERT_EQ(augur::app::run_scenario(sc, opt), augur::app::kExitInterrupted);
    opt.interrupt_after_steps = -1;
    opt.threads = 0;
    ASSERT_EQ(augur::app::resume_run(b.string(), opt), 0);
    EXPECT_EQ(hash_of(slurp(a / "summary.json")), hash_of(slurp(b / "summary.json"))) << (coupling.empty() ? "torsional" : "rigid");
    EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv"));
  }
}

// inserted = present + discharged + lost, with an inlet, an outlet and an open side.
TEST(Run, MassLedgerCloses) {
  std::string text = replace(kBase, "walls:\n  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}\n",
                             "walls:\n  - {name: floor, type: plane, material: grains, point_m: [0, 0, 0.005], normal: [0.3, 0, 1]}\n"
                             "inlets:\n  - {name: feed, material: grains, mass_rate_kg_s: 0.005, size: {diameter_m: 0.002},\n"
                             "     region: {box: {lo_m: [0.002, 0.002, 0.03], hi_m: [0.018, 0.018, 0.038]}}}\n"
                             "outlets:\n  - {name: sink, region: {box: {lo_m: [0.0, 0.0, 0.0], hi_m: [0.02, 0.004, 0.04]}}}\n");
  text = replace(text, "  end_s: 0.01", "  end_s: 0.12");
  const fs::path d = scratch("ledger");
  const Scenario sc = parse_scenario(text, (d / "in.yaml").string());
  augur::dem::Simulation sim(sc.model, sc.seed);
  for (const auto& f : sc.fills) sim.fill(f);
  sim.run(std::llround(sc.end_s / sc.model.dt_s));
  const auto& L = sim.state().ledger;
  EXPECT_GT(L.discharged, 0);
  EXPECT_GT(L.lost, 0) << "particles slide off the tilted floor and leave the domain";
  // the inlet places what is due within one particle per step of backlog
  EXPECT_NEAR(L.inserted_kg, 300 * 1000 * M_PI / 6 * 8e-9 + 0.005 * 0.12, 0.005 * 0.12 * 0.05);
  EXPECT_NEAR(L.inserted_kg, sim.particle_mass_kg() + L.discharged_kg + L.lost_kg, 1e-12 * L.inserted_kg);
  EXPECT_EQ(L.inserted, static_cast<std::int64_t>(sim.state().particles.size()) + L.discharged + L.lost);
}

// A particle shot through a housing wall (it crosses the 2 mm wall between two
// steps) leaves the domain: the run reports it as lost mass in summary.json and
// warns at the end.  The same particle at 5 m/s stays inside: nothing is lost.
TEST(Run, ParticleThroughTheHousingIsCountedLost) {
  std::string text = replace(kBase, "  rayleigh_fraction: 0.2\n", "  rayleigh_fraction: 0.2\n  impact_speed_m_s: 1.0\n");
  text = replace(text, "  lo_m: [0, 0, 0]\n  hi_m: [0.02, 0.02, 0.04]\n", "  lo_m: [-0.03, -0.03, -0.01]\n  hi_m: [0.03, 0.03, 0.11]\ngravity_m_s2: [0, 0, 0]\n");
  text = replace(text, "  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}\n",
                 "  - {name: tube, type: housing, material: grains, params: {shape: tube, screw_outer_diameter_m: 0.03, clearance_m: 0.002,\n"
                 "     length_m: 0.1, wall_thickness_m: 0.002, axis_point_m: [0, 0, 0], axis: [0, 0, 1]}}\n");
  text = replace(text, "region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}}", "region: {box: {lo_m: [-0.002, -0.002, 0.048], hi_m: [0.002, 0.002, 0.052]}}");
  text = replace(text, "    count: 300\n", "    count: 1\n");
  // the lone particle is fired through the housing on purpose: the health checks of lost mass and speed would end
  // the run (HealthChecks.BlownUpRunsFailWithTheReason); here only the ledger is under test
  text += "health: {max_lost_fraction: 1e300, max_speed_ratio: 1e300}\n";
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  const double mass = 1000 * M_PI / 6 * 8e-9;
  for (double v : {500.0, 5.0}) {
    const fs::path d = scratch("lost" + std::to_string(static_cast<int>(v)));
    std::ofstream(d / "case.yaml") << replace(text, "velocity_jitter_m_s: 0.1", "velocity_m_s: [" + std::to_string(v) + ", 0, 0]");
    const int rc = std::system((augur + " run " + (d / "case.yaml").string() + " --out " + (d / "run").string() + " --quiet 2>" +
                                (d / "err.txt").string()).c_str());
    ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(d / "err.txt");
    const std::string sum = slurp(d / "run" / "summary.json"), err = slurp(d / "err.txt");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(sum, m, std::regex(R"re("lost_kg": ([-0-9.e+]+))re"))) << sum;
    const bool through = v > 100;
    EXPECT_NEAR(std::stod(m[1].str()), through ? mass : 0.0, 1e-9 * mass) << v << " m/s";
    EXPECT_EQ(err.find("1 particles (4.18879e-06 kg) left the domain and were counted as lost") != std::string::npos, through) << err;
  }
}

// The command line: exit codes and --help.
TEST(Cli, ExitCodesAndHelp) {
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  const fs::path d = scratch("cli");
  std::ofstream(d / "bad.yaml") << replace(kBase, "poisson_ratio: 0.3", "poisson_ratio: 0.7");
  auto rc = [&](const std::string& args) {
    const int s = std::system((augur + " " + args + " >" + (d / "out.txt").string() + " 2>&1").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  EXPECT_EQ(rc("--help"), 0);
  EXPECT_EQ(rc("run --help"), 0);
  EXPECT_EQ(rc("check --help"), 0);
  EXPECT_EQ(rc("bench --help"), 0);
  EXPECT_EQ(rc("bench settle --help"), 0);
  EXPECT_EQ(rc("bench threads --help"), 0);
  EXPECT_EQ(rc("bench perlite --help"), 0);
  EXPECT_EQ(rc("bench threads --frobnicate"), 2);
  EXPECT_EQ(rc("run " + (d / "bad.yaml").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("bad.yaml:11: materials[0].poisson_ratio: '0.7'; expected a Poisson ratio in (-1, 0.5)"),
            std::string::npos)
      << slurp(d / "out.txt");
  EXPECT_EQ(rc("run " + (d / "missing.yaml").string()), 2);
  EXPECT_EQ(rc("run --frobnicate"), 2);
  EXPECT_EQ(rc("frobnicate"), 2);
  EXPECT_EQ(rc("run --resume " + (d / "nothing").string()), 2);
  // --out '' is not a folder (issue 8 part 3, item 12)
  EXPECT_EQ(rc("run " + std::string(AUGUR_SOURCE_DIR) + "/scenarios/settle.yaml --out ''"), 2);
  EXPECT_NE(slurp(d / "out.txt").find("--out '': expected a folder"), std::string::npos) << slurp(d / "out.txt");
  // a run named by its file: the file name must be a usable folder name
  EXPECT_NE(error_of(replace(kBase, "name: base\n", ""), "my case.yaml")
                .find("my case.yaml: the file name gives the run name 'my case', which cannot name a folder: give name:"),
            std::string::npos)
      << error_of(replace(kBase, "name: base\n", ""), "my case.yaml");
  // a fill that cannot fit: exit 2 with the fill's line
  std::ofstream(d / "full.yaml") << replace(kBase, "count: 300", "count: 30000");
  EXPECT_EQ(rc("run " + (d / "full.yaml").string() + " --out " + (d / "full").string()), 2);
  EXPECT_NE(slurp(d / "out.txt").find("full.yaml:21: fill[0]: fill 'bed': placed only"), std::string::npos) << slurp(d / "out.txt");
}

// A real SIGTERM in the middle of a run: the run stops with exit code 130,
// run.h5 opens, and `--resume` finishes it with the uninterrupted result.
TEST(Cli, SigtermKeepsWhatWasComputed) {
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  const fs::path d = scratch("sigterm");
  std::ofstream(d / "case.yaml") << replace(kBase, "  end_s: 0.01", "  end_s: 1.0");
  const std::string out = (d / "run").string(), whole = (d / "whole").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // one thread in both runs (the default is the cores free at the start, which may differ between them)
    execl(augur.c_str(), augur.c_str(), "run", (d / "case.yaml").c_str(), "--out", out.c_str(), "--threads", "1", "--quiet",
          nullptr);
    _exit(99);
  }
  // signal once the run is well under way (some rows written), long before its end
  for (int k = 0; k < 3000; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream csv(fs::path(out) / "series.csv");
    int lines = 0;
    for (std::string l; std::getline(csv, l);) ++lines;
    if (lines > 60) break;
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130) << "the run finished before the signal; lengthen it";
  EXPECT_NE(slurp(fs::path(out) / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
  const hid_t f = H5Fopen((fs::path(out) / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << "run.h5 must be a valid HDF5 file after the interruption";
  if (f >= 0) H5Fclose(f);
  auto sh = [&](const std::string& args) {
    const int s = std::system((augur + " " + args + " --quiet >/dev/null 2>&1").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  ASSERT_EQ(sh("run --resume " + out), 0);
  ASSERT_EQ(sh("run " + (d / "case.yaml").string() + " --out " + whole + " --threads 1"), 0);
  EXPECT_EQ(hash_of(slurp(fs::path(out) / "summary.json")), hash_of(slurp(fs::path(whole) / "summary.json")));
  EXPECT_EQ(slurp(fs::path(out) / "series.csv"), slurp(fs::path(whole) / "series.csv"));
}


// SIGKILL at varied times of a real `augur run` that writes a snapshot every few
// steps: every kill leaves run.h5 openable with /particles listable, series.csv
// of complete rows, and `--resume` (from the last safety checkpoint) ends with
// the series of an uninterrupted run.  Returns {kill points, of which passed}.
std::pair<int, int> kill_and_resume(const std::string& tag, int points) {
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  const fs::path d = scratch(tag);
  std::ofstream(d / "case.yaml") << replace(replace(kBase, "  end_s: 0.01", "  end_s: 0.12"), "snapshot_interval_s: 0.005",
                                            "snapshot_interval_s: 0.0002");
  auto sh = [&](const std::string& args) {
    const int st = std::system((augur + " " + args + " --quiet >" + (d / "out.txt").string() + " 2>&1").c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  const auto t0 = std::chrono::steady_clock::now();
  // one thread in every run: the default is the cores free at each start, which may differ between them
  EXPECT_EQ(sh("run " + (d / "case.yaml").string() + " --out " + (d / "whole").string() + " --threads 1"), 0);
  const double whole_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string whole_csv = slurp(d / "whole" / "series.csv");
  int killed = 0, passed = 0, resumed = 0;
  for (int i = 0; i < points; ++i) {
    const fs::path out = d / ("kill" + std::to_string(i));
    const pid_t pid = fork();
    if (pid == 0) {
      execl(augur.c_str(), augur.c_str(), "run", (d / "case.yaml").c_str(), "--out", out.c_str(), "--quiet",
            "--threads", "1", "--checkpoint-every", "1", nullptr);
      _exit(99);
    }
    // kill times spread over the run (golden-ratio sequence)
    const double at_s = 0.1 + 0.9 * whole_s * std::fmod(0.618034 * (i + 1), 1.0);
    std::this_thread::sleep_for(std::chrono::duration<double>(at_s));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFSIGNALED(status)) continue;  // it finished first: not a kill point
    ++killed;
    std::string why;
    if (fs::exists(out / "run.h5")) {
      const hid_t f = H5Fopen((out / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      H5G_info_t gi{};
      if (f < 0) why = "run.h5 does not open";
      else if (H5Gget_info_by_name(f, "/particles", &gi, H5P_DEFAULT) < 0) why = "/particles cannot be listed";
      if (f >= 0) H5Fclose(f);
      const std::string csv = slurp(out / "series.csv");
      const std::size_t cut = csv.rfind('\n');
      if (cut != std::string::npos && whole_csv.compare(0, cut + 1, csv, 0, cut + 1) != 0) why += " series.csv rows differ";
    }
    if (fs::exists(out / "checkpoint.bin")) {
      if (sh("run --resume " + out.string()) != 0) why += " resume failed: " + slurp(d / "out.txt");
      else if (slurp(out / "series.csv") != whole_csv) why += " resumed series.csv differs";
      ++resumed;
    } else {  // killed before its first checkpoint: resume refuses with one message
      if (sh("run --resume " + out.string()) != 2) why += " resume without a checkpoint did not exit 2";
    }
    EXPECT_EQ(why, "") << tag << " kill point " << i << " at " << at_s << " s";
    passed += why.empty();
  }
  std::printf("%s: %d of %d kill points passed (%d resumed from a checkpoint); the whole run took %.2f s\n", tag.c_str(),
              passed, killed, resumed, whole_s);
  EXPECT_GT(resumed, 0) << "no kill point came after a checkpoint";
  EXPECT_GE(killed, points / 2) << "most runs ended before their kill time";
  return {killed, passed};
}

TEST(Cli, SigkillDuringARunKeepsItResumable) {
  const auto [killed, passed] = kill_and_resume("sigkill", 6);
  EXPECT_EQ(passed, killed);
}

// the same at 40 kill points (validation label: about 40 runs)
TEST(CliValidation, SigkillAtFortyPointsKeepsTheRunResumable) {
  const auto [killed, passed] = kill_and_resume("sigkill40", 40);
  EXPECT_EQ(passed, killed);
}

// --- health checks (issue 8 part 3, item 3) ------------------------------------

// Each check fires on its own breach, names itself and the limit, and a healthy row passes.
TEST(HealthChecks, EachCheckFiresOnItsBreachOnly) {
  using augur::app::HealthLimits;
  using augur::app::HealthMonitor;
  using augur::app::HealthRow;
  const std::vector<std::string> names{"time_s", "kinetic_energy_J"};
  const std::vector<double> good{0.1, 2.0};
  auto row = [&] {
    HealthRow r;
    r.step = 7;
    r.time_s = 0.1;
    r.names = names;
    r.values = good;
    r.max_overlap_ratio = 0.01;
    r.lost_kg = 0.001;
    r.inserted_kg = 1;
    r.energy_residual_J = 0.01;
    r.energy_gross_J = 1;
    r.max_speed_m_s = 1;
    r.fastest = "surface of wall 'screw'";
    return r;
  };
  HealthMonitor m(HealthLimits{}, 10.0);
  EXPECT_FALSE(m.check(row()).has_value());
  struct Breach {
    const char* check;
    std::function<void(HealthRow&)> edit;
    const char* says;
  };
  const std::vector<double> nan_row{0.1, NAN};
  const std::vector<Breach> breaches{
      {"non_finite", [&](HealthRow& r) { r.values = nan_row; }, "kinetic_energy_J is nan"},
      {"overlap", [](HealthRow& r) { r.max_overlap_ratio = 0.51; }, "0.51 of the particle radius (health.max_overlap_ratio: 0.5)"},
      {"lost_mass", [](HealthRow& r) { r.lost_kg = 0.051; }, "5.1 % of the 1 kg inserted"},
      {"energy_residual", [](HealthRow& r) { r.energy_residual_J = -0.11; }, "misses -0.11 J, 11 %"},
      {"speed", [](HealthRow& r) { r.max_speed_m_s = 10.5; }, "wall 'screw' moves at 10.5 m/s, over the 10 m/s"},
  };
  for (const Breach& b : breaches) {
    HealthRow r = row();
    b.edit(r);
    const auto f = m.check(r);
    ASSERT_TRUE(f.has_value()) << b.check;
    EXPECT_EQ(f->check, b.check);
    EXPECT_NE(f->reason.find(b.says), std::string::npos) << f->reason;
    EXPECT_EQ(f->step, 7);
    EXPECT_DOUBLE_EQ(f->time_s, 0.1);
  }
  // a limit of 1e300 switches a check off; a Hooke law has no speed limit
  HealthLimits off;
  off.max_overlap_ratio = 1e300;
  HealthMonitor lenient(off, INFINITY);
  HealthRow r = row();
  r.max_overlap_ratio = 5;
  r.max_speed_m_s = 1e9;
  EXPECT_FALSE(lenient.check(r).has_value());
  EXPECT_DOUBLE_EQ(lenient.peaks().max_overlap_ratio, 5);
}

// The speed limit is the speed at which the loader's own Hertz contact time reaches ten steps.
TEST(HealthChecks, SpeedLimitIsWhereTheHertzTimeIsTenSteps) {
  const Scenario sc = parse_scenario(kBase, "case.yaml");
  // the loader's t_H: the smallest particle, m* = m and R* = R, with the pair's E* = E / (2 (1 - nu^2))
  const double R = 0.001, m = 1000 * 4.0 / 3 * M_PI * R * R * R, E = 5e6 / (2 * (1 - 0.3 * 0.3));
  const double v = sc.step_bound.speed_limit_m_s;
  const double tH = 2.87 * std::pow(m * m / (R * E * E * v), 0.2);
  EXPECT_NEAR(tH, 10 * sc.model.dt_s, 1e-9 * tH);
  EXPECT_GT(v, sc.step_bound.impact_speed_m_s);  // the step is within its bound at the impact speed
  // a Hooke law's contact time does not depend on the speed
  const Scenario hooke = parse_scenario(
      replace(replace(kBase, "normal: hertz, damping: restitution", "normal: hooke, damping: restitution"),
              "  default: {friction: 0.5, restitution: 0.5}", "  default: {friction: 0.5, restitution: 0.5, normal_stiffness_N_m: 1000, tangential_stiffness_N_m: 800}"),
      "case.yaml");
  EXPECT_TRUE(std::isinf(hooke.step_bound.speed_limit_m_s));
  // bad limits are one message with file, line, key and value
  EXPECT_NE(error_of(kBase + "health: {max_overlap_ratio: -1}\n")
                .find("case.yaml:31: health.max_overlap_ratio: '-1'; expected a ratio > 0 of the particle radius"),
            std::string::npos)
      << error_of(kBase + "health: {max_overlap_ratio: -1}\n");
  EXPECT_NE(error_of(kBase + "health: {max_overlap: 0.3}\n").find("health.max_overlap: unknown key"), std::string::npos);
}

// Runs that blew up in the reliability report end "failed" with exit 1, the
// reason, step and time; a healthy run reports its peaks under the limits.
TEST(HealthChecks, BlownUpRunsFailWithTheReason) {
  const std::string augur = std::string(AUGUR_BINARY_DIR) + "/app/augur";
  const std::string src = AUGUR_SOURCE_DIR;
  struct Case {
    const char* name;
    std::string args;
    int exit;
    const char* check;  // "" for a healthy run
    const char* also;   // another check the failed row broke ("": none asked for)
  };
  const std::vector<Case> cases{
      // the report: "--set machine.drive.nameplate.power_W=1e12 gives a shaft at 1.7e10 rpm ... 1297 of 1590 particles lost"
      {"motor", src + "/scenarios/screw_startup_dol.yaml --set time.end_s=0.4 --set machine.drive.nameplate.power_W=1e12", 1, "overlap",
       "speed"},
      // "a drum at 1e9 rpm loses 97 particles from a closed drum"
      {"drum", src + "/scenarios/drum.yaml --set time.end_s=0.05 --set machine.drive.rpm=1e9 --set machine.drive.start_s=0.01 "
               "--set machine.drive.ramp_s=0", 1, "speed", ""},
      {"healthy", "", 0, "", ""},
  };
  const fs::path d = scratch("health");
  std::ofstream(d / "healthy.yaml") << replace(kBase, "  series_interval_s: 0.001\n", "  series_interval_s: 0.001\n  energy_balance: true\n");
  for (const Case& c : cases) {
    const std::string in = c.args.empty() ? (d / "healthy.yaml").string() : c.args;
    const fs::path out = d / c.name;
    const int rc = std::system((augur + " run " + in + " --out " + out.string() + " --quiet 2>" + (d / "err.txt").string()).c_str());
    const std::string err = slurp(d / "err.txt"), sum = slurp(out / "summary.json");
    ASSERT_TRUE(WIFEXITED(rc)) << c.name;
    EXPECT_EQ(WEXITSTATUS(rc), c.exit) << c.name << ": " << err;
    const YAML::Node s = YAML::Load(sum);
    if (c.exit != 0) {
      EXPECT_EQ(s["status"].as<std::string>(), "failed") << c.name;
      EXPECT_EQ(s["failure"]["check"].as<std::string>(), c.check) << c.name << ": " << sum;
      EXPECT_LT(s["failure"]["time_s"].as<double>(), s["simulated_time_s"].as<double>() + 1e-12) << c.name;
      EXPECT_NE(err.find("the run FAILED at step " + s["failure"]["step"].as<std::string>()), std::string::npos) << err;
      // the output up to the failure is valid: the series reads back, the last row is the failed one
      const augur::io::SeriesTable t = augur::io::read_series_csv(out / "series.csv");
      ASSERT_FALSE(t.rows.empty());
      EXPECT_EQ(t.rows.back()[t.column("step")], s["failure"]["step"].as<double>());
      EXPECT_GE(s["health"]["speed_ratio"]["peak"].as<double>(), 1.0) << sum;
      if (*c.also) {
        EXPECT_NE(YAML::Dump(s["failure"]["also"]).find(c.also), std::string::npos) << sum;
      }
    } else {
      EXPECT_EQ(s["status"].as<std::string>(), "completed") << err;
      EXPECT_TRUE(s["failure"].IsNull());
      EXPECT_EQ(s["health"]["lost_fraction"]["peak"].as<double>(), 0.0);  // a closed box
      for (const char* k : {"max_overlap_ratio", "lost_fraction", "energy_residual", "speed_ratio"}) {
        if (std::string(k) != "lost_fraction") {
          EXPECT_GT(s["health"][k]["peak"].as<double>(), 0.0) << k;
        }
        EXPECT_LT(s["health"][k]["peak"].as<double>(), s["health"][k]["limit"].as<double>()) << k;
      }
    }
  }
}

}  // namespace

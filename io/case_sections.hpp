#pragma once
// The sections of a case file, read and checked one at a time (io/case_file.cpp resolves a
// case through them, in order). Each reads its keys through the Reader, which collects
// every problem; none throws.
#include <string>

#include "engine/scene.hpp"
#include "io/case_file.hpp"
#include "io/case_reader.hpp"

namespace wetbed::io::case_detail {

std::string format_number(double v);

// box, physics and particles.
void read_particles(Reader& r, Scene& s);
// The floor's vibration (walls.vibration_*).
void read_floor(Reader& r, Scene& s);
// run.duration, the box against the particles, [neighbors], [guards]; whether the
// geometry is valid.
bool read_run_and_neighbours(Reader& r, Scene& s);
// [output]: record, snapshot and checkpoint intervals.
void read_output(Reader& r, Scene& s, bool physics_ok);
// One material table (particles or walls), defaults from `fallback` when given.
Material read_material(Reader& r, const std::string& table, const Material* fallback);
// [packing]: how the particles are placed (lattice, random, or a run's snapshot).
void read_packing(Reader& r, Scene& s, bool geometry_ok, const std::string& source);
// [liquid] (MODEL.md 2).
void read_liquid(Reader& r, Scene& s);
// Bridges the model cannot describe are refused; bridges that rupture inside H_min noted.
void check_bridges(Reader& r, const Scene& s, ResolvedCase& out);
// [gas] (MODEL.md 3, 4).
void read_gas(Reader& r, Scene& s, bool geometry_ok);
// [analysis] (MODEL.md 7): on by default for scenes with gas.
void read_analysis(Reader& r, Scene& s, ResolvedCase& out, bool physics_ok);

// run.dt and liquid.lubrication (engine/time_step.hpp gives the bounds).
void read_time_step(Reader& r, Scene& s, ResolvedCase& out, bool physics_ok);
// The particle step divides the gas step: auto steps are rounded down to dt_g/n, given
// steps must divide it.
void fit_gas_substeps(Reader& r, Scene& s, ResolvedCase& out);
// What a case asks of the machine, refused before any work where no run could give it.
void check_resources(Reader& r, const Scene& s);

}  // namespace wetbed::io::case_detail

#include "io/run_output.hpp"

#include <filesystem>
#include <fstream>
#include <limits>
#include <span>

#include <fmt/format.h>

#include "io/analysis_output.hpp"
#include "io/engine_identity.hpp"
#include "io/json.hpp"
#include "io/text_file.hpp"
#include "io/xdmf.hpp"

namespace wetbed::io {

namespace {

// The time-series columns, each once: name, unit, and how to read it from Diagnostics.
struct RealColumn {
  const char* name;
  const char* unit;
  double Diagnostics::*field;
};
struct CountColumn {
  const char* name;
  std::int64_t Diagnostics::*field;
};
const RealColumn real_columns[] = {
    {"time", "s", &Diagnostics::time},
    {"kinetic_energy", "J", &Diagnostics::kinetic_energy},
    {"rotational_energy", "J", &Diagnostics::rotational_energy},
    {"max_overlap", "m", &Diagnostics::max_overlap},
    {"floor_force", "N", &Diagnostics::floor_force},
    {"wall_support", "N", &Diagnostics::wall_support},
    {"bed_height", "m", &Diagnostics::bed_height},
};
const CountColumn count_columns[] = {
    {"step", &Diagnostics::step},
    {"pair_contacts", &Diagnostics::pair_contacts},
    {"wall_contacts", &Diagnostics::wall_contacts},
    {"rebuilds", &Diagnostics::rebuilds},
    {"normal_force_clamps", &Diagnostics::normal_force_clamps},
    {"history_lost", &Diagnostics::history_lost},
};

// Wet scenes only. Energies are totals since t = 0; bridges_formed and bridges_ruptured
// are counted per record interval (the events since the previous record).
const RealColumn wet_real_columns[] = {
    {"capillary_energy_dissipated", "J", &Diagnostics::capillary_work},
    {"viscous_energy_dissipated", "J", &Diagnostics::viscous_work},
};
const CountColumn wet_count_columns[] = {
    {"bridges", &Diagnostics::bridges},
    {"wall_bridges", &Diagnostics::wall_bridges},
    {"h_min_clamps", &Diagnostics::h_min_clamps},  // since t = 0
};
const CountColumn wet_event_columns[] = {
    {"bridges_formed", &Diagnostics::bridges_formed},
    {"bridges_ruptured", &Diagnostics::bridges_ruptured},
};

// Scenes with gas only: the last gas step's figures.
const RealColumn gas_real_columns[] = {
    {"superficial_velocity", "m/s", &Diagnostics::superficial_velocity},
    {"pressure_drop", "Pa", &Diagnostics::pressure_drop},
    {"face_pressure_drop", "Pa", &Diagnostics::face_pressure_drop},
    {"momentum_residual", "", &Diagnostics::momentum_residual},
    {"pressure_residual", "", &Diagnostics::pressure_residual},
    {"mass_residual", "m/s", &Diagnostics::mass_residual},
    {"gas_cfl", "", &Diagnostics::gas_cfl},
    {"min_void_fraction", "", &Diagnostics::min_void_fraction},
    {"drag_on_particles_z", "N", &Diagnostics::drag_on_particles_z},
    {"drag_imbalance", "", &Diagnostics::drag_imbalance},
};
const CountColumn gas_count_columns[] = {
    {"gas_steps", &Diagnostics::gas_steps},
    {"gas_solves", &Diagnostics::gas_solves},
    {"gas_cfl_substepped", &Diagnostics::gas_cfl_substepped},
    {"momentum_iterations", &Diagnostics::momentum_iterations},
    {"pressure_iterations", &Diagnostics::pressure_iterations},
    {"void_fraction_clamps", &Diagnostics::void_fraction_clamps},
};

const std::vector<XdmfArray> snapshot_arrays = {
    {"velocity", "/snapshots/velocity", 3, true, false},
    {"angular_velocity", "/snapshots/angular_velocity", 3, true, false},
    {"id", "/particles/id", 1, false, true},
    {"radius", "/particles/radius", 1, false, false},
    {"tag", "/particles/tag", 1, false, true},
};

const std::vector<XdmfArray>& wet_snapshot_arrays() {
  static const std::vector<XdmfArray> arrays = [] {
    std::vector<XdmfArray> a = snapshot_arrays;
    a.push_back({"bridges", "/snapshots/bridge_count", 1, true, true});
    return a;
  }();
  return arrays;
}

// The run file of a checkpointed run, rewritten whole without what its end added
// (/summary, /analysis): a run killed while writing leaves its file marked open under
// SWMR, which HDF5 reopens for reading only, so the objects are copied into a clean file
// that then replaces it. Series are cut to the checkpoint's rows afterwards.
void copy_for_resume(const std::string& path) {
  if (!std::filesystem::exists(path)) throw h5::Error(path + ": the run file of the checkpoint is missing");
  const std::string tmp = path + ".resume.tmp";
  try {
    // SWMR reading opens a file whose writer was killed while writing it; a file killed
    // while open without SWMR (in its closing summary) needs its flags cleared first.
    hid_t id = H5I_INVALID_HID;
    {
      h5::QuietErrors quiet;
      id = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
      if (id < 0) id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    }
    if (id < 0)
      throw h5::Error(path +
                      ": the run file does not open to resume it; if its writer was killed "
                      "while closing it, `h5clear -s " +
                      path + "` (hdf5-tools) clears its flags");
    h5::Handle src(id, H5Fclose, "opening " + path);
    h5::File dst = h5::File::create(tmp);
    h5::Handle src_root(H5Gopen2(src.get(), "/", H5P_DEFAULT), H5Gclose, "opening /");
    const hid_t dst_root = dst.group("/");
    for (const char* a : {"wetbed_version", "command_line"})
      if (H5Aexists(src_root.get(), a) > 0)
        h5::write_attribute(dst_root, a, h5::read_string_attribute(src_root.get(), a));
    // The builds that wrote the run, in turn ("A, then B" when another build resumed it).
    std::string build = engine_identity();
    if (H5Aexists(src_root.get(), "wetbed_build") > 0) {
      const std::string before = h5::read_string_attribute(src_root.get(), "wetbed_build");
      build = before.ends_with(build) ? before : before + ", then " + build;
    }
    h5::write_attribute(dst_root, "wetbed_build", build);
    for (const std::string& name : h5::child_names(src_root.get())) {
      if (name == "summary" || name == "analysis") continue;
      if (H5Ocopy(src.get(), name.c_str(), dst.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
        throw h5::Error(path + ": copying /" + name + " to resume the run failed");
    }
    dst.close();
  } catch (...) {  // a full disk: the run file stays as it was, no temporary copy left
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

struct RunOutput::Series {
  std::vector<h5::RowSeries> reals, counts, wet_reals, wet_counts, wet_events, gas_reals, gas_counts;
  h5::RowSeries gas_eps, gas_pressure, gas_velocity, mixing_index, mixing_index_paper;
  std::vector<std::int64_t> last_events;  // totals at the previous record
  h5::RowSeries frame_time, frame_step, position, velocity, angular_velocity, bridge_count;
};

// A series of a new run, or a resumed run's cut back to the checkpoint's rows (what the
// interrupted run wrote after its checkpoint is dropped).
struct RunOutput::SeriesOpener {
  explicit SeriesOpener(const Checkpoint* resume_from)
      : resume(resume_from),
        records(resume ? static_cast<hsize_t>(resume->records) : 0),
        snapshots(resume ? static_cast<hsize_t>(resume->snapshots) : 0) {}

  h5::RowSeries operator()(hid_t parent, const char* name, hid_t type, std::vector<hsize_t> row,
                           hsize_t chunk, hsize_t keep) const {
    if (!resume) return h5::RowSeries(parent, name, type, std::move(row), chunk);
    // A scalar column newer than the resumed run's file: NaN for the records before.
    if (H5Lexists(parent, name, H5P_DEFAULT) <= 0 && row.empty() && H5Tequal(type, H5T_NATIVE_DOUBLE) > 0) {
      h5::RowSeries s(parent, name, type, std::move(row), chunk);
      for (hsize_t k = 0; k < keep; ++k) s.append_value(std::numeric_limits<double>::quiet_NaN());
      return s;
    }
    return h5::RowSeries::open(parent, name, type, keep);
  }

  const Checkpoint* resume;
  hsize_t records, snapshots;  // rows kept on resume
};

RunOutput::RunOutput(const std::string& directory, const ResolvedCase& rc, const Simulation& sim,
                     const std::string& command_line, const Checkpoint* resume)
    : particles_(sim.particles().size()),
      wet_(sim.wet()),
      gas_(sim.gas() != nullptr),
      analysis_(sim.scene().analysis.enabled),
      series_(std::make_unique<Series>()) {
  std::filesystem::create_directories(directory);
  const std::filesystem::path dir(directory);
  h5_name_ = rc.name + ".h5";
  h5_path_ = (dir / h5_name_).string();
  xdmf_path_ = (dir / (rc.name + ".xdmf")).string();
  json_path_ = (dir / (rc.name + ".summary.json")).string();
  gas_xdmf_path_ = (dir / (rc.name + ".gas.xdmf")).string();
  write_text_file((dir / (rc.name + ".resolved.toml")).string(), rc.resolved_toml);

  // A resumed run reopens its file; a new run writes the static data.
  if (resume) {
    copy_for_resume(h5_path_);
    file_ = h5::File::open_rw(h5_path_);
  } else {
    file_ = h5::File::create(h5_path_);
    write_static(rc, sim, command_line);
  }
  const SeriesOpener open(resume);
  open_timeseries(open);
  if (gas_) open_gas_fields(sim, open, resume == nullptr);
  open_particle_snapshots(open);
  if (resume) {
    resume->state.get_reals("output.frame_times", frame_times_);
    if (wet_) resume->state.get_ints("output.last_events", series_->last_events);
    if (frame_times_.size() != open.snapshots)
      throw h5::Error(h5_path_ + ": the checkpoint's snapshot times do not match its snapshot count");
  }
  write_units();
  file_.start_swmr();
  file_.flush();
}

void RunOutput::write_static(const ResolvedCase& rc, const Simulation& sim, const std::string& command_line) {
  const hid_t root = file_.group("/");
  h5::write_attribute(root, "wetbed_version", std::string(WETBED_VERSION));
  h5::write_attribute(root, "wetbed_build", engine_identity());
  h5::write_attribute(root, "command_line", command_line);
  const hid_t c = file_.group("/case");
  h5::write_attribute(c, "toml", rc.resolved_toml);
  h5::write_attribute(c, "source", rc.source);
  h5::write_attribute(c, "dt", sim.scene().dt);
  std::string notes;
  for (const auto& n : rc.notes) notes += n + "\n";
  h5::write_attribute(c, "notes", notes);

  // Static particle data, in id order (as every snapshot array is).
  const ParticleStore& p = sim.particles();
  const hid_t parts = file_.group("/particles");
  std::vector<std::int32_t> ids(particles_), tags(particles_);
  std::vector<double> radius(particles_);
  for (std::size_t k = 0; k < particles_; ++k) {
    const auto i = static_cast<std::size_t>(p.index_of(static_cast<std::int32_t>(k)));
    ids[k] = p.id[i];
    tags[k] = p.tag[i];
    radius[k] = p.radius[i];
  }
  h5::write_array(parts, "id", ids, {particles_});
  h5::write_array(parts, "tag", tags, {particles_});
  h5::write_array(parts, "radius", radius, {particles_});
}

void RunOutput::open_timeseries(const SeriesOpener& open) {
  const hid_t ts = file_.group("/timeseries");
  const hsize_t kr = open.records;
  for (const RealColumn& col : real_columns)
    series_->reals.push_back(open(ts, col.name, H5T_NATIVE_DOUBLE, {}, 1024, kr));
  for (const CountColumn& col : count_columns)
    series_->counts.push_back(open(ts, col.name, H5T_NATIVE_INT64, {}, 1024, kr));
  if (wet_) {
    for (const RealColumn& col : wet_real_columns)
      series_->wet_reals.push_back(open(ts, col.name, H5T_NATIVE_DOUBLE, {}, 1024, kr));
    for (const CountColumn& col : wet_count_columns)
      series_->wet_counts.push_back(open(ts, col.name, H5T_NATIVE_INT64, {}, 1024, kr));
    for (const CountColumn& col : wet_event_columns)
      series_->wet_events.push_back(open(ts, col.name, H5T_NATIVE_INT64, {}, 1024, kr));
    series_->last_events.assign(std::size(wet_event_columns), 0);
  }
  if (analysis_) {
    series_->mixing_index = open(ts, "mixing_index", H5T_NATIVE_DOUBLE, {}, 1024, kr);
    series_->mixing_index_paper = open(ts, "mixing_index_paper", H5T_NATIVE_DOUBLE, {}, 1024, kr);
  }
  if (gas_) {
    for (const RealColumn& col : gas_real_columns)
      series_->gas_reals.push_back(open(ts, col.name, H5T_NATIVE_DOUBLE, {}, 1024, kr));
    for (const CountColumn& col : gas_count_columns)
      series_->gas_counts.push_back(open(ts, col.name, H5T_NATIVE_INT64, {}, 1024, kr));
  }
}

void RunOutput::open_gas_fields(const Simulation& sim, const SeriesOpener& open, bool new_run) {
  const GasGrid& grid = sim.gas()->grid();
  grid_ = grid;
  const hid_t gg = file_.group("/gas");
  if (new_run) {
    h5::write_array(gg, "cells", std::vector<std::int64_t>{grid.n[0], grid.n[1], grid.n[2]}, {3});
    h5::write_array(gg, "spacing", std::vector<double>{grid.h[0], grid.h[1], grid.h[2]}, {3});
    h5::write_attribute(gg, "layout", std::string("cell-centred arrays indexed [frame][z][y][x]"));
  }
  file_.group("/snapshots");
  const hid_t sg = file_.group("/snapshots/gas");
  const std::vector<hsize_t> cells{static_cast<hsize_t>(grid.n[2]), static_cast<hsize_t>(grid.n[1]),
                                   static_cast<hsize_t>(grid.n[0])};
  std::vector<hsize_t> cells3 = cells;
  cells3.push_back(3);
  const hsize_t ks = open.snapshots;
  series_->gas_eps = open(sg, "void_fraction", H5T_NATIVE_DOUBLE, cells, 1, ks);
  series_->gas_pressure = open(sg, "pressure", H5T_NATIVE_DOUBLE, cells, 1, ks);
  series_->gas_velocity = open(sg, "velocity", H5T_NATIVE_DOUBLE, cells3, 1, ks);
}

void RunOutput::open_particle_snapshots(const SeriesOpener& open) {
  const hid_t snap = file_.group("/snapshots");
  const hsize_t ks = open.snapshots;
  series_->frame_time = open(snap, "time", H5T_NATIVE_DOUBLE, {}, 64, ks);
  series_->frame_step = open(snap, "step", H5T_NATIVE_INT64, {}, 64, ks);
  const std::vector<hsize_t> vec_row{particles_, 3};
  series_->position = open(snap, "position", H5T_NATIVE_DOUBLE, vec_row, 1, ks);
  series_->velocity = open(snap, "velocity", H5T_NATIVE_DOUBLE, vec_row, 1, ks);
  series_->angular_velocity = open(snap, "angular_velocity", H5T_NATIVE_DOUBLE, vec_row, 1, ks);
  if (wet_)
    series_->bridge_count =
        open(snap, "bridge_count", H5T_NATIVE_INT32, std::vector<hsize_t>{particles_}, 1, ks);
}

// Units as attributes on each dataset, created before SWMR starts (on resume, for the
// columns newer than the run file).
void RunOutput::write_units() {
  const hid_t ts = file_.group("/timeseries");
  auto unit = [&](const RealColumn& col) {
    h5::Handle ds(H5Dopen2(ts, col.name, H5P_DEFAULT), H5Dclose, "opening a series");
    if (H5Aexists(ds.get(), "unit") <= 0) h5::write_attribute(ds.get(), "unit", std::string(col.unit));
  };
  for (const RealColumn& col : real_columns) unit(col);
  if (wet_)
    for (const RealColumn& col : wet_real_columns) unit(col);
  if (gas_)
    for (const RealColumn& col : gas_real_columns) unit(col);
}

void RunOutput::save_state(Checkpoint& c) const {
  c.records = static_cast<std::int64_t>(series_->reals.front().rows());
  c.snapshots = static_cast<std::int64_t>(series_->frame_time.rows());
  c.state.put_reals("output.frame_times", frame_times_);
  c.state.put_ints("output.last_events", series_->last_events);
}

RunOutput::~RunOutput() = default;

void RunOutput::record(const Diagnostics& d, const LaceyIndex& mixing) {
  if (analysis_) {
    series_->mixing_index.append_value(mixing.index);
    series_->mixing_index_paper.append_value(mixing.index_paper);
  }
  // Column 0 (time) is the record's index: it grows last, after a flush of the others, so a
  // reader of a killed file never sees a time without its record's values.
  for (std::size_t k = 1; k < std::size(real_columns); ++k)
    series_->reals[k].append_value(d.*real_columns[k].field);
  for (std::size_t k = 0; k < std::size(count_columns); ++k)
    series_->counts[k].append_value(d.*count_columns[k].field);
  if (wet_) {
    for (std::size_t k = 0; k < std::size(wet_real_columns); ++k)
      series_->wet_reals[k].append_value(d.*wet_real_columns[k].field);
    for (std::size_t k = 0; k < std::size(wet_count_columns); ++k)
      series_->wet_counts[k].append_value(d.*wet_count_columns[k].field);
    for (std::size_t k = 0; k < std::size(wet_event_columns); ++k) {
      const std::int64_t total = d.*wet_event_columns[k].field;
      series_->wet_events[k].append_value(total - series_->last_events[k]);
      series_->last_events[k] = total;
    }
  }
  if (gas_) {
    for (std::size_t k = 0; k < std::size(gas_real_columns); ++k)
      series_->gas_reals[k].append_value(d.*gas_real_columns[k].field);
    for (std::size_t k = 0; k < std::size(gas_count_columns); ++k)
      series_->gas_counts[k].append_value(d.*gas_count_columns[k].field);
  }
  file_.flush();
  series_->reals[0].append_value(d.*real_columns[0].field);
  file_.flush();
}

void RunOutput::snapshot(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  auto write_vectors = [&](h5::RowSeries& s, const ParticleStore::Reals& ax, const ParticleStore::Reals& ay,
                           const ParticleStore::Reals& az) {
    buffer_.resize(3 * particles_);
    for (std::size_t k = 0; k < particles_; ++k) {
      const auto i = static_cast<std::size_t>(p.index_of(static_cast<std::int32_t>(k)));
      buffer_[3 * k] = ax[i];
      buffer_[3 * k + 1] = ay[i];
      buffer_[3 * k + 2] = az[i];
    }
    s.append(buffer_.data());
  };
  write_vectors(series_->position, p.x, p.y, p.z);
  write_vectors(series_->velocity, p.vx, p.vy, p.vz);
  write_vectors(series_->angular_velocity, p.wx, p.wy, p.wz);
  if (wet_) {
    const std::vector<std::int32_t> count = sim.bridge_counts();
    bridge_buffer_.resize(particles_);
    for (std::size_t k = 0; k < particles_; ++k)
      bridge_buffer_[k] = count[static_cast<std::size_t>(p.index_of(static_cast<std::int32_t>(k)))];
    series_->bridge_count.append(bridge_buffer_.data());
  }
  if (gas_) {
    // Cell-centred gas fields; the velocity is the mean of the two faces of each axis.
    const GasSolver& g = sim.gas()->solver();
    series_->gas_eps.append(g.eps.data());
    series_->gas_pressure.append(g.p.data());
    const std::size_t cells = g.eps.size();
    buffer_.assign(3 * cells, 0.0);
    for (int k = 0; k < grid_.n[2]; ++k)
      for (int j = 0; j < grid_.n[1]; ++j)
        for (int i = 0; i < grid_.n[0]; ++i) {
          const std::size_t c = static_cast<std::size_t>(grid_.cell(i, j, k));
          const int lo[3][3] = {{i, j, k}, {i, j, k}, {i, j, k}};
          for (int a = 0; a < 3; ++a) {
            int hi[3] = {lo[a][0], lo[a][1], lo[a][2]};
            ++hi[a];
            buffer_[3 * c + static_cast<std::size_t>(a)] =
                0.5 * (g.u[a][static_cast<std::size_t>(grid_.face(a, lo[a][0], lo[a][1], lo[a][2]))] +
                       g.u[a][static_cast<std::size_t>(grid_.face(a, hi[0], hi[1], hi[2]))]);
          }
        }
    series_->gas_velocity.append(buffer_.data());
  }
  // The frame's time is its index: it grows last, after the frame's arrays are flushed, so a
  // run killed mid-frame leaves /snapshots/time counting complete frames only.
  series_->frame_step.append_value(static_cast<std::int64_t>(sim.step()));
  file_.flush();
  series_->frame_time.append_value(sim.time());
  file_.flush();
  frame_times_.push_back(sim.time());
  write_particle_xdmf(xdmf_path_, h5_name_, particles_, frame_times_,
                      wet_ ? wet_snapshot_arrays() : snapshot_arrays);
  if (gas_) write_gas_xdmf(gas_xdmf_path_, h5_name_, grid_.n, grid_.h, frame_times_);
}

void RunOutput::finish(const RunSummary& s, const BedResults* analysis) {
  file_.close();
  // Reopen without SWMR to add the summary (attributes cannot be created under SWMR).
  h5::File f = h5::File::open_rw(h5_path_);
  const hid_t g = f.group("/summary");
  const Diagnostics& d = s.final_state;
  h5::write_attribute(g, "status", s.status);
  h5::write_attribute(g, "message", s.message);
  h5::write_attribute(g, "wall_seconds", s.wall_seconds);
  h5::write_attribute(g, "steps", s.steps);
  h5::write_attribute(g, "particle_steps_per_second", s.particle_steps_per_second);
  h5::write_attribute(g, "threads", static_cast<std::int64_t>(s.threads));
  h5::write_attribute(g, "threads_start", static_cast<std::int64_t>(s.threads_start));
  h5::write_attribute(g, "weight", s.weight);
  for (const auto& [part, seconds] : s.phase_seconds) h5::write_attribute(g, "seconds_in_" + part, seconds);
  for (const RealColumn& col : real_columns) h5::write_attribute(g, col.name, d.*col.field);
  for (const CountColumn& col : count_columns) h5::write_attribute(g, col.name, d.*col.field);
  if (wet_) {
    for (const RealColumn& col : wet_real_columns) h5::write_attribute(g, col.name, d.*col.field);
    for (const CountColumn& col : wet_count_columns) h5::write_attribute(g, col.name, d.*col.field);
    for (const CountColumn& col : wet_event_columns) h5::write_attribute(g, col.name, d.*col.field);
  }
  if (gas_) {
    for (const RealColumn& col : gas_real_columns) h5::write_attribute(g, col.name, d.*col.field);
    for (const CountColumn& col : gas_count_columns) h5::write_attribute(g, col.name, d.*col.field);
  }
  if (analysis) write_analysis(f.id(), *analysis);
  f.close();

  Json j;
  j["status"] = s.status;
  j["message"] = s.message;
  j["h5"] = h5_path_;
  j["engine"] = engine_identity();
  j["wall_seconds"] = json_number(s.wall_seconds);
  j["steps"] = s.steps;
  j["particle_steps_per_second"] = json_number(s.particle_steps_per_second);
  j["threads"] = s.threads;
  j["threads_start"] = s.threads_start;
  j["particles"] = particles_;
  j["weight"] = json_number(s.weight);
  j["memory_bytes"] = s.memory_bytes;
  j["memory_parts"] = Json::object();
  for (const auto& [part, bytes] : s.memory_parts) j["memory_parts"][part] = bytes;
  j["phase_seconds"] = Json::object();
  for (const auto& [part, seconds] : s.phase_seconds) j["phase_seconds"][part] = json_number(seconds);
  auto reals = [&](std::span<const RealColumn> cols) {
    for (const RealColumn& col : cols) j[col.name] = json_number(d.*col.field);
  };
  auto counts = [&](std::span<const CountColumn> cols) {
    for (const CountColumn& col : cols) j[col.name] = d.*col.field;
  };
  reals(real_columns);
  counts(count_columns);
  if (wet_) {
    reals(wet_real_columns);
    counts(wet_count_columns);
    counts(wet_event_columns);
  }
  if (gas_) {
    reals(gas_real_columns);
    counts(gas_count_columns);
  }
  write_text_file(json_path_, json_text(j));
}

}  // namespace wetbed::io

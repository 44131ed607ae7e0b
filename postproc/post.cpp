#include "postproc/post.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "formats/atomic_file.hpp"
#include "formats/errors.hpp"
#include "formats/prep_manifest.hpp"
#include "postproc/csv_series.hpp"
#include "postproc/maps.hpp"
#include "postproc/netcdf_outputs.hpp"
#include "postproc/plots.hpp"
#include "postproc/run_setup.hpp"
#include "postproc/runup_line.hpp"
#include "postproc/series.hpp"
#include "postproc/snapshot_sections.hpp"
#include "solver/monitors/envelope_file.hpp"
#include "solver/monitors/monitor_table.hpp"

namespace slidewave::postproc {

namespace fs = std::filesystem;
using formats::Diagnostic;
using formats::InputError;

namespace {

struct Paths {
  fs::path georef, monitors, envelopes, out;
};

Paths paths_of(const formats::CaseConfig& config) {
  const fs::path dir = config.case_dir;
  return {dir / "build" / "georef.json", dir / "run" / "monitors.h5", dir / "run" / "envelopes.h5", dir / "out"};
}

// Sections of the case the run did not monitor (added after it), as the monitors take them
// (local coordinates), to be computed from the snapshots.
std::vector<solver::monitors::SectionSpec> late_sections(const formats::CaseConfig& config,
                                                         const std::vector<ResolvedSection>& resolved,
                                                         const Series& series, const std::optional<formats::Georef>& georef) {
  std::vector<solver::monitors::SectionSpec> late;
  for (const auto& s : resolved) {
    bool monitored = false;
    for (const Station* station : series.of_kind("section")) monitored = monitored || station->name == s.name;
    if (monitored) continue;
    solver::monitors::SectionSpec spec{s.name, {}, config.mesh.size};
    for (const auto& p : s.line)
      spec.polyline.push_back({p[0] - (georef ? georef->origin[0] : 0.0), p[1] - (georef ? georef->origin[1] : 0.0)});
    if (s.min_level) spec.min_level = *s.min_level;
    late.push_back(std::move(spec));
  }
  return late;
}

constexpr const char* kMapNames[] = {"eta_max", "h_max", "speed_max", "arrival_time",
                                     "slide_h_max", "deposit_thickness", "bed_change"};

// Every file post may write, for the check that it may (--overwrite) before it writes any.
std::vector<fs::path> output_targets(const Paths& paths, bool maps, bool late) {
  std::vector<fs::path> targets{paths.out / "sections.nc", paths.out / "probes.nc", paths.out / "sections.csv",
                                paths.out / "probes.csv"};
  if (maps) {
    for (const char* name : kMapNames) targets.push_back(paths.out / "maps" / (std::string(name) + ".tif"));
    targets.push_back(paths.out / "runup_line.geojson");
    targets.push_back(paths.out / "maxima.nc");
  }
  if (late) {
    targets.push_back(paths.out / "snapshot_sections.nc");
    targets.push_back(paths.out / "snapshot_sections.csv");
  }
  return targets;
}

// Writes each output atomically and keeps the list of what it wrote.
class OutputWriter {
 public:
  explicit OutputWriter(formats::Overwrite overwrite) : overwrite_(overwrite) {}

  template <class Writer>
  void file(const fs::path& target, Writer&& writer) {
    formats::atomic_write(target, overwrite_, std::forward<Writer>(writer));
    written_.push_back(target);
    spdlog::info("post: wrote {}", target.string());
  }
  void text(const fs::path& target, const std::string& contents) {
    formats::atomic_write_text(target, contents, overwrite_);
    written_.push_back(target);
  }
  void add(const fs::path& path) { written_.push_back(path); }
  std::vector<fs::path> written() && { return std::move(written_); }

 private:
  formats::Overwrite overwrite_;
  std::vector<fs::path> written_;
};

}  // namespace

std::vector<fs::path> run_post(const formats::CaseConfig& config, const PostOptions& options) {
  const Paths paths = paths_of(config);
  const auto overwrite = options.overwrite ? formats::Overwrite::allow : formats::Overwrite::forbid;

  // Everything that can be wrong with the inputs is checked before the first file is written;
  // first, whether build/ (its georeference, and the mesh run/ was computed on) is prep's
  // output for the case as it is now.
  if (auto stale = formats::check_prep_manifest(config); !stale.empty()) throw InputError(std::move(stale));
  std::optional<formats::Georef> georef;
  if (config.terrain || fs::exists(paths.georef)) georef = formats::read_georef(paths.georef);
  if (!fs::exists(paths.monitors))
    throw InputError(Diagnostic{paths.monitors, 0, "", "missing: run `slidewave run` first"});
  const bool maps = fs::exists(paths.envelopes);
  if (maps && !georef)
    throw InputError(Diagnostic{paths.georef, 0, "", "missing: the maps need the georeference of `slidewave prep`"});
  std::vector<Diagnostic> problems;
  if (georef) problems = check_prep_matches_case(config, *georef, paths.georef);
  for (auto& p : check_monitor_inputs(config, georef)) problems.push_back(std::move(p));
  const std::string crs = georef ? georef->crs_wkt : std::string();
  const auto resolved = resolve_sections(config, crs, problems);
  if (!problems.empty()) throw InputError(problems);

  std::string python;
  if (options.plots) {
    std::string why;
    const auto found = find_plot_python(why);
    if (!found) throw std::runtime_error("post: cannot draw the plots: " + why);
    python = *found;
  }

  const auto table = solver::monitors::MonitorTable::read(paths.monitors);
  const Series series = group_series(table);
  const auto late_specs = late_sections(config, resolved, series, georef);
  const auto snapshots = list_snapshots(paths.monitors.parent_path());
  const bool late = !late_specs.empty() && !snapshots.empty();
  if (!late_specs.empty() && snapshots.empty())
    spdlog::warn("post: {} section(s) not in run/monitors.h5 and no run/snapshots/ to compute them from",
                 late_specs.size());
  formats::check_writable(output_targets(paths, maps, late), overwrite);

  std::vector<SectionGeometry> sections;
  for (const auto& s : resolved) sections.push_back({s.name, s.line});
  std::vector<ProbeLocation> probes;
  for (const auto& p : config.probes) probes.push_back({p.name, p.x, p.y, p.z});
  OutputWriter out(overwrite);
  out.file(paths.out / "sections.nc", [&](const fs::path& tmp) { write_sections_nc(tmp, series, sections, crs); });
  out.file(paths.out / "probes.nc", [&](const fs::path& tmp) { write_probes_nc(tmp, series, probes, crs); });
  out.text(paths.out / "sections.csv", series_csv(series, {"section"}));
  out.text(paths.out / "probes.csv", series_csv(series, {"probe", "gauge"}));

  if (late) {
    spdlog::info("post: {} section(s) added after the run: sampling {} snapshots", late_specs.size(), snapshots.size());
    const Series late_series = sections_from_snapshots(snapshots, late_specs, [&](const std::string& name) {
      return material_roles(config, {name}).front();
    });
    out.file(paths.out / "snapshot_sections.nc",
             [&](const fs::path& tmp) { write_sections_nc(tmp, late_series, sections, crs); });
    out.text(paths.out / "snapshot_sections.csv", series_csv(late_series, {"section"}));
  }

  // Maps (3D terrain cases).
  if (maps) {
    const auto envelopes = solver::monitors::read_envelopes(paths.envelopes);
    for (const auto& layer : map_layers(envelopes))
      out.file(paths.out / "maps" / (layer.name + ".tif"),
               [&](const fs::path& tmp) { write_geotiff(tmp, envelopes.grid, *georef, layer); });
    out.file(paths.out / "runup_line.geojson",
             [&](const fs::path& tmp) { write_runup_geojson(tmp, envelopes, *georef); });
    out.file(paths.out / "maxima.nc", [&](const fs::path& tmp) { write_maxima_nc(tmp, envelopes, *georef); });
  }

  if (options.plots) {
    std::optional<fs::path> dem;
    if (config.terrain) dem = config.terrain->dem;
    draw_plots(python, paths.out, dem);
    for (const auto& entry : fs::directory_iterator(paths.out / "plots"))
      if (entry.path().extension() == ".png") out.add(entry.path());
  }
  return std::move(out).written();
}

}  // namespace slidewave::postproc

// calibration_plots.cpp — the calibration plots (calibration_plots.h), drawn with plot_xy.
#include "calibration_plots.h"

#include <algorithm>
#include <cstdio>

#include "plot.h"

namespace pliant::tools {

void write_plots(const std::string& prefix, const core::CalibrationFile& file,
                 const std::vector<core::CalibrationSample>& samples,
                 const std::vector<core::TrajectoryFile>& trajectories, const core::World& world) {
  const core::CalibrationResult& r = file.result;
  const std::string title = file.scenario_name + (file.scenario_variant.empty() ? "" : " / " + file.scenario_variant);
  // scatter of totals with the fit line, held-out points marked
  XYPlot sc;
  sc.title = title + ": MEASURED VS PLANNED";
  sc.x_label = "PLANNED DEFORMATION (SUM OF EQ. 1 COST)";
  sc.y_label = "MEASURED VOLUME LOSS (SUM, M3)";
  PlotSeries train{"TRAINING SAMPLES", {}, {}, {31, 119, 180}, false, 1};
  PlotSeries held{"HELD-OUT SAMPLES", {}, {}, {255, 127, 14}, false, 2};
  double pmax = 0;
  for (const auto& s : samples) {
    if (!s.usable()) continue;
    const bool is_train = std::count(r.train_ids.begin(), r.train_ids.end(), s.id) > 0;
    PlotSeries& dst = is_train ? train : held;
    dst.x.push_back(s.planned_total);
    dst.y.push_back(s.measured_total_m3);
    pmax = std::max(pmax, s.planned_total);
  }
  char label[160];
  std::snprintf(label, sizeof label, "FIT M = %.4g P (R2 %.3f)", r.scale, r.fit(r.method).r2);
  PlotSeries fit{label, {0.0, pmax}, {0.0, r.scale * pmax}, {44, 160, 44}, true, 0};
  sc.series = {fit, train, held};
  if (r.method == core::CalibrationMethod::PerMaterial) {
    PlotSeries pred{"PER-MATERIAL PREDICTION", {}, {}, {120, 120, 120}, false, 2};
    for (const auto& s : samples)
      if (s.usable()) {
        pred.x.push_back(s.planned_total);
        pred.y.push_back(r.predict_total(s.planned_total, s.planned_by_material));
      }
    sc.series.push_back(pred);
    sc.series[0].label = "TOTALS LEAST SQUARES LINE";
  }
  core::write_png(prefix + "_scatter.png", plot_xy(sc));
  // one trajectory along its waypoints: the usable sample with the largest measured total
  const core::CalibrationSample* best = nullptr;
  std::size_t best_index = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (samples[i].usable() && (!best || samples[i].measured_total_m3 > best->measured_total_m3)) {
      best = &samples[i];
      best_index = i;
    }
  XYPlot tp;
  tp.title = title + ": " + (best ? best->id : std::string("NO SAMPLE"));
  tp.x_label = "WAYPOINT";
  tp.y_label = "VOLUME LOSS (M3)";
  if (best) {
    const std::vector<double> cal = core::calibrated_waypoint_costs(r, world, trajectories[best_index].waypoints);
    PlotSeries planned{"CALIBRATED PLANNED COST", {}, {}, {31, 119, 180}, true, 0};
    PlotSeries measured{"MEASURED (ROBOT + ENV)", {}, {}, {214, 39, 40}, true, 0};
    for (std::size_t i = 0; i < best->planned.size(); ++i) {
      planned.x.push_back(double(best->waypoint_index[i]));
      planned.y.push_back(cal[best->waypoint_index[i]]);
      measured.x.push_back(double(best->waypoint_index[i]));
      measured.y.push_back(best->measured_m3[i]);
    }
    tp.series = {planned, measured};
  }
  core::write_png(prefix + "_trajectory.png", plot_xy(tp));
}

}  // namespace pliant::tools

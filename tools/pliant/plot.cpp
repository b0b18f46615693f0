// plot.cpp — draws the length/deformation scatter of a sweep with the Pareto front and class labels,
// and the calibration plots (totals scatter with the fit line, one trajectory along its waypoints).
#include "plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace pliant::tools {

using core::Image;

namespace {
void line(Image& im, int x0, int y0, int x1, int y1, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const int steps = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  for (int s = 0; s <= steps; ++s) {
    const double t = steps ? double(s) / steps : 0.0;
    im.set(int(std::lround(x0 + t * (x1 - x0))), int(std::lround(y0 + t * (y1 - y0))), r, g, b);
  }
}
void disc(Image& im, int cx, int cy, int rad, const std::uint8_t* c) {
  for (int y = -rad; y <= rad; ++y)
    for (int x = -rad; x <= rad; ++x)
      if (x * x + y * y <= rad * rad) im.set(cx + x, cy + y, c[0], c[1], c[2]);
}
std::string num(double v) {
  char buf[32];
  if (std::abs(v) >= 100 || v == std::floor(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
/// "nice" axis maximum and tick step
void axis(double maxv, double& top, double& step) {
  if (!(maxv > 0)) maxv = 1;
  const double raw = maxv / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / mag;
  step = (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * mag;
  top = std::ceil(maxv / step) * step;
}
/// Plot area with linear axes from 0 (x from `x0`) to "nice" maxima, grid lines, ticks and labels.
struct Frame {
  int W = 900, H = 600, L = 90, R = 60, T = 50, B = 70;
  double x0 = 0, xtop = 1, xstep = 1, ytop = 1, ystep = 1;
  int px(double v) const { return L + int(std::lround((v - x0) / (xtop - x0) * (W - L - R))); }
  int py(double v) const { return T + (H - T - B) - int(std::lround(v / ytop * (H - T - B))); }
  Image draw(double xmax, double ymax, const std::string& xlabel, const std::string& ylabel, const std::string& title) {
    axis(xmax, xtop, xstep);
    axis(ymax, ytop, ystep);
    Image im(W, H);
    for (double v = x0; v <= xtop + 1e-9 * xtop; v += xstep) {
      line(im, px(v), T, px(v), H - B, 230, 230, 230);
      core::draw_text(im, px(v) - core::text_width(num(v)) / 2, H - B + 8, num(v), 0, 0, 0);
    }
    for (double v = 0; v <= ytop + 1e-9 * ytop; v += ystep) {
      line(im, L, py(v), W - R, py(v), 230, 230, 230);
      core::draw_text(im, L - 8 - core::text_width(num(v)), py(v) - 3, num(v), 0, 0, 0);
    }
    line(im, L, H - B, W - R, H - B, 0, 0, 0);
    line(im, L, T, L, H - B, 0, 0, 0);
    core::draw_text(im, L + (W - L - R) / 2 - core::text_width(xlabel) / 2, H - 30, xlabel, 0, 0, 0);
    core::draw_text(im, L - 40, T - 16, ylabel, 0, 0, 0);
    core::draw_text(im, W / 2 - core::text_width(title, 2) / 2, 8, title, 0, 0, 0, 2);
    return im;
  }
};
void ring(Image& im, int cx, int cy, int rad, const std::uint8_t* c) {
  for (int y = -rad; y <= rad; ++y)
    for (int x = -rad; x <= rad; ++x)
      if (x * x + y * y <= rad * rad && x * x + y * y >= (rad - 2) * (rad - 2))
        im.set(cx + x, cy + y, c[0], c[1], c[2]);
}
constexpr double kCm3 = 1e6;  // m³ → cm³ on the calibration axes
}  // namespace

Image plot_pareto(const planners::SweepResult& sweep, const std::string& title) {
  const int W = 900, H = 600, L = 90, R = 330, T = 50, B = 70;
  Image im(W, H);
  const int pw = W - L - R, ph = H - T - B;
  double xmax = 1, ymax = 1, xmin = 1e300;
  for (const auto& c : sweep.classes) {
    xmax = std::max(xmax, c.length_steps);
    xmin = std::min(xmin, c.length_steps);
    ymax = std::max(ymax, c.deformation);
  }
  if (sweep.classes.empty()) xmin = 0;
  double xtop, xstep, ytop, ystep;
  axis(xmax, xtop, xstep);
  axis(ymax, ytop, ystep);
  const double xbot = std::max(0.0, std::floor(xmin * 0.9 / xstep) * xstep);
  const auto px = [&](double v) { return L + int(std::lround((v - xbot) / (xtop - xbot) * pw)); };
  const auto py = [&](double v) { return T + ph - int(std::lround(v / ytop * ph)); };
  // axes, grid and ticks
  for (double v = xbot; v <= xtop + 1e-9; v += xstep) {
    line(im, px(v), T, px(v), T + ph, 230, 230, 230);
    core::draw_text(im, px(v) - core::text_width(num(v)) / 2, T + ph + 8, num(v), 0, 0, 0);
  }
  for (double v = 0; v <= ytop + 1e-9; v += ystep) {
    line(im, L, py(v), L + pw, py(v), 230, 230, 230);
    core::draw_text(im, L - 8 - core::text_width(num(v)), py(v) - 3, num(v), 0, 0, 0);
  }
  line(im, L, T + ph, L + pw, T + ph, 0, 0, 0);
  line(im, L, T, L, T + ph, 0, 0, 0);
  core::draw_text(im, L + pw / 2 - core::text_width("PATH LENGTH (VOXEL STEPS)") / 2, H - 30,
                  "PATH LENGTH (VOXEL STEPS)", 0, 0, 0);
  core::draw_text(im, L - 40, T - 16, "DEFORMATION (EQ. 1 COST)", 0, 0, 0);
  core::draw_text(im, L + pw / 2 - core::text_width(title, 2) / 2, 8, title, 0, 0, 0, 2);
  // Pareto front polyline
  std::vector<const planners::PathClass*> front;
  for (const auto& c : sweep.classes)
    if (c.pareto) front.push_back(&c);
  std::sort(front.begin(), front.end(), [](auto* a, auto* b) { return a->length_steps < b->length_steps; });
  for (std::size_t i = 1; i < front.size(); ++i)
    line(im, px(front[i - 1]->length_steps), py(front[i - 1]->deformation), px(front[i]->length_steps),
         py(front[i]->deformation), 120, 120, 120);
  static const std::uint8_t palette[8][3] = {{214, 39, 40},  {31, 119, 180}, {44, 160, 44}, {148, 103, 189},
                                             {255, 127, 14}, {23, 190, 207}, {140, 86, 75}, {227, 119, 194}};
  int legend_y = T;
  for (const auto& c : sweep.classes) {
    const std::uint8_t* col = palette[std::size_t(c.id) % 8];
    disc(im, px(c.length_steps), py(c.deformation), c.pareto ? 6 : 4, col);
    const std::string tag = "C" + std::to_string(c.id);
    core::draw_text(im, px(c.length_steps) + 9, py(c.deformation) - 12, tag, col[0], col[1], col[2]);
    if (legend_y < H - B - 10) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "C%d%s L=%s D=%s P=%s-%s", c.id, c.pareto ? "*" : " ", num(c.length_steps).c_str(),
                    num(c.deformation).c_str(), num(c.p_min).c_str(), num(c.p_max).c_str());
      disc(im, W - R + 20, legend_y + 3, 4, col);
      core::draw_text(im, W - R + 30, legend_y, buf, 0, 0, 0);
      legend_y += 14;
    }
  }
  core::draw_text(im, W - R + 20, std::min(legend_y + 6, H - 20), "* = PARETO FRONT", 80, 80, 80);
  return im;
}

Image plot_calibration_totals(const std::vector<core::CalibrationSample>& samples,
                              const core::CalibrationResult& calibration, const std::string& title) {
  double xmax = 0, ymax = 0;
  for (const auto& s : samples)
    if (s.usable()) {
      xmax = std::max(xmax, s.planned_total);
      ymax = std::max(ymax, s.measured_total_m3 * kCm3);
    }
  const bool line_ok = std::isfinite(calibration.scale);
  if (line_ok) ymax = std::max(ymax, calibration.scale * xmax * kCm3);
  Frame f;
  Image im = f.draw(xmax, ymax, "PLANNED COST (SUM OF EQ. 1 OVER WAYPOINTS)", "MEASURED VOLUME LOST (CM3)", title);
  if (line_ok) {  // y = scale x, clipped to the frame
    const double xend = std::min(f.xtop, calibration.scale > 0 ? f.ytop / (calibration.scale * kCm3) : f.xtop);
    line(im, f.px(0), f.py(0), f.px(xend), f.py(calibration.scale * xend * kCm3), 120, 120, 120);
  }
  const std::set<std::string> held(calibration.heldout_ids.begin(), calibration.heldout_ids.end());
  static const std::uint8_t train[3] = {31, 119, 180}, test[3] = {214, 39, 40};
  for (const auto& s : samples) {
    if (!s.usable()) continue;
    const int x = f.px(s.planned_total), y = f.py(s.measured_total_m3 * kCm3);
    if (held.count(s.id))
      ring(im, x, y, 6, test);
    else
      disc(im, x, y, 4, train);
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "LINE: SCALE %.4g M3 PER COST UNIT", calibration.scale);
  core::draw_text(im, f.L + 12, f.T + 6, buf, 80, 80, 80);
  disc(im, f.L + 16, f.T + 24, 4, train);
  core::draw_text(im, f.L + 26, f.T + 21, "TRAINING", 0, 0, 0);
  ring(im, f.L + 16, f.T + 40, 6, test);
  core::draw_text(im, f.L + 26, f.T + 37, "HELD OUT", 0, 0, 0);
  return im;
}

Image plot_calibration_trajectory(const core::CalibrationSample& sample, const std::vector<double>& calibrated_m3,
                                  const std::string& title) {
  double ymax = 0;
  const std::size_t n = std::min(sample.measured_m3.size(), calibrated_m3.size());
  for (std::size_t i = 0; i < n; ++i) {
    ymax = std::max(ymax, sample.measured_m3[i] * kCm3);
    if (std::isfinite(calibrated_m3[i])) ymax = std::max(ymax, calibrated_m3[i] * kCm3);
  }
  Frame f;
  const double last = sample.waypoint_index.empty() ? 1.0 : double(sample.waypoint_index.back());
  Image im = f.draw(std::max(1.0, last), ymax, "WAYPOINT", "VOLUME LOST PER WAYPOINT (CM3)", title);
  static const std::uint8_t measured[3] = {31, 119, 180}, planned[3] = {214, 39, 40};
  for (std::size_t i = 1; i < n; ++i) {
    const double xa = double(sample.waypoint_index[i - 1]), xb = double(sample.waypoint_index[i]);
    line(im, f.px(xa), f.py(sample.measured_m3[i - 1] * kCm3), f.px(xb), f.py(sample.measured_m3[i] * kCm3),
         measured[0], measured[1], measured[2]);
    if (std::isfinite(calibrated_m3[i - 1]) && std::isfinite(calibrated_m3[i]))
      line(im, f.px(xa), f.py(calibrated_m3[i - 1] * kCm3), f.px(xb), f.py(calibrated_m3[i] * kCm3), planned[0],
           planned[1], planned[2]);
  }
  disc(im, f.L + 16, f.T + 9, 4, measured);
  core::draw_text(im, f.L + 26, f.T + 6, "MEASURED (BULLET)", 0, 0, 0);
  disc(im, f.L + 16, f.T + 25, 4, planned);
  core::draw_text(im, f.L + 26, f.T + 22, "CALIBRATED PLANNED COST", 0, 0, 0);
  return im;
}

}  // namespace pliant::tools

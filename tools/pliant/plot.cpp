// plot.cpp — draws the length/deformation scatter of a sweep with the Pareto front and class labels.
#include "plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

}  // namespace pliant::tools

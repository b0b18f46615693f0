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

/// Plot area with "nice" axes: grid lines, tick labels, axis labels and a title.
struct Frame {
  int left = 0, top = 0, width = 0, height = 0;
  double xbot = 0, xtop = 1, ybot = 0, ytop = 1;
  int px(double v) const { return left + int(std::lround((v - xbot) / (xtop - xbot) * width)); }
  int py(double v) const { return top + height - int(std::lround((v - ybot) / (ytop - ybot) * height)); }
};

Frame draw_frame(Image& im, int left, int right, int top, int bottom, double xbot, double xmax, double ymax,
                 const std::string& x_label, const std::string& y_label, const std::string& title) {
  Frame f;
  f.left = left;
  f.top = top;
  f.width = im.width - left - right;
  f.height = im.height - top - bottom;
  double xstep, ystep;
  axis(xmax, f.xtop, xstep);
  axis(ymax, f.ytop, ystep);
  f.xbot = std::max(0.0, std::floor(xbot / xstep) * xstep);
  for (double v = f.xbot; v <= f.xtop + 1e-9 * xstep; v += xstep) {
    line(im, f.px(v), top, f.px(v), top + f.height, 230, 230, 230);
    core::draw_text(im, f.px(v) - core::text_width(num(v)) / 2, top + f.height + 8, num(v), 0, 0, 0);
  }
  for (double v = 0; v <= f.ytop + 1e-9 * ystep; v += ystep) {
    line(im, left, f.py(v), left + f.width, f.py(v), 230, 230, 230);
    core::draw_text(im, left - 8 - core::text_width(num(v)), f.py(v) - 3, num(v), 0, 0, 0);
  }
  line(im, left, top + f.height, left + f.width, top + f.height, 0, 0, 0);
  line(im, left, top, left, top + f.height, 0, 0, 0);
  core::draw_text(im, left + f.width / 2 - core::text_width(x_label) / 2, im.height - 30, x_label, 0, 0, 0);
  core::draw_text(im, std::max(4, left - 60), top - 16, y_label, 0, 0, 0);
  core::draw_text(im, left + f.width / 2 - core::text_width(title, 2) / 2, 8, title, 0, 0, 0, 2);
  return f;
}

}  // namespace

Image plot_pareto(const planners::SweepResult& sweep, const std::string& title) {
  const int W = 900, H = 600, L = 90, R = 330, T = 50, B = 70;
  Image im(W, H);
  double xmax = 1, ymax = 1, xmin = 1e300;
  for (const auto& c : sweep.classes) {
    xmax = std::max(xmax, c.length_steps);
    xmin = std::min(xmin, c.length_steps);
    ymax = std::max(ymax, c.deformation);
  }
  if (sweep.classes.empty()) xmin = 0;
  const Frame fr = draw_frame(im, L, R, T, B, xmin * 0.9, xmax, ymax, "PATH LENGTH (VOXEL STEPS)",
                              "DEFORMATION (EQ. 1 COST)", title);
  const auto px = [&](double v) { return fr.px(v); };
  const auto py = [&](double v) { return fr.py(v); };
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

Image plot_xy(const XYPlot& plot) {
  const int W = 900, H = 600, L = 90, R = 250, T = 50, B = 70;
  Image im(W, H);
  double xmin = 1e300, xmax = 0, ymax = 0;
  for (const auto& s : plot.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  if (xmin > xmax) xmin = 0;
  const Frame fr = draw_frame(im, L, R, T, B, std::min(0.0, xmin), xmax, ymax, plot.x_label, plot.y_label, plot.title);
  int legend_y = T;
  for (const auto& s : plot.series) {
    const std::uint8_t* c = s.colour.data();
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const int x = fr.px(s.x[i]), y = fr.py(s.y[i]);
      if (s.line && i > 0 && std::isfinite(s.x[i - 1]) && std::isfinite(s.y[i - 1]))
        line(im, fr.px(s.x[i - 1]), fr.py(s.y[i - 1]), x, y, c[0], c[1], c[2]);
      if (s.marker == 1) disc(im, x, y, 4, c);
      if (s.marker == 2) {  // hollow square
        line(im, x - 5, y - 5, x + 5, y - 5, c[0], c[1], c[2]);
        line(im, x + 5, y - 5, x + 5, y + 5, c[0], c[1], c[2]);
        line(im, x + 5, y + 5, x - 5, y + 5, c[0], c[1], c[2]);
        line(im, x - 5, y + 5, x - 5, y - 5, c[0], c[1], c[2]);
      }
    }
    if (s.label.empty() || legend_y > H - B - 10) continue;
    const int lx = W - R + 20;
    if (s.line) line(im, lx - 8, legend_y + 3, lx + 8, legend_y + 3, c[0], c[1], c[2]);
    if (s.marker == 1) disc(im, lx, legend_y + 3, 4, c);
    if (s.marker == 2) {
      line(im, lx - 4, legend_y - 1, lx + 4, legend_y - 1, c[0], c[1], c[2]);
      line(im, lx + 4, legend_y - 1, lx + 4, legend_y + 7, c[0], c[1], c[2]);
      line(im, lx + 4, legend_y + 7, lx - 4, legend_y + 7, c[0], c[1], c[2]);
      line(im, lx - 4, legend_y + 7, lx - 4, legend_y - 1, c[0], c[1], c[2]);
    }
    core::draw_text(im, lx + 14, legend_y, s.label, 0, 0, 0);
    legend_y += 16;
  }
  return im;
}

}  // namespace pliant::tools

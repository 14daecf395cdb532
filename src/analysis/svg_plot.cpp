#include "telegrasp/analysis/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "markup.hpp"

namespace telegrasp {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string esc(const std::string& s) { return analysis_detail::escape_markup(s); }
std::string num(double v, int digits = 4) { return analysis_detail::markup_number(v, digits); }

// A coordinate in px, one decimal.
std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

}  // namespace

std::string plot_colour(std::size_t i) { return kColours[i % (sizeof kColours / sizeof kColours[0])]; }

SvgPlot::SvgPlot(std::string title, std::string unit, double t0, double t1, int width, int height)
    : title_(std::move(title)), unit_(std::move(unit)), t0_(t0), t1_(t1 > t0 ? t1 : t0 + 1.0), w_(width), h_(height) {}

void SvgPlot::add(PlotSeries series) { series_.push_back(std::move(series)); }

void SvgPlot::hline(double y, const std::string& label, const std::string& colour) { hlines_.push_back({y, label, colour}); }

void SvgPlot::bands(const std::vector<PlotSpan>& runs, const std::map<std::string, std::string>& colours, double y0, double y1) {
  band_sets_.push_back({runs, colours, y0, y1});
}

void SvgPlot::fixed_range(double lo, double hi) { lo_ = lo, hi_ = hi, fixed_ = true; }

std::string SvgPlot::svg(const std::vector<PlotSpan>& marks, std::size_t max_points) const {
  // y range over the (finite) data and lines
  double lo = fixed_ ? lo_ : std::numeric_limits<double>::infinity(), hi = fixed_ ? hi_ : -lo;
  std::vector<PlotSeries> reduced;
  for (const PlotSeries& s : series_) {
    PlotSeries r{s.name, s.colour, {}, {}};
    downsample_minmax(s.t, s.v, max_points, r.t, r.v);
    if (!fixed_)
      for (double v : r.v)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    reduced.push_back(std::move(r));
  }
  if (!fixed_)
    for (const auto& l : hlines_) lo = std::min(lo, l.y), hi = std::max(hi, l.y);
  if (!(lo <= hi)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-12) lo -= 0.5 * std::max(1e-9, std::abs(lo)), hi += 0.5 * std::max(1e-9, std::abs(hi));
  const double pad = fixed_ ? 0.0 : 0.05 * (hi - lo);
  lo -= pad, hi += pad;

  const double L = 70, Rm = 150, T = 22, B = 26;
  const double pw = w_ - L - Rm, ph = h_ - T - B;
  auto X = [&](double t) { return L + (t - t0_) / (t1_ - t0_) * pw; };
  auto Y = [&](double v) { return T + (hi - v) / (hi - lo) * ph; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w_ << "\" height=\"" << h_ << "\" viewBox=\"0 0 " << w_ << " " << h_
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<text x=\"" << L << "\" y=\"14\" font-size=\"13\" font-weight=\"bold\">" << esc(title_) << "</text>\n";
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << px(pw) << "\" height=\"" << px(ph)
    << "\" fill=\"#fcfcfc\" stroke=\"#999\"/>\n";
  // bands (mode, state)
  for (const auto& bs : band_sets_) {
    for (const PlotSpan& r : bs.runs) {
      const auto c = bs.colours.find(r.label);
      const double x0 = X(r.t0), x1 = std::max(X(r.t1), x0 + 0.5);
      o << "<rect x=\"" << px(x0) << "\" y=\"" << px(Y(bs.y1)) << "\" width=\"" << px(x1 - x0) << "\" height=\"" << px(Y(bs.y0) - Y(bs.y1))
        << "\" fill=\"" << (c != bs.colours.end() ? c->second : "#ddd") << "\"><title>" << esc(r.label) << " " << num(r.t0, 6) << "–"
        << num(r.t1, 6) << " s</title></rect>\n";
    }
  }
  // problem marks
  for (const auto& m : marks) {
    const double x0 = X(m.t0), x1 = std::max(X(std::max(m.t1, m.t0)), x0 + 1.0);
    o << "<rect x=\"" << px(x0) << "\" y=\"" << T << "\" width=\"" << px(x1 - x0) << "\" height=\"" << px(ph)
      << "\" fill=\"#e00\" fill-opacity=\"0.35\"><title>" << esc(m.label) << " at " << num(m.t0, 7) << " s</title></rect>\n";
  }
  // axes: 5 y ticks, ~8 x ticks
  for (int k = 0; k <= 4; ++k) {
    double v = lo + (hi - lo) * k / 4.0;
    if (std::abs(v) < 1e-6 * (hi - lo)) v = 0.0;
    o << "<line x1=\"" << L << "\" x2=\"" << px(L + pw) << "\" y1=\"" << px(Y(v)) << "\" y2=\"" << px(Y(v))
      << "\" stroke=\"#eee\"/><text x=\"" << L - 4 << "\" y=\"" << px(Y(v) + 4) << "\" text-anchor=\"end\">" << num(v, 3) << "</text>\n";
  }
  for (int k = 0; k <= 8; ++k) {
    const double t = t0_ + (t1_ - t0_) * k / 8.0;
    o << "<text x=\"" << px(X(t)) << "\" y=\"" << px(T + ph + 14) << "\" text-anchor=\"middle\">" << num(t, 4) << "</text>\n";
  }
  o << "<text x=\"" << px(L + pw) << "\" y=\"" << px(h_ - 2.0) << "\" text-anchor=\"end\">t (s)</text>\n";
  o << "<text x=\"12\" y=\"" << px(T + ph / 2) << "\" transform=\"rotate(-90 12 " << px(T + ph / 2) << ")\" text-anchor=\"middle\">"
    << esc(unit_) << "</text>\n";
  for (const auto& l : hlines_) {
    o << "<line x1=\"" << L << "\" x2=\"" << px(L + pw) << "\" y1=\"" << px(Y(l.y)) << "\" y2=\"" << px(Y(l.y)) << "\" stroke=\""
      << l.colour << "\" stroke-dasharray=\"6 3\"/><text x=\"" << px(L + pw + 4) << "\" y=\"" << px(Y(l.y) + 4) << "\" fill=\"" << l.colour
      << "\">" << esc(l.label) << "</text>\n";
  }
  // series
  int legend = 0;
  for (const PlotSeries& s : reduced) {
    std::ostringstream d;
    bool pen = false;
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (!std::isfinite(s.v[i])) {
        pen = false;
        continue;
      }
      const double y = std::clamp(Y(s.v[i]), static_cast<double>(T), T + ph);
      d << (pen ? "L" : "M") << px(X(s.t[i])) << " " << px(y) << " ";
      pen = true;
    }
    if (!d.str().empty()) o << "<path d=\"" << d.str() << "\" fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.2\"/>\n";
    o << "<rect x=\"" << px(L + pw + 8) << "\" y=\"" << T + 4 + 14 * legend << "\" width=\"10\" height=\"3\" fill=\"" << s.colour
      << "\"/><text x=\"" << px(L + pw + 22) << "\" y=\"" << T + 9 + 14 * legend << "\">" << esc(s.name) << "</text>\n";
    ++legend;
  }
  for (const auto& bs : band_sets_) {
    std::vector<std::string> seen;
    for (const PlotSpan& r : bs.runs)
      if (std::find(seen.begin(), seen.end(), r.label) == seen.end()) seen.push_back(r.label);
    for (const auto& label : seen) {
      const auto c = bs.colours.find(label);
      o << "<rect x=\"" << px(L + pw + 8) << "\" y=\"" << T + 1 + 14 * legend << "\" width=\"10\" height=\"10\" fill=\""
        << (c != bs.colours.end() ? c->second : "#ddd") << "\"/><text x=\"" << px(L + pw + 22) << "\" y=\"" << T + 10 + 14 * legend << "\">"
        << esc(label) << "</text>\n";
      ++legend;
    }
  }
  o << "</svg>\n";
  return o.str();
}

void downsample_minmax(const std::vector<double>& t, const std::vector<double>& v, std::size_t max_points, std::vector<double>& t_out,
                       std::vector<double>& v_out) {
  t_out.clear();
  v_out.clear();
  const std::size_t n = std::min(t.size(), v.size());
  if (n <= max_points || max_points < 4) {
    t_out.assign(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n));
    v_out.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
    return;
  }
  const std::size_t buckets = max_points / 2;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t i0 = b * n / buckets, i1 = (b + 1) * n / buckets;
    std::size_t imin = i0, imax = i0;
    bool gap = false, any = false;
    for (std::size_t i = i0; i < i1; ++i) {
      if (!std::isfinite(v[i])) {
        gap = true;
        continue;
      }
      if (!any || v[i] < v[imin]) imin = i;
      if (!any || v[i] > v[imax]) imax = i;
      any = true;
    }
    if (!any) {
      t_out.push_back(t[i0]);
      v_out.push_back(kNaN);
      continue;
    }
    const std::size_t first = std::min(imin, imax), second = std::max(imin, imax);
    t_out.push_back(t[first]);
    v_out.push_back(v[first]);
    if (second != first) {
      t_out.push_back(t[second]);
      v_out.push_back(v[second]);
    }
    if (gap) {  // keep the break visible
      t_out.push_back(t[second]);
      v_out.push_back(kNaN);
    }
  }
}

}  // namespace telegrasp

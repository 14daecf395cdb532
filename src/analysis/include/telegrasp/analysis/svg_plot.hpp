// An SVG plot over time (the validation report's plots): series as polylines (downsampled to at most
// max_points per series, min/max per bucket so spikes survive; NaN values are gaps), labelled dashed
// horizontal lines, coloured bands (e.g. the mode over time), red marks over time spans, axes and a
// legend. Self-contained SVG text: no scripts, no external references.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace telegrasp {

struct PlotSeries {
  std::string name;
  std::string colour;        ///< any SVG colour
  std::vector<double> t, v;  ///< equal sizes; NaN values are gaps
};

/// A labelled time span: a band's run of one label, or a mark (red span, tooltip "LABEL at T s").
struct PlotSpan {
  double t0 = 0.0, t1 = 0.0;
  std::string label;
};

/// The plots' palette: colour i (cycling).
std::string plot_colour(std::size_t i);

class SvgPlot {
 public:
  /// Time axis t0 … t1 (s; t1 ≤ t0 becomes t0 + 1), size in px.
  SvgPlot(std::string title, std::string unit, double t0, double t1, int width, int height);
  void add(PlotSeries series);
  /// A dashed horizontal line at y with its label at the right.
  void hline(double y, const std::string& label, const std::string& colour);
  /// Bands between y0 and y1 in data units, one rectangle per run, coloured by label (#ddd when absent).
  void bands(const std::vector<PlotSpan>& runs, const std::map<std::string, std::string>& colours, double y0, double y1);
  /// A fixed y range instead of the data's (plus 5 %).
  void fixed_range(double lo, double hi);

  /// The <svg> element, the marks drawn as red spans over the full height.
  std::string svg(const std::vector<PlotSpan>& marks, std::size_t max_points) const;

 private:
  struct HLine {
    double y;
    std::string label, colour;
  };
  struct BandSet {
    std::vector<PlotSpan> runs;
    std::map<std::string, std::string> colours;
    double y0, y1;
  };
  std::string title_, unit_;
  double t0_, t1_;
  int w_, h_;
  std::vector<PlotSeries> series_;
  std::vector<HLine> hlines_;
  std::vector<BandSet> band_sets_;
  double lo_ = 0, hi_ = 1;
  bool fixed_ = false;
};

/// Min/max-preserving downsampling of a series (NaN values are gaps and stay gaps): at most about
/// max_points points, each bucket represented by its minimum and maximum in time order.
void downsample_minmax(const std::vector<double>& t, const std::vector<double>& v, std::size_t max_points, std::vector<double>& t_out,
                       std::vector<double>& v_out);

}  // namespace telegrasp

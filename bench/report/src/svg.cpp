#include "faultbench/report/svg.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace faultbench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Coordinates: "%.*f" text (std::to_chars gives the same correctly rounded
// digits at a fraction of snprintf's cost; a plot has ~10^5 of them). A
// finite value only; anything else keeps snprintf's spelling.
std::string Fixed(double v, int decimals = 1) {
  char buffer[48];
  std::string s;
  if (std::isfinite(v) && std::abs(v) < 1e30) {
    const std::to_chars_result r =
        std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::fixed, decimals);
    s.assign(buffer, r.ptr);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
    s = buffer;
  }
  if (s == "-0.0" || s == "-0") s = s.substr(1);
  return s;
}

std::string Tick(double v) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.6g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buffer;
}

// A "nice" tick step (1, 2, 5 × 10^k) for about `count` ticks over `span`.
double NiceStep(double span, int count) {
  const double raw = span / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

ColumnEnvelope DecimateMinMax(const std::vector<double>& t_s, const std::vector<double>& lo,
                              const std::vector<double>& hi, double t0_s, double t1_s,
                              int columns) {
  ColumnEnvelope e;
  e.lo.assign(static_cast<size_t>(std::max(columns, 0)), kNaN);
  e.hi.assign(e.lo.size(), kNaN);
  if (columns <= 0 || !(t1_s > t0_s)) return e;
  const size_t n = std::min({t_s.size(), lo.size(), hi.size()});
  const double scale = columns / (t1_s - t0_s);
  const auto last = static_cast<long>(e.lo.size()) - 1;
  for (size_t i = 0; i < n; ++i) {
    const double t = t_s[i];
    // Sample i stands for [t_i, t_{i+1}): a window of an envelope file, or
    // one tick. It covers its own column and, when the data is sparser than
    // the columns (a zoom), every column up to the next sample's.
    const double next = i + 1 < n ? t_s[i + 1] : t;
    if (t > t1_s || next < t0_s || (i + 1 == n && t < t0_s)) continue;
    long c0 = static_cast<long>(std::floor((t - t0_s) * scale));
    long c1 = i + 1 < n ? static_cast<long>(std::floor((next - t0_s) * scale)) - 1 : c0;
    c0 = std::clamp(c0, 0L, last);
    c1 = std::clamp(std::max(c1, c0), 0L, last);
    for (long c = c0; c <= c1; ++c) {
      const auto k = static_cast<size_t>(c);
      if (std::isnan(e.lo[k]) || lo[i] < e.lo[k]) e.lo[k] = lo[i];
      if (std::isnan(e.hi[k]) || hi[i] > e.hi[k]) e.hi[k] = hi[i];
    }
  }
  return e;
}

std::string SvgPlot::Render() const {
  const double left = 64, right = legend_width, top = 26, bottom = 34;
  const double pw = width - left - right, ph = height - top - bottom;
  const int columns = std::max(1, static_cast<int>(pw));
  // Envelopes and the y range.
  std::vector<ColumnEnvelope> envelopes;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const SvgSeries& s : series) {
    ColumnEnvelope e = DecimateMinMax(*s.t_s, *s.lo, *s.hi, t0_s, t1_s, columns);
    for (size_t c = 0; c < e.lo.size(); ++c) {
      if (std::isnan(e.lo[c])) continue;
      e.lo[c] *= s.scale;
      e.hi[c] *= s.scale;
      if (s.scale < 0) std::swap(e.lo[c], e.hi[c]);
      lo = std::min(lo, e.lo[c]);
      hi = std::max(hi, e.hi[c]);
    }
    envelopes.push_back(std::move(e));
  }
  for (const SvgHLine& l : hlines) {
    if (!std::isfinite(l.y)) continue;  // a check value or limit that was not finite
    lo = std::min(lo, l.y);
    hi = std::max(hi, l.y);
  }
  for (const SvgMarker& m : markers) {
    if (!std::isfinite(m.y)) continue;
    lo = std::min(lo, m.y);
    hi = std::max(hi, m.y);
  }
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-12) {
    const double pad = std::max(std::abs(hi) * 0.1, 1e-3);
    lo -= pad;
    hi += pad;
  } else {
    const double pad = 0.06 * (hi - lo);
    lo -= pad;
    hi += pad;
  }
  if (y_min) lo = *y_min;
  if (y_max) hi = *y_max;
  auto X = [&](double t) { return left + (t - t0_s) / (t1_s - t0_s) * pw; };
  auto Y = [&](double v) { return top + (hi - std::clamp(v, lo, hi)) / (hi - lo) * ph; };

  std::string out;
  out.reserve(64u << 10);
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" role=\"img\" viewBox=\"0 0 " +
         std::to_string(width) + " " + std::to_string(height) + "\" width=\"" +
         std::to_string(width) + "\" height=\"" + std::to_string(height) + "\">";
  out += "<title>" + EscapeXml(title) + "</title>";
  out += "<rect x=\"0\" y=\"0\" width=\"" + std::to_string(width) + "\" height=\"" +
         std::to_string(height) + "\" fill=\"#fff\"/>";
  out += "<text x=\"" + Fixed(left) + "\" y=\"16\" class=\"pt\">" + EscapeXml(title) + "</text>";
  // Phase shading.
  for (const SvgShade& s : shades) {
    const double a = X(std::max(s.t0_s, t0_s)), b = X(std::min(s.t1_s, t1_s));
    if (b <= a) continue;
    out += "<rect x=\"" + Fixed(a) + "\" y=\"" + Fixed(top) + "\" width=\"" + Fixed(b - a) +
           "\" height=\"" + Fixed(ph) + "\" fill=\"" + s.color + "\"><title>" +
           EscapeXml(s.label) + "</title></rect>";
    if (b - a > 40) {
      out += "<text x=\"" + Fixed(a + 3) + "\" y=\"" + Fixed(top + ph - 4) +
             "\" class=\"ph\">" + EscapeXml(s.label) + "</text>";
    }
  }
  // Axes and grid.
  const double ystep = NiceStep(hi - lo, 5);
  for (double v = std::ceil(lo / ystep) * ystep; v <= hi + 1e-9 * ystep; v += ystep) {
    out += "<line x1=\"" + Fixed(left) + "\" x2=\"" + Fixed(left + pw) + "\" y1=\"" + Fixed(Y(v)) +
           "\" y2=\"" + Fixed(Y(v)) + "\" class=\"grid\"/><text x=\"" + Fixed(left - 4) +
           "\" y=\"" + Fixed(Y(v) + 4) + "\" class=\"yt\">" + Tick(v) + "</text>";
  }
  const double xstep = NiceStep(t1_s - t0_s, 10);
  for (double t = std::ceil(t0_s / xstep) * xstep; t <= t1_s + 1e-9 * xstep; t += xstep) {
    out += "<line x1=\"" + Fixed(X(t)) + "\" x2=\"" + Fixed(X(t)) + "\" y1=\"" + Fixed(top) +
           "\" y2=\"" + Fixed(top + ph) + "\" class=\"grid\"/><text x=\"" + Fixed(X(t)) +
           "\" y=\"" + Fixed(top + ph + 14) + "\" class=\"xt\">" + Tick(t) + "</text>";
  }
  out += "<rect x=\"" + Fixed(left) + "\" y=\"" + Fixed(top) + "\" width=\"" + Fixed(pw) +
         "\" height=\"" + Fixed(ph) + "\" class=\"frame\"/>";
  out += "<text x=\"" + Fixed(left + pw / 2) + "\" y=\"" + Fixed(height - 4.0) +
         "\" class=\"xl\">t (s)</text>";
  out += "<text x=\"12\" y=\"" + Fixed(top + ph / 2) + "\" class=\"yl\" transform=\"rotate(-90 12 " +
         Fixed(top + ph / 2) + ")\">" + EscapeXml(y_label) + "</text>";
  // Series: bands first, then lines.
  double legend_y = top + 10;
  auto legend = [&](const std::string& label, const std::string& color, bool dashed) {
    out += "<line x1=\"" + Fixed(left + pw + 8) + "\" x2=\"" + Fixed(left + pw + 26) + "\" y1=\"" +
           Fixed(legend_y - 4) + "\" y2=\"" + Fixed(legend_y - 4) + "\" stroke=\"" + color +
           "\" stroke-width=\"" + (dashed ? "1.5\" stroke-dasharray=\"5 3\"" : "3\"") + "/>";
    out += "<text x=\"" + Fixed(left + pw + 30) + "\" y=\"" + Fixed(legend_y) + "\" class=\"lg\">" +
           EscapeXml(label) + "</text>";
    legend_y += 15;
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < series.size(); ++i) {
      const SvgSeries& s = series[i];
      if (s.band != (pass == 0)) continue;
      const ColumnEnvelope& e = envelopes[i];
      std::string d;
      if (s.band) {
        // Polygon: upper edge left to right, lower edge back.
        for (size_t c = 0; c < e.hi.size(); ++c) {
          if (std::isnan(e.hi[c])) continue;
          d += (d.empty() ? "M" : "L") + Fixed(left + c + 0.5) + "," + Fixed(Y(e.hi[c]));
        }
        for (size_t c = e.lo.size(); c-- > 0;) {
          if (std::isnan(e.lo[c])) continue;
          d += "L" + Fixed(left + c + 0.5) + "," + Fixed(Y(e.lo[c]));
        }
        if (!d.empty()) d += "Z";
        out += "<path d=\"" + d + "\" fill=\"" + s.color + "\" fill-opacity=\"0.35\" stroke=\"none\"/>";
      } else {
        // Per column the vertical span lo..hi, joined column to column.
        for (size_t c = 0; c < e.lo.size(); ++c) {
          if (std::isnan(e.lo[c])) continue;
          const std::string x = Fixed(left + c + 0.5);
          d += (d.empty() ? "M" : "L") + x + "," + Fixed(Y(e.lo[c]));
          if (e.hi[c] != e.lo[c]) d += "L" + x + "," + Fixed(Y(e.hi[c]));
        }
        out += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + s.color +
               "\" stroke-width=\"1.2\" stroke-linejoin=\"round\"/>";
      }
      legend(s.label, s.color, false);
    }
  }
  for (const SvgHLine& l : hlines) {
    if (!std::isfinite(l.y)) continue;
    out += "<line x1=\"" + Fixed(left) + "\" x2=\"" + Fixed(left + pw) + "\" y1=\"" + Fixed(Y(l.y)) +
           "\" y2=\"" + Fixed(Y(l.y)) + "\" stroke=\"" + l.color +
           "\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\" class=\"limit\"/>";
    legend(l.label, l.color, true);
  }
  int vi = 0;
  for (const SvgVLine& l : vlines) {
    if (l.t_s < t0_s || l.t_s > t1_s) continue;
    const std::string x = Fixed(X(l.t_s));
    out += "<line x1=\"" + x + "\" x2=\"" + x + "\" y1=\"" + Fixed(top) + "\" y2=\"" +
           Fixed(top + ph) + "\" stroke=\"" + l.color + "\" stroke-width=\"1.2\" class=\"event\"><title>" +
           EscapeXml(l.label) + "</title></line>";
    out += "<text x=\"" + Fixed(X(l.t_s) + 2) + "\" y=\"" + Fixed(top + 10 + 10 * (vi++ % 3)) +
           "\" class=\"ev\" fill=\"" + l.color + "\">" + EscapeXml(l.label) + "</text>";
  }
  for (const SvgMarker& m : markers) {
    if (!std::isfinite(m.y) || !std::isfinite(m.t_s)) continue;
    const std::string x = Fixed(X(m.t_s)), y = Fixed(Y(m.y));
    out += "<circle cx=\"" + x + "\" cy=\"" + y + "\" r=\"5\" class=\"marker\"><title>" +
           EscapeXml(m.label) + "</title></circle>";
    const bool flip = X(m.t_s) > left + pw * 0.6;
    out += "<text x=\"" + Fixed(X(m.t_s) + (flip ? -8 : 8)) + "\" y=\"" + Fixed(Y(m.y) - 7) +
           "\" class=\"mk\"" + (flip ? " text-anchor=\"end\"" : "") + ">" + EscapeXml(m.label) +
           "</text>";
  }
  out += "</svg>";
  return out;
}

}  // namespace faultbench

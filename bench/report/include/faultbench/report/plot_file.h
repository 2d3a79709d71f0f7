// The compact per-run plot file (`plot.csv` beside `trace.csv`): min/max
// envelopes of the signals the report plots, so that a report of a whole
// suite reads a few MB instead of 1 GB of traces and still loses no peak.
//
// Format (text):
//
//   # faultbench plot v1
//   # section fine window_ticks=5 windows=8000
//   t_s,f_human_peak_min,f_human_peak_max,...
//   0,0,0,...                       one row per window: start time, then per
//   ...                             signal the smallest and largest value of
//   # section golden window_ticks=25 windows=1600
//   t_s,tcp_x_min,tcp_x_max,...     the trace rows in the window
//   ...
//
// Section `fine` (5 ms windows) holds the derived plot signals (PlotSignals);
// section `golden` holds the golden signals (SelectGoldenSignals) at the
// golden's own window, so a run is drawn in its golden band like for like.
// Values are written with 7 significant digits.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "faultbench/common/trace.h"

namespace faultbench {

/// Window of the `fine` section, control ticks (5 ms at 1 kHz).
inline constexpr size_t kPlotFineWindowTicks = 5;

/// Envelopes of named signals over equal windows.
struct PlotSection {
  size_t window_ticks = 0;
  std::vector<double> t_s;
  /// Signal names in file order.
  std::vector<std::string> names;
  /// name -> per-window minimum and maximum.
  std::map<std::string, std::vector<double>> min, max;
  bool Has(const std::string& name) const { return min.count(name) > 0; }
};

struct PlotData {
  PlotSection fine, golden;
};

/// The derived signals of the fine section, computed from a trace, in order:
/// per contact channel <ch> (columns f_<ch>_x/y/z/peak): `f_<ch>_n` (|f| of
/// the tick mean) and `f_<ch>_peak`; `f_ext_n` (|f_ext|), `f_ext_z`,
/// `f_tool_n` (|f_tool|); `e_kin_j`; `e_total_j` = e_kin_j(k-1) +
/// ctl_u_spring_j(k) (the energy_total check's bench-side E_total; e_kin_j(0)
/// at k = 0) when the controller reports ctl_u_spring_j; `ctl_e_tank_j`;
/// `p_ctrl_w`; `tcp_z`; `screw_rise_m`; `phase`. Signals whose columns are
/// absent are left out.
std::vector<std::pair<std::string, std::vector<double>>> PlotSignals(const Trace& trace);

/// Builds the plot file text of a run (deterministic: same trace, same bytes).
std::string PlotFileText(const Trace& trace);
/// Writes PlotFileText to `path`. Throws InputError if it cannot be written.
void WritePlotFile(const Trace& trace, const std::filesystem::path& path);
/// Reads a plot file. Throws InputError "<file>:<line>: <what>" for a
/// missing file, a bad tag or section line, a header that does not match,
/// a bad number or a wrong row count.
PlotData ReadPlotFile(const std::filesystem::path& path);

}  // namespace faultbench

// The scaling state of an ensemble of runs (MODEL.md §5) over a window [from, to] of t~, and
// the ensemble's time series in log-spaced bins of t~. Every value is an ensemble mean of
// one value per sample with its standard error across samples (Estimate), so that the error
// is the sample-to-sample spread and not the (correlated) scatter within one run.
//   growth_amplitude  slope of <A> against t~ (free t~_0) fitted in each sample
//   energy_ratio, mu2 the sample's mean over its rows in the window
//   p                 p(n) (structure.csv) likewise, 0 at rows without n-sided bubbles
//   dtheta            <Delta_theta_n> over the rows that have n-sided bubbles
//   dtheta_scaled     <Delta_theta_n> / |<Delta_theta_5>| of each sample, by n
//   dtheta5_exponent  slope of log |<Delta_theta_5>| against log t~ in each sample
//   aboav_a           a of Aboav-Weaire, n m(n) = (6 - a) n + 6 a + mu2, fitted over n
//   lewis_slope       slope of <A_n>/<A> against n
//   t2_fraction       T2s by the side number at ell^2, over all T2s of the sample's window
//                     (3, 4, 5 and any other n seen; samples without T2s give none)
//   t1_t2_ratio       macroscopic T1s over T2s in the sample's window
// A value no sample can give (no rows, no events in the window) has samples = 0.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "analysis/estimators.hpp"

namespace froth {

struct SampleRow {
  double t_tilde = 0, bubbles = 0, mean_area = 0, energy_ratio = 0, mu2 = 0;
  // Shear (0 in runs made before froth wrote them): the strain, sigma_xy, N1 and the films'
  // texture anisotropy (geometry/shear.hpp).
  double strain = 0, stress_xy = 0, n1 = 0, texture_anisotropy = 0;
  // model.t1 = microscopic: the films held at the row (NaN in a table written before froth
  // wrote them).
  double held_films = 0;
};
struct SampleClass {  // one line of structure.csv
  double t_tilde = 0;
  int n = 0;
  double p = 0, area_ratio = 0, aboav_m = 0, dtheta = 0;
  double dadt = 0, dndt = 0, dndt_von_neumann = 0, dndt_angle = 0;
  // Bubble by bubble (analysis/structure.hpp); NaN in a table written before froth had them.
  double dndt_von_neumann_rms = 0, dndt_angle_rms = 0;
  // <dA/dt>_n along the trajectory since the row before (NaN at a first row, and in a table
  // written before froth had it).
  double dadt_track = 0;
};
struct SampleEvent {  // one line of events.csv
  double t_tilde = 0;
  std::string kind;
  int sides_at_ell = 0;
  bool macroscopic = false;
  // The bubbles' side numbers before and after (geometry/bookkeeping.hpp); has_sides false in
  // a log written before froth had them.
  bool has_sides = false;
  bool triangle_pair = false;  // repair triangle_pair
  std::vector<int64_t> bubbles = {};
  std::vector<int32_t> sides_before = {}, sides_after = {};
};
struct Sample {
  std::string name;
  std::vector<SampleRow> rows;
  std::vector<SampleClass> classes;
  std::vector<SampleEvent> events;
};

struct ScalingValues {
  double from = 0, to = 0;
  int64_t samples = 0;
  Estimate growth_amplitude, energy_ratio, mu2, dtheta5_exponent, aboav_a, lewis_slope, t1_t2_ratio;
  std::map<int, Estimate> p, dtheta, dtheta_scaled, t2_fraction;
  // By n, the sample's means over the window (for Lewis, Aboav-Weaire and von Neumann plots).
  std::map<int, Estimate> area_ratio, aboav_m, dadt, dndt, dndt_von_neumann, dndt_angle;
  std::map<int, Estimate> dndt_von_neumann_rms, dndt_angle_rms;  // bubble by bubble
  std::map<int, Estimate> dadt_track;  // along the trajectory
  int64_t t1_macro = 0, t2 = 0;  // events in the window, all samples
  // Under shear (samples whose strain grows over the window; MODEL.md §8): per sample the mean
  // and the standard deviation over its rows of sigma_xy and N1, its T1s (on short films and
  // on contacts) per bubble per unit strain, and the mean texture anisotropy.
  bool sheared = false;
  Estimate stress_xy, stress_xy_fluctuation, n1, n1_fluctuation, t1_per_bubble_strain, texture_anisotropy;
  // Per bubble per unit t~ in the window, from each sample's count over the integral of N dt~
  // over its rows there: T1s (contact T1s included) whose four bubbles were all above ell^2
  // (macroscopic) or not (microscopic), and the sides gained and lost by the bubbles that stay
  // through each class of process: T1_macroscopic, T1_microscopic, T2_3, T2_4, T2_5 and
  // T2_other (by the side number it vanished with).
  Estimate t1_macro_rate, t1_micro_rate;
  // model.t1 = microscopic: T1s blocked per bubble per unit t~ (as above), and blocks per
  // blocked film (a film named by its two bubbles) in the sample's window: how often the same
  // film is blocked again.
  Estimate t1_blocked_rate, blocks_per_film;
  // model.t1 = microscopic: held films (blocked junctions) per bubble, each sample's mean over
  // its rows in the window. Unlike the blocked rate, which counts the triggers a method steps
  // past (the adaptive method's capped steps hold a film before it triggers), it is a property
  // of the state.
  Estimate held_per_bubble;
  std::map<std::string, Estimate> sides_gained, sides_lost;
  // The side bookkeeping (MODEL.md §9, geometry/bookkeeping.hpp) of every event of every
  // sample's whole log: events checked, events that broke it (the first named in `problem`),
  // samples whose log has no side numbers (an older froth's).
  struct Bookkeeping {
    int64_t checked = 0, broken = 0, unchecked_samples = 0;
    std::string problem;
  } bookkeeping;
  std::vector<std::string> notes;  // what could not be estimated, and why
};

ScalingValues scaling_values(const std::vector<Sample>& samples, double from, double to);

// A window of the scaling regime given by the froth's state rather than by time: by the growth
// of the mean area, <A>/A0 from lo to hi (A0 the mean area of a sample's first row, t~ = 0 for
// a generated froth), or by the bubble count, N from lo down to hi (the same thing: <A>/A0 =
// N0/N at a fixed box).
enum class WindowBy { AreaRatio, Bubbles };
// The t~ at which sample s's <A>/A0 first reaches `ratio`, linear between its rows; NaN if it
// never does (its run ended first).
double time_at_area_ratio(const Sample& s, double ratio);
// The window in t~ for such a state window: [mean over the samples of the time each reaches
// lo, the same for hi]. An InputError names a sample that never reaches the window's end.
std::pair<double, double> window_in_time(const std::vector<Sample>& samples, WindowBy by, double lo, double hi);

struct Bin {
  double lo = 0, hi = 0;
  Estimate bubbles, mean_area, energy_ratio, mu2, dtheta5;
  // Events in the bin, per sample: T2 fractions by sides at ell^2 (3, 4, 5) and R_T1/R_T2.
  Estimate t2_3, t2_4, t2_5, t1_t2_ratio;
};
// The ensemble's rows in log-spaced bins of t~ (t~ > 0): per sample the mean of its rows in
// the bin, then the ensemble mean and standard error.
std::vector<Bin> binned_series(const std::vector<Sample>& samples, int per_decade);

}  // namespace froth

#include "analysis/scaling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "geometry/bookkeeping.hpp"
#include "geometry/errors.hpp"

namespace froth {

namespace {

bool in(double t, double from, double to) { return t >= from && t <= to; }

// The events of sample s whose t~ passes `keep`: T2s by the side number at ell^2, and
// macroscopic T1s (contact T1s included).
struct EventTally {
  std::map<int, int> t2_by_sides;
  int t2 = 0, t1_macro = 0;
};
template <class Keep>
EventTally tally_events(const Sample& s, Keep keep) {
  EventTally t;
  for (const SampleEvent& ev : s.events) {
    if (!keep(ev.t_tilde)) continue;
    if (ev.kind == "T2") {
      ++t.t2_by_sides[ev.sides_at_ell];
      ++t.t2;
    } else if ((ev.kind == "T1" || ev.kind == "contact") && ev.macroscopic) {
      ++t.t1_macro;
    }
  }
  return t;
}

// The class of a process for the side fluxes (ScalingValues::sides_gained).
std::string flux_class(const SampleEvent& ev) {
  if (ev.kind == "T1" || ev.kind == "contact") return ev.macroscopic ? "T1_macroscopic" : "T1_microscopic";
  if (ev.kind == "T2") {
    const int n = ev.sides_before.empty() ? 0 : ev.sides_before[0];
    return n >= 3 && n <= 5 ? "T2_" + std::to_string(n) : "T2_other";
  }
  return "";  // no side changes
}

EventSides sides_of(const SampleEvent& ev) {
  return {ev.kind, ev.triangle_pair, ev.bubbles, ev.sides_before, ev.sides_after};
}

// The side bookkeeping of sample s's whole log, added to b.
void check_bookkeeping(const Sample& s, ScalingValues::Bookkeeping& b) {
  if (s.events.empty()) return;
  if (!s.events.front().has_sides) {
    ++b.unchecked_samples;
    return;
  }
  SideBookkeeping check;
  auto note = [&](const std::string& broke, double when) {
    if (broke.empty()) return;
    if (b.broken++ == 0) b.problem = s.name + ", t~ = " + std::to_string(when) + ": " + broke;
  };
  for (const SampleEvent& ev : s.events) note(check.add(sides_of(ev)), ev.t_tilde);
  note(check.finish(), s.events.back().t_tilde);
  b.checked += check.checked();
}

// Per n, the sample's mean of `field` over its structure lines in the window.
// Over the rows where the value is defined (a rate over no untouched bubble, a trajectory rate
// at a first row, a column an older table lacks: NaN).
std::map<int, double> class_means(const Sample& s, double from, double to, double SampleClass::*field) {
  std::map<int, std::pair<double, int>> acc;
  for (const SampleClass& c : s.classes)
    if (in(c.t_tilde, from, to) && std::isfinite(c.*field)) {
      auto& a = acc[c.n];
      a.first += c.*field;
      ++a.second;
    }
  std::map<int, double> out;
  for (const auto& [n, a] : acc) out[n] = a.first / a.second;
  return out;
}

}  // namespace

// Long on purpose (~125 lines): one pass over each sample gathers every value of the window
// (growth, energy, mu2, angles, Aboav-Weaire, Lewis, events), so that a sample is read once and
// the values share its row and class selections.
ScalingValues scaling_values(const std::vector<Sample>& samples, double from, double to) {
  // Side numbers of the T2s in the window, over all samples (a sample without one of them
  // has fraction 0 there).
  std::set<int> t2_sides = {3, 4, 5};
  for (const Sample& s : samples)
    for (const SampleEvent& ev : s.events)
      if (ev.kind == "T2" && in(ev.t_tilde, from, to)) t2_sides.insert(ev.sides_at_ell);
  ScalingValues v;
  v.from = from;
  v.to = to;
  v.samples = static_cast<int64_t>(samples.size());
  std::vector<double> growth, energy, mu2, exponent, aboav, lewis, ratio;
  std::vector<double> stress, stress_sd, n1, n1_sd, t1_rate, anisotropy, macro_rate, micro_rate, blocked_rate,
      held_per_bubble, per_film;
  std::map<std::string, std::vector<double>> gained, lost;
  std::map<int, std::vector<double>> p, dtheta, scaled, t2frac;
  // p(n) of each sample with structure rows in the window: a side number absent from a
  // sample is p(n) = 0 there (averaged over only the samples where n occurs, p(3) and p(10)
  // came out biased up and p(n) summed to more than 1). The other values by side number
  // (angle deviations, Lewis, Aboav, rates) are undefined where n is absent: they are means
  // over the samples where it occurs, and their sample counts say over how many.
  std::vector<std::map<int, double>> per_sample_p;
  std::map<int, std::vector<double>> byn_area, byn_m, byn_dadt, byn_dndt, byn_vn, byn_angle, byn_vn_rms,
      byn_angle_rms, byn_track;
  for (const Sample& s : samples) {
    std::vector<double> t, A;
    double e = 0, m = 0;
    int rows = 0;
    for (const SampleRow& r : s.rows)
      if (in(r.t_tilde, from, to)) {
        t.push_back(r.t_tilde);
        A.push_back(r.mean_area);
        e += r.energy_ratio;
        m += r.mu2;
        ++rows;
      }
    if (rows >= 3) {
      const LineFit g = fit_line(t, A);
      if (std::isfinite(g.slope)) growth.push_back(g.slope);
    }
    if (rows > 0) {
      energy.push_back(e / rows);
      mu2.push_back(m / rows);
    }
    // p(n): over the sample's structure rows in the window, 0 at rows without n-sided bubbles.
    std::map<int, double> pn;
    {
      std::set<double> times;
      for (const SampleClass& c : s.classes)
        if (in(c.t_tilde, from, to)) {
          times.insert(c.t_tilde);
          pn[c.n] += c.p;
        }
      for (auto& [n, x] : pn) x /= static_cast<double>(times.size());
    }
    const std::map<int, double> dn = class_means(s, from, to, &SampleClass::dtheta);
    const std::map<int, double> an = class_means(s, from, to, &SampleClass::area_ratio);
    const std::map<int, double> mn = class_means(s, from, to, &SampleClass::aboav_m);
    per_sample_p.push_back(pn);
    for (const auto& [n, x] : an) byn_area[n].push_back(x);
    for (const auto& [n, x] : mn) byn_m[n].push_back(x);
    for (const auto& [n, x] : class_means(s, from, to, &SampleClass::dadt)) byn_dadt[n].push_back(x);
    for (const auto& [n, x] : class_means(s, from, to, &SampleClass::dndt)) byn_dndt[n].push_back(x);
    for (const auto& [n, x] : class_means(s, from, to, &SampleClass::dndt_von_neumann)) byn_vn[n].push_back(x);
    for (const auto& [n, x] : class_means(s, from, to, &SampleClass::dndt_angle)) byn_angle[n].push_back(x);
    for (const auto& [n, x] : class_means(s, from, to, &SampleClass::dndt_von_neumann_rms))
      if (std::isfinite(x)) byn_vn_rms[n].push_back(x);
    for (const auto& [n, x] : class_means(s, from, to, &SampleClass::dndt_angle_rms))
      if (std::isfinite(x)) byn_angle_rms[n].push_back(x);
    for (const auto& [n, x] : class_means(s, from, to, &SampleClass::dadt_track)) byn_track[n].push_back(x);
    for (const auto& [n, x] : dn) dtheta[n].push_back(x);
    const auto five = dn.find(5);
    if (five != dn.end() && five->second != 0.0)
      for (const auto& [n, x] : dn) scaled[n].push_back(x / std::fabs(five->second));
    // |<Delta_theta_5>| against t~ on log-log axes.
    {
      std::vector<double> lt, ld;
      for (const SampleClass& c : s.classes)
        if (c.n == 5 && in(c.t_tilde, from, to) && c.t_tilde > 0 && c.dtheta != 0.0) {
          lt.push_back(std::log(c.t_tilde));
          ld.push_back(std::log(std::fabs(c.dtheta)));
        }
      if (lt.size() >= 3) {
        const LineFit g = fit_line(lt, ld);
        if (std::isfinite(g.slope)) exponent.push_back(g.slope);
      }
    }
    // Aboav-Weaire and Lewis over the side numbers present (at least three).
    if (mn.size() >= 3) {
      std::vector<double> n, nm, ar;
      for (const auto& [k, x] : mn) {
        n.push_back(k);
        nm.push_back(k * x);
        ar.push_back(an.at(k));
      }
      const LineFit aw = fit_line(n, nm), lw = fit_line(n, ar);
      if (std::isfinite(aw.slope)) aboav.push_back(6.0 - aw.slope);
      if (std::isfinite(lw.slope)) lewis.push_back(lw.slope);
    }
    // Under shear: the window's stress, its fluctuations, T1s per unit strain, the texture.
    {
      std::vector<double> sxy, sn1;
      double first = NAN, last = NAN, bubbles = 0, a = 0;
      for (const SampleRow& r : s.rows)
        if (in(r.t_tilde, from, to)) {
          if (std::isnan(first)) first = r.strain;
          last = r.strain;
          sxy.push_back(r.stress_xy);
          sn1.push_back(r.n1);
          bubbles += r.bubbles;
          a += r.texture_anisotropy;
        }
      if (sxy.size() >= 2 && last > first) {
        const Estimate es = mean_error(sxy), en = mean_error(sn1);
        const double k = static_cast<double>(sxy.size());
        stress.push_back(es.value);
        n1.push_back(en.value);
        stress_sd.push_back(es.error * std::sqrt(k));  // the rows' standard deviation
        n1_sd.push_back(en.error * std::sqrt(k));
        anisotropy.push_back(a / k);
        int64_t t1 = 0;
        for (const SampleEvent& ev : s.events)
          if (in(ev.t_tilde, from, to) && (ev.kind == "T1" || ev.kind == "contact")) ++t1;
        t1_rate.push_back(static_cast<double>(t1) / ((bubbles / k) * (last - first)));
      }
    }
    // Rates per bubble per unit t~: counts over the integral of N dt~ over the rows in the window.
    check_bookkeeping(s, v.bookkeeping);
    {
      double exposure = 0.0;
      const SampleRow* prev = nullptr;
      for (const SampleRow& r : s.rows) {
        if (!in(r.t_tilde, from, to)) continue;
        if (prev) exposure += 0.5 * (prev->bubbles + r.bubbles) * (r.t_tilde - prev->t_tilde);
        prev = &r;
      }
      if (exposure > 0.0) {
        int64_t macro = 0, micro = 0, blocked = 0;
        std::set<std::pair<int64_t, int64_t>> films;
        std::map<std::string, double> g, l;
        for (const char* k : {"T1_macroscopic", "T1_microscopic", "T2_3", "T2_4", "T2_5", "T2_other"}) g[k] = l[k] = 0.0;
        const bool sides = !s.events.empty() && s.events.front().has_sides;
        for (const SampleEvent& ev : s.events) {
          if (!in(ev.t_tilde, from, to)) continue;
          if (ev.kind == "T1" || ev.kind == "contact") ++(ev.macroscopic ? macro : micro);
          if (ev.kind == "T1_blocked") {
            ++blocked;
            if (ev.bubbles.size() >= 2)
              films.insert({std::min(ev.bubbles[0], ev.bubbles[1]), std::max(ev.bubbles[0], ev.bubbles[1])});
          }
          const std::string k = flux_class(ev);
          if (!sides || k.empty()) continue;
          const SideFlux flux = side_flux(sides_of(ev));
          g[k] += static_cast<double>(flux.gained);
          l[k] += static_cast<double>(flux.lost);
        }
        double held = 0.0;
        int64_t counted = 0;
        for (const SampleRow& r : s.rows)
          if (in(r.t_tilde, from, to) && r.bubbles > 0) {
            held += r.held_films / r.bubbles;
            ++counted;
          }
        if (counted > 0 && std::isfinite(held)) held_per_bubble.push_back(held / static_cast<double>(counted));
        macro_rate.push_back(static_cast<double>(macro) / exposure);
        micro_rate.push_back(static_cast<double>(micro) / exposure);
        blocked_rate.push_back(static_cast<double>(blocked) / exposure);
        if (!films.empty()) per_film.push_back(static_cast<double>(blocked) / static_cast<double>(films.size()));
        if (sides)
          for (const auto& [k, x] : g) {
            gained[k].push_back(x / exposure);
            lost[k].push_back(l[k] / exposure);
          }
      }
    }
    // Events in the window.
    EventTally tally = tally_events(s, [&](double when) { return in(when, from, to); });
    std::map<int, int>& t2n = tally.t2_by_sides;
    const int t2 = tally.t2, t1 = tally.t1_macro;
    v.t1_macro += t1;
    v.t2 += t2;
    if (t2 > 0) {
      for (int n : t2_sides) t2frac[n].push_back(static_cast<double>(t2n[n]) / t2);
      ratio.push_back(static_cast<double>(t1) / t2);
    }
  }
  v.growth_amplitude = mean_error(growth);
  v.energy_ratio = mean_error(energy);
  v.mu2 = mean_error(mu2);
  v.dtheta5_exponent = mean_error(exponent);
  v.aboav_a = mean_error(aboav);
  v.lewis_slope = mean_error(lewis);
  v.t1_t2_ratio = mean_error(ratio);
  v.t1_macro_rate = mean_error(macro_rate);
  v.t1_micro_rate = mean_error(micro_rate);
  v.t1_blocked_rate = mean_error(blocked_rate);
  v.blocks_per_film = mean_error(per_film);
  v.held_per_bubble = mean_error(held_per_bubble);
  for (const auto& [k, x] : gained) v.sides_gained[k] = mean_error(x);
  for (const auto& [k, x] : lost) v.sides_lost[k] = mean_error(x);
  if (v.bookkeeping.unchecked_samples > 0)
    v.notes.push_back("side bookkeeping and side fluxes: " + std::to_string(v.bookkeeping.unchecked_samples) +
                      " samples' event logs have no side numbers (written by an older froth)");
  v.sheared = !stress.empty();
  if (v.sheared) {
    v.stress_xy = mean_error(stress);
    v.stress_xy_fluctuation = mean_error(stress_sd);
    v.n1 = mean_error(n1);
    v.n1_fluctuation = mean_error(n1_sd);
    v.t1_per_bubble_strain = mean_error(t1_rate);
    v.texture_anisotropy = mean_error(anisotropy);
  }
  {
    std::set<int> sides;
    for (const auto& pn : per_sample_p)
      for (const auto& [n, x] : pn) sides.insert(n);
    for (const auto& pn : per_sample_p) {
      if (pn.empty()) continue;  // no structure rows in the window
      for (int n : sides) {
        const auto it = pn.find(n);
        p[n].push_back(it == pn.end() ? 0.0 : it->second);
      }
    }
  }
  v.p = mean_errors(p);
  v.dtheta = mean_errors(dtheta);
  v.dtheta_scaled = mean_errors(scaled);
  v.t2_fraction = mean_errors(t2frac);
  v.area_ratio = mean_errors(byn_area);
  v.aboav_m = mean_errors(byn_m);
  v.dadt = mean_errors(byn_dadt);
  v.dndt = mean_errors(byn_dndt);
  v.dndt_von_neumann = mean_errors(byn_vn);
  v.dndt_angle = mean_errors(byn_angle);
  v.dndt_von_neumann_rms = mean_errors(byn_vn_rms);
  v.dndt_angle_rms = mean_errors(byn_angle_rms);
  v.dadt_track = mean_errors(byn_track);
  if (growth.size() < samples.size())
    v.notes.push_back("growth amplitude: " + std::to_string(samples.size() - growth.size()) +
                      " sample(s) have fewer than 3 rows in the window");
  if (v.t2 < 10)
    v.notes.push_back("only " + std::to_string(v.t2) + " T2s in the window: the T2 fractions and "
                      "R_T1/R_T2 mean little");
  if (samples.size() < 2)
    v.notes.push_back("one sample: no error bars (an ensemble gives them)");
  size_t without = 0;
  for (const Sample& s : samples) without += s.classes.empty();
  if (without > 0)
    v.notes.push_back(std::to_string(without) + " sample(s) have no structure.csv (runs made before "
                      "froth measured it): p(n), angle deviations, Lewis and Aboav-Weaire come "
                      "from the others only");
  return v;
}

namespace {
// A bin's estimates, and their indices into the per-sample values binned_series gathers.
constexpr std::array kBinValues = {&Bin::bubbles, &Bin::mean_area, &Bin::energy_ratio,
                                   &Bin::mu2,     &Bin::dtheta5,   &Bin::t2_3,
                                   &Bin::t2_4,    &Bin::t2_5,      &Bin::t1_t2_ratio};
enum BinValue { kBubbles, kMeanArea, kEnergyRatio, kMu2, kDtheta5, kT2Of3, kT2Of4, kT2Of5, kT1T2Ratio };
static_assert(kT1T2Ratio + 1 == kBinValues.size());
}  // namespace

namespace {

// The first t~ at which g(row) reaches x from below (linear between rows; the first row's
// time if it is there already); NaN if it never does. past_start: the first row is past x.
template <class G>
double first_time(const Sample& s, G&& g, double x, bool* past_start = nullptr) {
  for (size_t r = 0; r < s.rows.size(); ++r) {
    const double y = g(s.rows[r]);
    if (y < x) continue;
    if (r == 0) {
      if (past_start) *past_start = y > x;
      return s.rows[0].t_tilde;
    }
    const double y0 = g(s.rows[r - 1]), t0 = s.rows[r - 1].t_tilde;
    return t0 + (x - y0) / (y - y0) * (s.rows[r].t_tilde - t0);
  }
  return std::nan("");
}

}  // namespace

double time_at_area_ratio(const Sample& s, double ratio) {
  if (s.rows.empty() || !(s.rows.front().mean_area > 0.0)) return std::nan("");
  const double a0 = s.rows.front().mean_area;
  return first_time(s, [&](const SampleRow& r) { return r.mean_area / a0; }, ratio);
}

std::pair<double, double> window_in_time(const std::vector<Sample>& samples, WindowBy by, double lo, double hi) {
  if (samples.empty()) throw InputError("no samples to find the window in");
  double t[2] = {0.0, 0.0};
  const double bounds[2] = {lo, hi};
  for (const Sample& s : samples) {
    if (s.rows.empty() || !(s.rows.front().mean_area > 0.0)) throw InputError(s.name + ": no rows");
    const SampleRow &first = s.rows.front(), &last = s.rows.back();
    for (int k = 0; k < 2; ++k) {
      // By bubbles on the count itself (-N reaches -N_k), so that a run that stopped at
      // exactly N_k bubbles reaches it.
      bool past = false;
      const double tk = by == WindowBy::AreaRatio
                            ? first_time(s, [&](const SampleRow& r) { return r.mean_area / first.mean_area; }, bounds[k], &past)
                            : first_time(s, [](const SampleRow& r) { return -r.bubbles; }, -bounds[k], &past);
      char msg[320];
      if (past && k == 0 && by == WindowBy::Bubbles) {  // (<A>/A0 starts at 1, and R1 >= 1)
        std::snprintf(msg, sizeof msg, "%s starts with %g bubbles, fewer than the window's %g", s.name.c_str(),
                      first.bubbles, bounds[k]);
        throw InputError(msg);
      }
      if (!std::isfinite(tk)) {
        if (by == WindowBy::AreaRatio)
          std::snprintf(msg, sizeof msg, "%s never reaches <A>/A0 = %g: it ends at t~ = %g with <A>/A0 = %g", s.name.c_str(),
                        bounds[k], last.t_tilde, last.mean_area / first.mean_area);
        else
          std::snprintf(msg, sizeof msg, "%s never comes down to %g bubbles: it ends at t~ = %g with %g", s.name.c_str(),
                        bounds[k], last.t_tilde, last.bubbles);
        throw InputError(msg);
      }
      t[k] += tk / static_cast<double>(samples.size());
    }
  }
  return {t[0], t[1]};
}

std::vector<Bin> binned_series(const std::vector<Sample>& samples, int per_decade) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const Sample& s : samples)
    for (const SampleRow& r : s.rows)
      if (r.t_tilde > 0) {
        lo = std::min(lo, r.t_tilde);
        hi = std::max(hi, r.t_tilde);
      }
  const std::vector<double> edges = log_bin_edges(lo, hi * (1 + 1e-12), per_decade);
  std::vector<Bin> bins;
  for (size_t k = 0; k + 1 < edges.size(); ++k) {
    Bin b;
    b.lo = edges[k];
    b.hi = edges[k + 1];
    // One value per sample for each of the bin's estimates, in the order of kBinValues.
    std::array<std::vector<double>, kBinValues.size()> x;
    for (const Sample& s : samples) {
      double n = 0, a = 0, e = 0, m = 0;
      int rows = 0;
      for (const SampleRow& r : s.rows)
        if (r.t_tilde >= b.lo && r.t_tilde < b.hi) {
          n += r.bubbles;
          a += r.mean_area;
          e += r.energy_ratio;
          m += r.mu2;
          ++rows;
        }
      if (rows) {
        x[kBubbles].push_back(n / rows);
        x[kMeanArea].push_back(a / rows);
        x[kEnergyRatio].push_back(e / rows);
        x[kMu2].push_back(m / rows);
      }
      double d = 0;
      int lines = 0;
      for (const SampleClass& c : s.classes)
        if (c.n == 5 && c.t_tilde >= b.lo && c.t_tilde < b.hi) {
          d += std::fabs(c.dtheta);
          ++lines;
        }
      if (lines) x[kDtheta5].push_back(d / lines);
      EventTally tally = tally_events(s, [&](double when) { return when >= b.lo && when < b.hi; });
      if (const int t2 = tally.t2; t2 > 0) {
        for (int sides = 3; sides <= 5; ++sides)
          x[kT2Of3 + sides - 3].push_back(static_cast<double>(tally.t2_by_sides[sides]) / t2);
        x[kT1T2Ratio].push_back(static_cast<double>(tally.t1_macro) / t2);
      }
    }
    if (x[kBubbles].empty()) continue;
    for (size_t i = 0; i < kBinValues.size(); ++i) b.*kBinValues[i] = mean_error(x[i]);
    bins.push_back(b);
  }
  return bins;
}

}  // namespace froth

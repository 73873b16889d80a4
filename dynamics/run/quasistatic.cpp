#include "dynamics/run/quasistatic.hpp"

#include <cmath>

#include "dynamics/processes/topology.hpp"
#include "geometry/errors.hpp"
#include "geometry/shear.hpp"
#include "geometry/stats.hpp"

namespace froth {

void check_quasi_static_params(const QuasiStaticParams& q) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw InputError(what);
  };
  need(std::isfinite(q.to), "the strain to reach (--to) must be a number");
  need(q.increment > 0.0 && std::isfinite(q.increment), "the strain increment must be > 0");
  need(q.force_tolerance > 0.0 && std::isfinite(q.force_tolerance), "the force tolerance must be > 0");
  need(q.max_relax_steps > 0, "the relaxation's step limit must be > 0");
}

namespace {

// The run's callbacks during a relaxation: events go to the shear observer, a failure is
// kept for the error, everything else (rows, snapshots, checkpoints) is the driver's.
class Relaxation : public RunObserver {
 public:
  Relaxation(ShearObserver& obs, const Froth& f, int64_t& t1) : obs_(obs), froth_(f), t1_(t1) {}
  void row(const SeriesRow&) override {}
  void snapshot(const Froth&, int64_t) override {}
  void checkpoint(const Froth&, const RunState&) override {}
  void event(const TopoEvent& e, const SeriesRow&) override {
    if (e.kind == EventKind::T1 || e.kind == EventKind::Contact) ++t1_;
    obs_.event(e, froth_.strain);
  }
  void failure(const Froth&, const std::string& message) override { failure_ = message; }
  const std::string& failure_message() const { return failure_; }

 private:
  ShearObserver& obs_;
  const Froth& froth_;
  int64_t& t1_;
  std::string failure_;
};

}  // namespace

void quasi_static_shear(Froth& f, const ModelParams& model, const RunParams& run,
                        const QuasiStaticParams& q, ShearObserver& obs) {
  check_quasi_static_params(q);
  ModelParams fixed_gas = model;
  fixed_gas.D = 0.0;
  fixed_gas.shear = {};  // the strain is the driver's increments
  RunParams relax = run;
  relax.t_tilde_end = 0.0;
  relax.stop_bubbles = 0;
  relax.wall_seconds = 0.0;
  relax.snapshot_times.clear();
  relax.checkpoint_steps = 0;
  relax.checkpoint_seconds = 0.0;
  relax.series_interval = 0.0;
  relax.stop_speed = q.force_tolerance * model.gamma * model.sigma;
  relax.max_steps = q.max_relax_steps;
  int64_t t1 = 0;
  double e0 = 0.0;
  const double start = f.strain, span = q.to - start;
  const int64_t increments = static_cast<int64_t>(std::ceil(std::fabs(span) / q.increment - 1e-9));
  for (int64_t k = 0; k <= increments; ++k) {
    if (k > 0) {
      // Each increment's strain from the start, so that rounding does not add up.
      const double target = k == increments ? q.to : start + std::copysign(q.increment * static_cast<double>(k), span);
      shear_affinely(f, target - f.strain);
    }
    RunState state;
    Relaxation watch(obs, f, t1);
    const RunResult r = froth::run(f, fixed_gas, relax, state, watch);
    if (r.end != RunEnd::Finished)
      throw GeometryError("quasi-static shear at strain " + std::to_string(f.strain) + ": the relaxation " +
                          (watch.failure_message().empty() ? r.reason : watch.failure_message()));
    if (r.reason != kReachedEquilibrium)
      throw GeometryError("quasi-static shear at strain " + std::to_string(f.strain) +
                          ": no mechanical equilibrium within " + std::to_string(q.max_relax_steps) +
                          " steps (the largest vertex speed is still " + std::to_string(r.last.max_speed) +
                          "); raise the force tolerance or the step");
    const FrothStats s = froth_stats(f, model.sigma);
    const Stress st = froth_stress(f, model.sigma);
    if (k == 0) e0 = s.energy;
    ShearRow row;
    row.strain = f.strain;
    row.energy = s.energy;
    row.energy_ratio = s.energy / e0;
    row.stress_xy = st.xy();
    row.n1 = st.n1();
    row.t1 = t1;
    row.relax_steps = r.step;
    obs.row(row, f);
  }
}

}  // namespace froth

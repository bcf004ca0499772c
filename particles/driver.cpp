#include "particles/driver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/errors.hpp"
#include "core/provenance.hpp"
#include "core/stop_signals.hpp"
#include "particles/dem_io.hpp"

namespace magpile::dem {
namespace {

std::string clock_string(double s) {
  if (!std::isfinite(s)) return "?";
  char b[64];
  const long t = long(s);
  if (t >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  return b;
}

struct Progress {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  std::int64_t s0;
  explicit Progress(std::int64_t first) : s0(first) {}
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
  void print(const Simulation& sim, std::int64_t total) const {
    const double el = elapsed(), rate = double(sim.steps() - s0) / std::max(el, 1e-9);
    std::fprintf(stderr, "dem: step %lld/%lld  t = %.4f s  %zu grains (%lld in, %lld out)  %.0f steps/s  ETA %s\n",
                 (long long)sim.steps(), (long long)total, sim.time(), sim.grains().size(), (long long)sim.inserted(),
                 (long long)sim.removed(), rate, clock_string(double(total - sim.steps()) / rate).c_str());
  }
};

void write_run(const std::string& path, const std::string& kind, const Params& p, const Simulation& sim,
               const Observer& obs, double wall, std::int64_t steps_here, RunCost total) {
  H5Writer w(path, kind, &p);
  obs.write(w);
  write_configuration(w, "/final", sim.grains());
  w.group("/summary");
  w.attr("/summary", "steps", sim.steps());
  w.attr("/summary", "time_s", sim.time());
  w.attr("/summary", "inserted", sim.inserted());
  w.attr("/summary", "removed", sim.removed());
  w.attr("/summary", "wall_s", wall);
  w.attr("/summary", "ms_per_step", steps_here > 0 ? 1e3 * wall / double(steps_here) : 0.0);
  w.attr("/summary", "total_wall_s", total.wall_s);
  w.attr("/summary", "total_cpu_s", total.cpu_s);
  w.attr("/summary", "damping_coef", sim.config().laws.damping_coef);
  if (!total.segments.empty()) w.attr("/summary", "segments", total.segments.dump());
  w.commit();
}

nlohmann::json summary_json(const Simulation& sim, const Observer& obs, double wall, std::int64_t steps_here, RunCost total) {
  nlohmann::json j = obs.summary();
  j["steps"] = sim.steps();
  j["time_s"] = sim.time();
  j["grains"] = sim.grains().size();
  j["inserted"] = sim.inserted();
  j["removed"] = sim.removed();
  j["wall_s"] = wall;
  j["ms_per_step"] = steps_here > 0 ? 1e3 * wall / double(steps_here) : 0.0;
  j["total_wall_s"] = total.wall_s;
  j["total_cpu_s"] = total.cpu_s;
  j["damping_coef"] = sim.config().laws.damping_coef;
  if (!total.segments.empty()) j["segments"] = total.segments;
  return j;
}

// A run stopped by a signal keeps stepping, for at most this long, to a step after which its checkpoint
// resumes bit for bit: one that rebuilt every list (an insertion or a removal, every few thousand
// steps) at a multiple of magnet.mts_every. Past it, the next such step is made one by a forced rebuild.
constexpr int kStopGraceSeconds = 5;

bool resumes_exactly(const Simulation& sim, const DemConfig& cfg) {
  return sim.rebuilt_all_lists() && sim.steps() % cfg.mts_every == 0;
}

}  // namespace

nlohmann::json run_pile(const Params& p, const RunOptions& o) {
  const DemConfig cfg = DemConfig::from(p);
  require_stable_time_step(cfg);
  Simulation sim(cfg);
  Observer obs(cfg);
  // Snapshots go to files beside the output as they are taken (particles/snapshots.hpp).
  const std::string base = o.output.size() > 3 && o.output.ends_with(".h5") ? o.output.substr(0, o.output.size() - 3) : o.output;
  if (!o.output.empty() && cfg.observe.snapshot_every > 0) obs.write_snapshots_as(base, p);
  sim.force_rebuild_at(cfg.run.checkpoint_every);
  RunCost before;  // what earlier parts of a resumed run cost
  if (o.resume) {
    before = read_checkpoint(*o.resume, sim, obs);
  } else {
    if (o.initial) {
      H5Reader r(*o.initial);
      read_configuration(r, "/final", sim);
    } else if (cfg.insert.interval > 0) {
      sim.insert_grain();  // the first grain at t = 0
    }
    sim.refresh();
  }
  Progress prog(sim.steps());
  const double cpu0 = process_cpu_seconds();
  const std::int64_t first_step = sim.steps();
  const auto cost_so_far = [&] {
    return RunCost{before.wall_s + prog.elapsed(), before.cpu_s + process_cpu_seconds() - cpu0,
                   run_segments(before, first_step, sim.steps())};
  };
  std::int64_t here = 0;
  std::size_t events_seen = obs.events().size();  // after a resume, only new events reach the hook
  int stop = 0;  // the signal that asked the run to stop
  std::chrono::steady_clock::time_point stop_deadline;
  while (sim.steps() < cfg.run.steps && (o.max_steps < 0 || here < o.max_steps)) {
    sim.step();
    ++here;
    const std::int64_t s = sim.steps();
    if (s % cfg.observe.every == 0) {
      obs.sample(sim);
      if (o.on_event)
        for (; events_seen < obs.events().size(); ++events_seen) o.on_event(sim, obs, events_seen);
    }
    if (cfg.run.checkpoint_every > 0 && s % cfg.run.checkpoint_every == 0 && !o.checkpoint.empty())
      write_checkpoint(o.checkpoint, p, sim, obs, cost_so_far());
    if (o.progress && s % cfg.run.progress_every == 0) prog.print(sim, cfg.run.steps);
    if (!stop && (stop = stop_signal()) != 0) {
      std::fprintf(stderr, "dem: %s at step %lld: stopping at the next step a checkpoint resumes exactly (another %s stops at once)\n",
                   signal_name(stop).c_str(), (long long)s, signal_name(stop).c_str());
      stop_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kStopGraceSeconds);
    }
    if (stop) {
      if (resumes_exactly(sim, cfg)) break;
      if ((s + 1) % cfg.mts_every == 0 && std::chrono::steady_clock::now() > stop_deadline) sim.request_rebuild();
    }
  }
  if (stop && sim.steps() < cfg.run.steps) {
    std::string what = signal_name(stop) + " stopped the run at step " + std::to_string(sim.steps()) + " of " +
                       std::to_string(cfg.run.steps) + " (t = " + std::to_string(sim.time()) + " s)";
    if (o.checkpoint.empty()) throw Interrupted(stop, what + "; it has no checkpoint file, nothing was saved");
    write_checkpoint(o.checkpoint, p, sim, obs, cost_so_far());
    throw Interrupted(stop, what + "; its state is in the checkpoint '" + o.checkpoint + "'");
  }
  const double wall = prog.elapsed();
  const RunCost total = cost_so_far();
  nlohmann::json j = summary_json(sim, obs, wall, here, total);
  if (!o.output.empty()) {
    write_run(o.output, "dem.run", p, sim, obs, wall, here, total);
    if (cfg.observe.snapshot_every > 0) {
      j["snapshots"] = obs.snapshots();
      j["snapshot_folder"] = base + ".snap";
      j["snapshot_index"] = base + ".snap.xmf";
    }
  }
  return j;
}

nlohmann::json settle_block(const Params& p, const std::string& output, bool progress) {
  const DemConfig cfg = DemConfig::from(p);
  require_stable_time_step(cfg);
  Container box;
  box.insertion = false;
  Simulation sim(cfg, box);
  Observer obs(cfg);
  // Grains on a square lattice of pitch 1.05 d_max against the left wall, each nudged sideways
  // by up to 0.05 d so the block does not stay a perfect stack.
  const double dmax = cfg.d_mean + cfg.d_cut * cfg.d_sigma, pitch = 1.05 * dmax;
  const auto cols = std::max<std::int64_t>(1, std::int64_t(cfg.settle.width * cfg.d_mean / pitch));
  if (double(cols) * pitch > cfg.length)
    throw InputError("settle.width = " + std::to_string(cfg.settle.width) + " d does not fit in container.length");
  std::mt19937_64 jitter(cfg.seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  // In 3D the lattice also fills the width: layers of cols x rows grains, rows across z.
  const std::int64_t rows = cfg.dim == 3 ? std::max<std::int64_t>(1, std::int64_t(cfg.width / pitch)) : 1;
  const double z0 = cfg.dim == 3 ? 0.5 * (cfg.width - double(rows - 1) * pitch) : 0.0;
  for (std::int64_t k = 0; k < cfg.settle.n; ++k) {
    const std::int64_t c = k % cols, r = (k / cols) % rows, layer = k / (cols * rows);
    const double x = (double(c) + 0.5) * pitch + u(jitter) * cfg.d_mean * (c ? 1.0 : 0.0);
    const double y = (double(layer) + 0.55) * pitch;
    const double z = z0 + double(r) * pitch + (rows > 1 ? u(jitter) * cfg.d_mean : 0.0);
    sim.add_grain(std::max(x, 0.5 * dmax), y, z, sim.sample_diameter(), false);
  }
  sim.refresh();
  const auto total = std::llround(cfg.settle.time / cfg.dt);
  Progress prog(0);
  while (sim.steps() < total) {
    sim.step();
    if (sim.steps() % cfg.observe.every == 0) obs.sample(sim);
    if (progress && sim.steps() % cfg.run.progress_every == 0) prog.print(sim, total);
  }
  const double wall = prog.elapsed();
  if (!output.empty()) write_run(output, "dem.settle", p, sim, obs, wall, sim.steps(), RunCost{wall, process_cpu_seconds()});
  auto j = summary_json(sim, obs, wall, sim.steps(), RunCost{wall, process_cpu_seconds()});
  const SurfaceFit s = fit_surface(sim.grains().x, sim.grains().y, cfg);
  j["alpha_final_deg"] = s.alpha_deg;
  j["roughness_final_d"] = s.roughness_d;
  j["kinetic_energy_J"] = sim.kinetic_energy();
  return j;
}

}  // namespace magpile::dem

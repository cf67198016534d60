// sunfleet-tune: fly one controller and record it, tune the sliding-mode gains with PSO,
// and compare the controllers the way the paper's Table 2 and Figs. 3–5 do.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <CLI/CLI.hpp>
#include <sunfleet/cli/cli.hpp>
#include <nlohmann/json.hpp>

#include "sunfleet/flight/gains.hpp"
#include "sunfleet/flight/simulation.hpp"
#include "sunfleet/log/log.hpp"
#include "sunfleet/log/progress.hpp"
#include "sunfleet/install/paths.hpp"
#include "sunfleet/plot/plot.hpp"
#include "sunfleet/tune/cost.hpp"
#include "sunfleet/tune/pso.hpp"
#include "tune_study.hpp"

namespace fs = std::filesystem;
using namespace sunfleet;
using flight::ControllerConfig;
using flight::ControllerType;
using flight::Metrics;
using tune_cli::StudyOptions;
using tune_cli::run_study;

namespace {

auto logger() { return log::get("tune"); }

/// What the common options name: the plant and where results go.
struct Common {
  std::string params_file;
  std::string out_dir = "sunfleet-tune-out";

  flight::Params params() const {
    return params_file.empty() ? flight::load_params(install::share_file("default_params.json"))
                               : flight::load_params(params_file);
  }
  fs::path out(const std::string& name) const {
    fs::create_directories(out_dir);
    return fs::path(out_dir) / name;
  }
};

ControllerConfig gains_for(ControllerType type, const std::string& file) { return tune_cli::gains_for(type, file); }

/// A recorded run, decimated for files and plots.
struct Trace {
  std::vector<double> t;
  std::vector<flight::State> x;
  std::vector<flight::Reference> r;
  std::vector<flight::Command> c;
  std::vector<flight::RotorSpeeds> w;
};

Metrics fly(const ControllerConfig& cfg, const flight::Params& p, const flight::Scenario& s, Trace& trace,
            int every) {
  const auto controller = flight::make_controller(cfg, p);
  long k = 0;
  return flight::simulate(p, *controller, s, [&](const flight::Sample& smp) {
    if (k++ % every) return;
    trace.t.push_back(smp.t);
    trace.x.push_back(smp.x);
    trace.r.push_back(smp.r);
    trace.c.push_back(smp.command);
    trace.w.push_back(smp.omega);
  });
}

void write_csv(const Trace& tr, const fs::path& file) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
  out << "t,x,vx,y,vy,z,vz,phi,dphi,theta,dtheta,psi,dpsi,"
         "x_ref,y_ref,z_ref,yaw_ref,phi_ref,theta_ref,u1,u2,u3,u4,ux,uy,w1,w2,w3,w4\n";
  out << std::setprecision(9);
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    out << tr.t[i];
    for (int j = 0; j < 12; ++j) out << ',' << tr.x[i][j];
    const auto& r = tr.r[i];
    const auto& c = tr.c[i];
    out << ',' << r.position.x() << ',' << r.position.y() << ',' << r.position.z() << ',' << r.yaw << ','
        << c.attitude_ref[0] << ',' << c.attitude_ref[1];
    for (int j = 0; j < 4; ++j) out << ',' << c.u[j];
    out << ',' << c.virtual_xy[0] << ',' << c.virtual_xy[1];
    for (int j = 0; j < 4; ++j) out << ',' << tr.w[i][j];
    out << '\n';
  }
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

void print_metrics(const std::string& label, const Metrics& m) {
  std::printf("%s: J(e) %.4g  J(u) %.6g (hover floor %.6g)  J1 %.4g  J2 %.5g (floor %.5g)\n", label.c_str(), m.je,
              m.ju, m.ju_floor, m.j1, m.j2, m.j2_floor);
  std::printf("%*s  rms %.4f m  max %.4f m  settling %s  energy %.1f J  chattering %.4g%s\n",
              static_cast<int>(label.size()), "", m.rms_position_error, m.max_position_error,
              m.settled ? (std::to_string(m.settling_time).substr(0, 5) + " s").c_str() : "never", m.energy,
              m.chattering, m.diverged ? "  DIVERGED" : "");
}

int run_simulate(const Common& common, const std::string& controller, const std::string& gains_file,
                 const std::string& scenario, const std::string& filter_mode, int every) {
  const flight::Params p = common.params();
  ControllerConfig cfg = gains_file.empty() ? gains_for(flight::controller_type_from_string(controller), "")
                                            : flight::load_controller_config(gains_file);
  if (!filter_mode.empty()) {
    nlohmann::json j = flight::to_json(cfg);
    j["attitude_reference"]["mode"] = filter_mode;
    cfg = flight::controller_config_from_json(j, "--reference-derivatives");
  }
  const flight::Scenario s = flight::make_scenario(scenario);
  Trace tr;
  const Metrics m = fly(cfg, p, s, tr, every);
  const fs::path csv = common.out("simulate_" + std::string(flight::to_string(cfg.type)) + "_" + scenario + ".csv");
  write_csv(tr, csv);
  print_metrics(std::string(flight::to_string(cfg.type)) + " on " + scenario, m);
  logger()->info("wrote {} ({} rows)", csv.string(), tr.t.size());
  return m.diverged ? cli::exit_code::diverged : cli::exit_code::ok;
}

std::string table1(const ControllerConfig& c) {
  std::ostringstream s;
  const auto row = [&](const char* name, const flight::ChannelVector& v) {
    s << "| " << name << " |";
    for (int i = 0; i < flight::kChannels; ++i) s << ' ' << std::setprecision(5) << v[i] << " |";
    s << '\n';
  };
  s << "| Parameter | x | y | z | φ | θ | ψ |\n|---|---|---|---|---|---|---|\n";
  if (c.type == ControllerType::pid) {
    row("kp (1/s²)", c.pid.kp);
    row("ki (1/s³)", c.pid.ki);
    row("kd (1/s)", c.pid.kd);
  } else {
    row("k (k1..k6)", c.sliding.k);
    row(c.type == ControllerType::smc ? "c" : "λ", c.sliding.lambda);
  }
  return s.str();
}

struct TuneOptions {
  std::string controller = "ntsmc";
  int runs = 6;
  tune::PsoConfig pso;
  double alpha = 0.99;
  std::vector<std::string> seed_gains;
  std::vector<std::string> scenarios{"offset"};
  std::string base;
};

int run_tune(const Common& common, const TuneOptions& o) {
  const ControllerType type = flight::controller_type_from_string(o.controller);
  const ControllerConfig base = gains_for(type, o.base);
  if (base.type != type)
    throw std::invalid_argument(o.base + ": holds " + std::string(flight::to_string(base.type)) + " gains, not " + o.controller);
  tune::CostConfig cost = tune::default_cost(base);
  cost.nominal = common.params();
  cost.alpha = o.alpha;
  cost.scenarios.clear();
  for (const auto& name : o.scenarios) cost.scenarios.push_back(flight::make_scenario(name));
  const tune::Bounds bounds = tune::search_bounds(type);
  tune::PsoConfig pso = o.pso;
  for (const auto& file : o.seed_gains) {
    const ControllerConfig seed = flight::load_controller_config(file);
    if (seed.type != type) throw std::invalid_argument(file + ": holds " + std::string(flight::to_string(seed.type)) + " gains, not " + o.controller);
    pso.seeds.push_back(tune::tuned_parameters(seed));
  }

  const std::size_t steps = static_cast<std::size_t>(o.runs) * (pso.iterations + 1);
  log::ProgressBar bar("PSO " + o.controller, steps);
  const auto t0 = std::chrono::steady_clock::now();
  const auto objective = [&cost](const Eigen::VectorXd& g, double bound) { return tune::bounded_cost(cost, g, bound); };
  const tune::MultiRunResult result =
      tune::minimize_runs(objective, bounds, pso, o.runs, [&](const tune::Progress& pr) {
        std::ostringstream status;
        status << "run " << pr.run + 1 << "/" << pr.runs << " best J " << std::setprecision(5) << pr.best_cost;
        bar.update(static_cast<std::size_t>(pr.run) * (pr.iterations + 1) + pr.iteration + 1, status.str());
      });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const tune::PsoResult& best = result.best();
  std::ostringstream status;
  status << "best J " << std::setprecision(6) << best.best_cost << " in " << std::setprecision(3) << seconds << " s";
  bar.finish(status.str());
  if (!best.found_finite()) {
    logger()->error("every evaluation failed: {}", best.first_failure);
    return cli::exit_code::failure;
  }

  const ControllerConfig tuned = tune::with_parameters(cost.base, best.best);
  nlohmann::json j = flight::to_json(tuned);
  std::ostringstream desc;
  desc << "PSO: " << o.runs << " runs x " << pso.particles << " particles x " << pso.iterations
       << " iterations, seed " << pso.seed << ", alpha " << o.alpha << ", best run " << result.best_run + 1
       << ", J = " << std::setprecision(6) << best.best_cost;
  j["description"] = desc.str();
  const fs::path gains_file = common.out("gains_" + o.controller + ".json");
  std::ofstream(gains_file) << j.dump(2) << '\n';

  const tune::Evaluation eval = tune::evaluate(cost, best.best);
  // J carries the constant (1 − α)(m g)² that hovering costs whatever the gains; the
  // plot shows what is left so the convergence is visible on a log axis.
  double floor = 0;
  for (const auto& m : eval.metrics) floor += (1.0 - o.alpha) * m.j2_floor;
  std::ofstream md(common.out("table1_" + o.controller + ".md"));
  md << "# " << o.controller << " gains found by PSO (the shape of the paper's Table 1)\n\n"
     << desc.str() << "\n\n"
     << table1(tuned) << "\nRuns (best J of each): ";
  for (std::size_t r = 0; r < result.runs.size(); ++r) md << (r ? ", " : "") << std::setprecision(6) << result.runs[r].best_cost;
  md << "\n\nJ includes the hover floor (1 − α)(m g)² = " << std::setprecision(6) << floor
     << " that no gain can change.\n\nWall time " << std::setprecision(4) << seconds << " s.\n";

  std::ofstream csv(common.out("convergence_" + o.controller + ".csv"));
  csv << "iteration";
  for (std::size_t r = 0; r < result.runs.size(); ++r) csv << ",run" << r + 1;
  csv << '\n' << std::setprecision(9);
  std::vector<plot::Series> curves;
  for (std::size_t r = 0; r < result.runs.size(); ++r) {
    plot::Series s{"run " + std::to_string(r + 1) + (r == result.best_run ? " (best)" : ""), {}, {}};
    for (std::size_t i = 0; i < result.runs[r].history.size(); ++i) {
      if (!(result.runs[r].history[i] - floor > 0)) continue;
      s.x.push_back(static_cast<double>(i));
      s.y.push_back(result.runs[r].history[i] - floor);
    }
    curves.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < result.runs[0].history.size(); ++i) {
    csv << i;
    for (const auto& run : result.runs) csv << ',' << run.history[i];
    csv << '\n';
  }
  plot::save_png({plot::Chart{"PSO convergence, " + o.controller + " (cf. the paper's Fig. 3)", "iteration",
                              "best J − (1−α)(mg)² (s m², s rad², N², N² m²)", curves, true}},
                 common.out("convergence_" + o.controller + ".png"), 1, 1000, 600);

  std::printf("%s", table1(tuned).c_str());
  for (std::size_t i = 0; i < cost.scenarios.size(); ++i) print_metrics(cost.scenarios[i].name, eval.metrics[i]);
  std::printf("PSO wall time %.2f s for %ld evaluations; gains in %s\n", seconds,
              [&] { long n = 0; for (const auto& r : result.runs) n += r.evaluations; return n; }(),
              gains_file.string().c_str());
  return 0;
}

int run_compare(const Common& common, const std::string& scenario, const std::string& ntsmc_file,
                const std::string& smc_file, const std::string& pid_file) {
  const flight::Params p = common.params();
  const flight::Scenario s = flight::make_scenario(scenario);
  const std::vector<std::pair<std::string, ControllerConfig>> controllers{
      {"NTSMC", gains_for(ControllerType::ntsmc, ntsmc_file)},
      {"SMC", gains_for(ControllerType::smc, smc_file)},
      {"PID", gains_for(ControllerType::pid, pid_file)}};
  const int every = 10;
  std::vector<Trace> traces(controllers.size());
  std::vector<Metrics> metrics;
  for (std::size_t i = 0; i < controllers.size(); ++i) metrics.push_back(fly(controllers[i].second, p, s, traces[i], every));

  std::ostringstream md;
  md << "# Controllers compared on the " << scenario << " scenario (the paper's Table 2)\n\n"
     << "| Controller | J(e) = Σ∫e²dt | J(u) = Σ∫u²dt | J_Σ = J(e) + J(u) | J(u) hover floor | RMS error (m) | max error (m) | settling (s) | energy (J) | chattering | \n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const Metrics& m = metrics[i];
    md << "| " << controllers[i].first << (m.diverged ? " (diverged)" : "") << " | " << std::setprecision(5) << m.je
       << " | " << std::setprecision(7) << m.ju << " | " << m.je + m.ju << " | " << m.ju_floor << " | "
       << std::setprecision(4) << m.rms_position_error << " | " << m.max_position_error << " | "
       << (m.settled ? std::to_string(m.settling_time).substr(0, 5) : std::string("never")) << " | "
       << std::setprecision(6) << m.energy << " | " << std::setprecision(4) << m.chattering << " |\n";
  }
  md << "\nJ(u) includes the thrust that hovering alone needs, (m g)² T: the floor column.\n";
  std::ofstream(common.out("table2.md")) << md.str();
  std::printf("%s", md.str().c_str());

  // Fig. 4: tracking and controls. Fig. 5: tracking errors.
  const auto series = [&](std::size_t i, auto value, bool dashed = false, std::string name = "") {
    plot::Series out{name.empty() ? controllers[i].first : name, traces[i].t, {}, dashed};
    for (std::size_t k = 0; k < traces[i].t.size(); ++k) out.y.push_back(value(k));
    return out;
  };
  std::vector<plot::Chart> tracking;
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    plot::Chart c{std::string(axes[a]) + " position", "t (s)", std::string(axes[a]) + " (m)", {}};
    for (std::size_t i = 0; i < controllers.size(); ++i)
      c.series.push_back(series(i, [&, i](std::size_t k) { return traces[i].x[k][2 * a]; }));
    // Last, so each controller keeps its colour across the panels.
    c.series.push_back(series(0, [&](std::size_t k) { return traces[0].r[k].position[a]; }, true, "reference"));
    tracking.push_back(std::move(c));
  }
  const char* controls[] = {"u1 thrust (N)", "u2 roll torque (N m)", "u3 pitch torque (N m)"};
  for (int u = 0; u < 3; ++u) {
    plot::Chart c{controls[u], "t (s)", controls[u], {}};
    for (std::size_t i = 0; i < controllers.size(); ++i)
      c.series.push_back(series(i, [&, i](std::size_t k) { return traces[i].c[k].u[u]; }));
    tracking.push_back(std::move(c));
  }
  plot::save_png(tracking, common.out("tracking.png"), 2, 1400, 1200);

  std::vector<plot::Chart> errors;
  const char* names[] = {"e_x (m)", "e_y (m)", "e_z (m)", "e_φ (rad)", "e_θ (rad)", "e_ψ (rad)"};
  for (int ch = 0; ch < 6; ++ch) {
    plot::Chart c{names[ch], "t (s)", names[ch], {}};
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      c.series.push_back(series(i, [&, i, ch](std::size_t k) {
        const auto& x = traces[i].x[k];
        const auto& r = traces[i].r[k];
        const auto& cm = traces[i].c[k];
        return ch < 3 ? x[2 * ch] - r.position[ch] : x[2 * ch] - cm.attitude_ref[ch - 3];
      }));
    }
    errors.push_back(std::move(c));
  }
  plot::save_png(errors, common.out("errors.png"), 2, 1400, 1200);
  logger()->info("wrote table2.md, tracking.png and errors.png to {}", common.out_dir);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sunfleet-tune: fly, tune (PSO) and compare the quadrotor controllers of the paper", "sunfleet-tune"};
  app.require_subcommand(1);
  Common common;
  app.add_option("--params", common.params_file, "vehicle parameters JSON (default: the shipped defaults)");
  app.add_option("--out", common.out_dir, "folder for the results")->capture_default_str();

  auto* sim = app.add_subcommand("simulate", "fly one controller over one scenario and write a CSV of the run");
  std::string controller = "ntsmc", gains_file, scenario = "sweep", filter_mode;
  int every = 1;
  sim->add_option("--controller", controller, "ntsmc, smc or pid (its shipped gains)")->capture_default_str();
  sim->add_option("--gains", gains_file, "gains JSON (overrides --controller)");
  sim->add_option("--scenario", scenario, "sweep, offset, helix or robust")->capture_default_str();
  sim->add_option("--reference-derivatives", filter_mode, "filter, finite_difference or zero (overrides the gains file)");
  sim->add_option("--every", every, "write one row per N steps")->capture_default_str()->check(cli::positive());

  auto* tn = app.add_subcommand("tune", "PSO of the gains (k and λ, or kp, ki, kd, of six channels) against J = αJ1 + (1−α)J2");
  TuneOptions t;
  tn->add_option("--controller", t.controller, "ntsmc, smc or pid")->capture_default_str();
  tn->add_option("--runs", t.runs, "independent runs, the best kept")->capture_default_str()->check(cli::positive());
  tn->add_option("--particles", t.pso.particles, "swarm size")->capture_default_str()->check(cli::positive());
  tn->add_option("--iterations", t.pso.iterations, "iterations per run")->capture_default_str()->check(cli::non_negative());
  tn->add_option("--alpha", t.alpha, "weight of J1 against J2")->capture_default_str()->check(cli::between(0.0, 1.0));
  tn->add_option("--seed", t.pso.seed, "RNG seed of the first run")->capture_default_str();
  tn->add_option("--threads", t.pso.threads, "evaluation threads (0 = all cores)")->capture_default_str();
  tn->add_option("--w-start", t.pso.w_start, "inertia weight at the first iteration")->capture_default_str();
  tn->add_option("--w-end", t.pso.w_end, "inertia weight at the last iteration")->capture_default_str();
  tn->add_option("--velocity-clamp", t.pso.velocity_clamp, "max |v| as a fraction of each bound's range (0 = off)")
      ->capture_default_str();
  tn->add_option("--base", t.base,
                 "gains JSON whose gamma, boundary layer, reference filter and tilt limit the tuned controller keeps "
                 "(default: the shipped gains of --controller)");
  tn->add_option("--seed-gains", t.seed_gains, "gains JSON placed in the initial swarm (repeatable)");
  tn->add_option("--scenario", t.scenarios, "scenarios the cost flies (repeatable)")->capture_default_str();

  auto* cmp = app.add_subcommand("compare", "NTSMC vs SMC vs PID: Table 2 as Markdown and Figs. 4-5 as PNG");
  std::string ntsmc_file, smc_file, pid_file;
  cmp->add_option("--scenario", scenario, "sweep, offset, helix or robust")->capture_default_str();
  cmp->add_option("--ntsmc", ntsmc_file, "NTSMC gains (default: shipped)");
  cmp->add_option("--smc", smc_file, "SMC gains (default: shipped)");
  cmp->add_option("--pid", pid_file, "PID gains (default: shipped)");

  auto* st = app.add_subcommand("study", "the controller study: boundary layer, reaching, Φ sweep, Monte-Carlo, Pareto");
  StudyOptions so;
  st->add_option("--draws", so.monte_carlo.draws, "Monte-Carlo draws per controller")->capture_default_str()->check(cli::positive());
  st->add_option("--seed", so.monte_carlo.seed, "seed of the draws")->capture_default_str();
  st->add_option("--threads", so.monte_carlo.threads, "simulation threads (0 = all cores)")->capture_default_str();
  st->add_flag("!--ideal", so.monte_carlo.realism, "Monte-Carlo without motor lag, sensor errors and still-air drag");
  st->add_option("--ntsmc", so.ntsmc, "NTSMC gains (default: shipped)");
  st->add_option("--smc", so.smc, "SMC gains (default: shipped)");
  st->add_option("--pid", so.pid, "PID gains (default: shipped)");
  st->add_option("--candidate", so.extra, "another controller for the comparison and the Monte-Carlo, label=gains.json (repeatable)");

  app.footer(cli::exit_codes_help());
  if (const auto done = cli::parse(app, argc, argv)) return *done;
  try {
    if (*sim) return run_simulate(common, controller, gains_file, scenario, filter_mode, every);
    if (*tn) return run_tune(common, t);
    if (*st) return run_study(common.params(), common.out_dir, so);
    return run_compare(common, scenario, ntsmc_file, smc_file, pid_file);
  } catch (const std::exception& e) {
    logger()->error("{}", e.what());
    return cli::exit_code::usage;
  }
}

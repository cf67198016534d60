#include "tune_study.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

#include "sunfleet/log/log.hpp"
#include "sunfleet/log/progress.hpp"
#include "sunfleet/install/paths.hpp"
#include "sunfleet/plot/plot.hpp"
#include "sunfleet/tune/cost.hpp"

namespace fs = std::filesystem;

namespace sunfleet::tune_cli {
namespace {

using flight::ControllerConfig;
using flight::ControllerType;
using flight::Metrics;

/// A Markdown table.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str() const {
    std::ostringstream s;
    const auto line = [&](const std::vector<std::string>& cells) {
      s << '|';
      for (const auto& c : cells) s << ' ' << c << " |";
      s << '\n';
    };
    line(header_);
    s << '|';
    for (std::size_t i = 0; i < header_.size(); ++i) s << "---|";
    s << '\n';
    for (const auto& r : rows_) line(r);
    return s.str();
  }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

std::string num(double v, int digits = 4) {
  if (std::isinf(v)) return "∞ (diverged)";
  if (std::isnan(v)) return "–";
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}
std::string percent(double share) { return num(100.0 * share, 3) + " %"; }
std::string seconds(double t) { return t < 0 ? "never" : num(t, 3) + " s"; }
std::string rms_cell(const Metrics& m) { return m.diverged ? "diverged at " + num(m.duration, 3) + " s" : num(100 * m.rms_position_error, 3) + " cm"; }

class Report {
 public:
  explicit Report(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }
  fs::path path(const std::string& name) const { return dir_ / name; }
  void write(const std::string& name, const std::string& text) {
    std::ofstream out(path(name));
    out << text;
    if (!out) throw std::runtime_error(path(name).string() + ": cannot write");
    index_ << text << '\n';
  }
  void plot(const std::string& name, const std::vector<plot::Chart>& charts, int columns, int w, int h) {
    plot::save_png(charts, path(name), columns, w, h);
    pngs_.push_back(name);
  }
  void finish() {
    index_ << "## Plots\n\n";
    for (const auto& p : pngs_) index_ << "![" << p << "](" << p << ")\n\n";
    std::ofstream(path("study.md")) << index_.str();
  }

 private:
  fs::path dir_;
  std::ostringstream index_;
  std::vector<std::string> pngs_;
};

// Axis titles of the Pareto plots: e sums position (m) and attitude (rad) errors; u sums thrust
// (N), torques (N m) and the dimensionless virtual inputs ux, uy.
const char* const kJeLabel = "J(e) = Σ∫e²dt (m² s, rad² s)";
const char* const kJuLabel = "J(u) = Σ∫u²dt (N² s, N² m² s, s)";

const std::vector<std::string> kScenarios{"sweep", "offset", "helix", "robust_ideal", "robust"};

std::string layer_tables(const std::vector<tune::Candidate>& sliding, const flight::Params& p) {
  Table t({"controller", "scenario", "Φ", "inside the layer (all)", "position channels", "attitude channels",
           "max abs(S)/Φ", "RMS error"});
  for (const auto& c : sliding) {
    for (const auto& name : kScenarios) {
      const tune::LayerOccupancy o = tune::layer_occupancy(c.config, p, flight::make_scenario(name));
      t.row({c.label, name, num(c.config.sliding.boundary_layer), percent(o.inside), percent(o.inside_position),
             percent(o.inside_attitude), num(o.max_ratio, 3), rms_cell(o.metrics)});
    }
  }
  return "## Time inside the boundary layer\n\nShare of (step, channel) samples with abs(S) < Φ. 100 % means "
         "the law never switched: it acted as the continuous law sat(S/Φ) = S/Φ throughout.\n\n" +
         t.str();
}

std::string reaching_table(const std::vector<tune::Candidate>& sliding, const flight::Params& p) {
  const flight::Scenario s = flight::make_scenario("offset");
  const std::vector<double> bands{0.01, 0.01, 0.01, 0.006};
  Table t({"controller", "Φ", "reach x", "reach y", "reach z", "reach ψ", "settle x", "settle y", "settle z",
           "settle ψ", "RMS error"});
  for (const auto& c : sliding) {
    for (const double phi : {c.config.sliding.boundary_layer, 0.0}) {
      ControllerConfig cfg = c.config;
      cfg.sliding.boundary_layer = phi;
      const auto r = tune::reaching(cfg, p, s, bands);
      const auto controller = flight::make_controller(cfg, p);
      const Metrics m = flight::simulate(p, *controller, s);
      t.row({c.label, phi > 0 ? num(phi) : "0 (sign(S))", seconds(r[0].reach), seconds(r[1].reach), seconds(r[2].reach),
             seconds(r[3].reach), seconds(r[0].settle), seconds(r[1].settle), seconds(r[2].settle), seconds(r[3].settle),
             rms_cell(m)});
    }
  }
  return "## Reaching and settling from the offset start\n\nThe `offset` scenario starts 0.5 m off in x, y, z and "
         "0.3 rad in ψ. Reach: first time abs(S) ≤ max(Φ, 1e-3 abs(S(0))). Settle: time after which abs(e) stays within "
         "1 cm (x, y, z) or 0.006 rad (ψ), i.e. 2 % of the offset.\n\n" +
         t.str();
}

std::string phi_tables(Report& report, const std::vector<tune::Candidate>& sliding, const flight::Params& p, int threads) {
  const std::vector<double> phis{0.0, 0.001, 0.003, 0.01, 0.03, 0.05, 0.1, 0.3, 1.0};
  std::string md = "## The boundary layer Φ as a design variable\n\nEach controller's shipped gains with Φ varied; "
                   "chattering is the total variation of u1..u4 per second.\n\n";
  // Φ is in the units of S: those of e for NTSMC's S = e + λ sign(ė)|ė|^γ, of ė for SMC's S = ė + c e.
  const std::string phi = "boundary layer Φ (NTSMC: m, rad; SMC: m/s, rad/s)";
  std::vector<plot::Chart> charts{{"RMS position error against Φ", phi, "RMS error (m)", {}, true, true},
                                  {"chattering against Φ", phi, "chattering (N/s, N m/s)", {}, true, true},
                                  {"time inside the layer against Φ", phi, "share inside (%)", {}, false, true}};
  for (const char* scenario : {"robust_ideal", "robust"}) {
    Table t({"controller", "Φ", "inside the layer", "RMS error", "max error", "chattering", "J(e)", "J(u)"});
    for (const auto& c : sliding) {
      const auto sweep = tune::phi_sweep(c.config, p, flight::make_scenario(scenario), phis, threads);
      plot::Series rms{c.label + ", " + scenario, {}, {}, std::string(scenario) == "robust"};
      plot::Series chat = rms, inside = rms;
      for (const auto& pt : sweep) {
        const Metrics& m = pt.run.metrics;
        t.row({c.label, pt.phi > 0 ? num(pt.phi) : "0 (sign(S))", pt.phi > 0 ? percent(pt.run.inside) : "–", rms_cell(m),
               num(m.max_position_error, 3), num(m.chattering, 3), num(m.je, 3), num(m.ju, 6)});
        if (pt.phi <= 0 || m.diverged) continue;
        rms.x.push_back(pt.phi);
        rms.y.push_back(m.rms_position_error);
        chat.x.push_back(pt.phi);
        chat.y.push_back(std::max(m.chattering, 1e-6));
        inside.x.push_back(pt.phi);
        inside.y.push_back(100.0 * pt.run.inside);
      }
      charts[0].series.push_back(rms);
      charts[1].series.push_back(chat);
      charts[2].series.push_back(inside);
    }
    md += std::string("### Scenario `") + scenario + "`\n\n" + t.str() + '\n';
  }
  report.plot("phi_sweep.png", charts, 3, 1800, 600);
  return md;
}

std::string equal_terms(const std::vector<tune::Candidate>& all, const flight::Params& p) {
  Table t({"controller", "scenario", "J(e)", "J(u)", "tuning J (α 0.99)", "RMS error", "max error", "chattering"});
  for (const auto& name : kScenarios) {
    for (const auto& c : all) {
      const auto controller = flight::make_controller(c.config, p);
      const Metrics m = flight::simulate(p, *controller, flight::make_scenario(name));
      t.row({c.label, name, num(m.je, 4), num(m.ju, 7), num(m.cost(0.99), 6), rms_cell(m), num(m.max_position_error, 3),
             num(m.chattering, 4)});
    }
  }
  return "## The controllers on equal terms\n\nNTSMC, SMC, PID: the best of the same PSO protocol (6 runs × 20 "
         "particles × 100 iterations, seeds 1–6, α = 0.99, the `offset` cost). (realism): the same protocol "
         "on `offset_realistic`. PID (hand): the issue-2 hand-tuned baseline.\n\n" +
         t.str();
}

std::string monte_carlo(Report& report, const std::vector<tune::Candidate>& all, const flight::Params& p,
                        const tune::MonteCarloConfig& mc) {
  const auto draws = tune::monte_carlo_draws(mc);
  const flight::Scenario base = flight::make_scenario("sweep");
  log::ProgressBar bar("Monte-Carlo", all.size() * draws.size());
  const auto t0 = std::chrono::steady_clock::now();
  const auto runs = tune::monte_carlo(all, p, base, draws, mc.threads, [&](std::size_t done, std::size_t) { bar.update(done); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish();

  Table t({"controller", "median RMS", "p95 RMS", "within 5 cm", "diverged", "median J(e)", "median J(u)",
           "median chattering"});
  std::vector<plot::Chart> cdf{{"Monte-Carlo: RMS error of every draw, sorted", "share of draws (%)", "RMS position error (m)", {}, true}};
  plot::Chart pareto{"Pareto: J(e) against J(u), one point per draw that flew", kJeLabel, kJuLabel, {}, false, true};
  std::ofstream csv(report.path("monte_carlo.csv"));
  csv << "controller,draw,wind_x,wind_y,gust_sigma,mass_scale,inertia_scale,motor_tau,position_sigma,attitude_sigma,latency,"
         "rms,je,ju,chattering,diverged\n"
      << std::setprecision(9);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const tune::MonteCarloSummary s = tune::summarise(runs[i]);
    t.row({all[i].label, s.median_rms < 1e9 ? num(100 * s.median_rms, 3) + " cm" : num(s.median_rms),
           s.p95_rms < 1e9 ? num(100 * s.p95_rms, 3) + " cm" : num(s.p95_rms), percent(s.within_5cm), percent(s.diverged),
           num(s.median_je, 3), num(s.median_ju, 6), num(s.median_chattering, 3)});
    std::vector<double> rms;
    plot::Series cloud{all[i].label, {}, {}, false, true};
    for (std::size_t d = 0; d < draws.size(); ++d) {
      const Metrics& m = runs[i][d];
      const auto& dr = draws[d];
      csv << all[i].label << ',' << d << ',' << dr.wind.mean.x() << ',' << dr.wind.mean.y() << ',' << dr.wind.gust_sigma << ','
          << dr.mismatch.mass_scale << ',' << dr.mismatch.inertia_scale << ',' << dr.realism.motor_time_constant << ','
          << dr.realism.sensors.position_sigma << ',' << dr.realism.sensors.attitude_sigma << ','
          << dr.realism.sensors.latency << ',' << m.rms_position_error << ',' << m.je << ',' << m.ju << ','
          << m.chattering << ',' << m.diverged << '\n';
      if (m.diverged) continue;
      rms.push_back(m.rms_position_error);
      cloud.x.push_back(m.je);
      cloud.y.push_back(m.ju);
    }
    std::sort(rms.begin(), rms.end());
    plot::Series curve{all[i].label + " (" + std::to_string(rms.size()) + " flew)", {}, {}};
    for (std::size_t k = 0; k < rms.size(); ++k) {
      curve.x.push_back(100.0 * static_cast<double>(k + 1) / static_cast<double>(draws.size()));
      curve.y.push_back(std::max(rms[k], 1e-6));
    }
    cdf[0].series.push_back(curve);
    pareto.series.push_back(cloud);
  }
  // The medians on a panel of their own, in the same series order so each controller
  // keeps its colour.
  plot::Chart medians{"Pareto: median J(e) against median J(u)", kJeLabel, kJuLabel, {}, false, true};
  for (std::size_t i = 0; i < all.size(); ++i) {
    const tune::MonteCarloSummary s = tune::summarise(runs[i]);
    plot::Series point{all[i].label, {}, {}, false, true};
    if (std::isfinite(s.median_je)) {
      point.x.push_back(s.median_je);
      point.y.push_back(s.median_ju);
    }
    medians.series.push_back(point);
  }
  report.plot("monte_carlo_rms.png", cdf, 1, 1200, 700);
  report.plot("pareto.png", {pareto, medians}, 2, 1800, 750);
  std::ostringstream md;
  md << "## Monte-Carlo robustness (" << draws.size() << " seeded draws per controller, seed " << mc.seed << ")\n\n"
     << "The inspection sweep under draws of mean wind (0–" << mc.max_wind << " m/s, any heading), gusts (σ 0–"
     << mc.max_gust << " m/s), mass and inertia mismatch (×" << mc.mass_lo << "–" << mc.mass_hi << ", ×" << mc.inertia_lo
     << "–" << mc.inertia_hi << ")";
  if (mc.realism)
    md << ", motor time constant (" << 1000 * mc.motor_lo << "–" << 1000 * mc.motor_hi << " ms), position noise (0.5–"
       << 100 * mc.position_sigma_hi << " cm at 10 Hz), attitude noise (0.05–" << mc.attitude_sigma_hi * 180 / M_PI
       << "° at 1 kHz), latency (0–" << 1000 * mc.latency_hi << " ms) and the airframe's drag";
  else
    md << "; ideal motors and sensors (`--ideal`)";
  md << ". A diverged run ranks above every run that flew; J(e), J(u) and chattering are medians over the runs "
        "that flew. Every run: monte_carlo.csv.\n\n"
     << t.str() << "\nWall time " << std::setprecision(3) << wall << " s for " << all.size() * draws.size()
     << " runs on " << (mc.threads > 0 ? mc.threads : static_cast<int>(std::thread::hardware_concurrency()))
     << " threads.\n";
  return md.str();
}

/// DERIVATION.md's measured tables, regenerated: the attitude-reference derivative sources
/// and the chattering the boundary layer and the rate band remove.
std::string derivation_tables(const ControllerConfig& ntsmc, const flight::Params& p) {
  const flight::Scenario s = flight::make_scenario("sweep");
  const auto fly = [&](const ControllerConfig& c) {
    const auto controller = flight::make_controller(c, p);
    return flight::simulate(p, *controller, s);
  };
  const auto cell = [](const Metrics& m) {
    if (m.diverged) return std::string("diverges");
    const double cm = 100 * m.rms_position_error;
    return (cm < 1 ? num(10 * cm, 2) + " mm" : num(cm, 2) + " cm") + ", chattering " + num(m.chattering, 3);
  };
  Table t({"law", "inner loop", "filter", "finite differences", "zero"});
  for (int bl = 0; bl < 2; ++bl) {
    for (int soft = 0; soft < 2; ++soft) {
      std::vector<std::string> row{bl ? "sat(S/Φ) + rate band" : "sign(S), as printed", soft ? "soft (÷10)" : "stiff (shipped)"};
      for (const auto mode : {flight::ReferenceDerivatives::filter, flight::ReferenceDerivatives::finite_difference,
                              flight::ReferenceDerivatives::zero}) {
        ControllerConfig c = ntsmc;
        c.sliding.boundary_layer = bl ? ntsmc.sliding.boundary_layer : 0.0;
        if (soft) {
          c.sliding.k[3] = c.sliding.k[4] = 6.0;
          c.sliding.lambda[3] = c.sliding.lambda[4] = 0.8;
        }
        c.attitude_reference.mode = mode;
        row.push_back(cell(fly(c)));
      }
      t.row(row);
    }
  }
  Table ch({"γ", "sign(S)", "sat(S/Φ) + rate band", "ratio"});
  for (const auto& [p_, q_] : {std::pair{7, 5}, std::pair{5, 3}}) {
    ControllerConfig c = ntsmc;
    c.sliding.p = p_;
    c.sliding.q = q_;
    c.sliding.boundary_layer = 0.0;
    const Metrics sign = fly(c);
    c.sliding.boundary_layer = ntsmc.sliding.boundary_layer;
    const Metrics sat = fly(c);
    ch.row({std::to_string(p_) + "/" + std::to_string(q_), num(sign.chattering, 3), num(sat.chattering, 3),
            num(sign.chattering / sat.chattering, 3)});
  }
  return "## DERIVATION.md tables (generated)\n\nRMS position error and chattering on the sweep with the shipped NTSMC "
         "gains (Φ = " + num(ntsmc.sliding.boundary_layer) + "), by source of the attitude references' derivatives:\n\n" +
         t.str() + "\nChattering index of the sweep (total variation of u1..u4 per second), shipped gains with γ as "
         "given:\n\n" + ch.str();
}

}  // namespace

ControllerConfig gains_for(ControllerType type, const std::string& file) {
  return flight::load_controller_config(file.empty() ? install::share_file("gains_" + std::string(flight::to_string(type)) + ".json")
                                                     : fs::path(file));
}

int run_study(const flight::Params& nominal, const std::string& out_dir, const StudyOptions& o) {
  Report report(out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<tune::Candidate> sliding{{"NTSMC", gains_for(ControllerType::ntsmc, o.ntsmc)},
                                             {"SMC", gains_for(ControllerType::smc, o.smc)}};
  std::vector<tune::Candidate> all = sliding;
  all.push_back({"PID", gains_for(ControllerType::pid, o.pid)});
  const fs::path hand = install::share_file("gains_pid_hand.json");
  if (o.pid.empty() && fs::exists(hand)) all.push_back({"PID (hand)", flight::load_controller_config(hand)});
  // The same PSO with default_realism() in its cost (`tune --scenario offset_realistic`).
  for (const auto& [type, label] : {std::pair{ControllerType::ntsmc, "NTSMC"}, std::pair{ControllerType::smc, "SMC"},
                                    std::pair{ControllerType::pid, "PID"}}) {
    const fs::path file = install::share_dir() / ("gains_" + std::string(flight::to_string(type)) + "_realistic.json");
    if (fs::exists(file)) all.push_back({std::string(label) + " (realism)", flight::load_controller_config(file)});
  }
  for (const auto& e : o.extra) {
    const auto eq = e.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == e.size())
      throw std::invalid_argument("--candidate \"" + e + "\": expected label=gains.json");
    all.push_back({e.substr(0, eq), flight::load_controller_config(e.substr(eq + 1))});
  }

  std::fprintf(stderr, "study: boundary layer, reaching, Φ sweep, equal terms...\n");
  report.write("boundary_layer.md", layer_tables(sliding, nominal));
  report.write("reaching.md", reaching_table(sliding, nominal));
  report.write("phi_sweep.md", phi_tables(report, sliding, nominal, o.monte_carlo.threads));
  report.write("equal_terms.md", equal_terms(all, nominal));
  report.write("monte_carlo.md", monte_carlo(report, all, nominal, o.monte_carlo));
  report.write("derivation_tables.md", derivation_tables(sliding[0].config, nominal));
  report.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("study written to %s (study.md indexes it) in %.1f s\n", out_dir.c_str(), wall);
  return 0;
}

}  // namespace sunfleet::tune_cli

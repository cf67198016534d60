// sunfleet-gui [--field F] [--domain D] [--spawn N] [--speed S] [--truth FILE] [--store DB] [--start]
// [--replay FILE] [--secure DIR [--identity NAME]]: the Qt6 ground station.
#include <cstdlib>
#include <iostream>
#include <string>

#include <QApplication>
#include <QTimer>

#include <sunfleet/cli/cli.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/gui/main_window.hpp>
#include <sunfleet/process/stop_signal.hpp>

namespace cli = sunfleet::cli;

int main(int argc, char** argv) {
  // The command line is read before the QApplication exists, so that --help and a mistake are
  // answered on a machine without a display too.
  sunfleet::gui::MainWindowOptions options;
  CLI::App app{"sunfleet-gui: the ground station of the sunfleet drones", "sunfleet-gui"};
  std::optional<int> domain;
  app.add_option("-f,--field", options.field, "field JSON file (default: the shipped field)")
      ->check(CLI::ExistingFile);
  app.add_option("-d,--domain", domain, "DDS domain id (default: $SUNFLEET_DOMAIN, else the last one)")
      ->check(cli::between(0, sunfleet::dds_io::max_domain));
  app.add_option("--spawn", options.spawn, "start N simulated drones (sunfleet-vehicle) at once")
      ->check(cli::between(0, 50));
  app.add_option("--store", options.store, "the station database (SQLite) to show findings from");
  app.add_option("--speed", options.spawn_speed, "sim time per wall time of the spawned drones")
      ->check(cli::positive())
      ->check(cli::between(0, 50));
  app.add_option("--truth", options.truth,
                 "ground truth the spawned drones' cameras render (default: the shipped one with the shipped field)")
      ->check(CLI::ExistingFile);
  app.add_flag("--start", options.start, "preview and dispatch the mission once the drones are online");
  app.add_option("--replay", options.replay,
                 "open a mission recording (FILE.sfrec) and replay it from the file, with a timeline (play, speed, "
                 "seek)")
      ->check(CLI::ExistingFile);
  app.add_option("--secure", options.secure, "DDS-Security with this fleet PKI (scripts/fleet-pki), for the spawned drones too")
      ->check(CLI::ExistingDirectory);
  app.add_option("--identity", options.identity, "the station's identity in the --secure PKI (default: station)");
  app.footer(cli::exit_codes_help());
  if (const auto done = cli::parse(app, argc, argv)) return *done;
  if (domain) {
    options.domain = *domain;
  } else if (std::getenv("SUNFLEET_DOMAIN") != nullptr) {
    try {
      options.domain = sunfleet::dds_io::domain_from_env_or(0);
    } catch (const std::exception& e) {
      std::cerr << "sunfleet-gui: " << e.what() << "\n";
      return cli::exit_code::usage;
    }
  }

  QApplication qt(argc, argv);
  QApplication::setOrganizationName("sunfleet");
  QApplication::setApplicationName("sunfleet-gui");
  sunfleet::gui::apply_theme(qt);

  sunfleet::gui::MainWindow window(options);
  window.show();
  // SIGINT / SIGTERM close the window like the operator would: its settings are saved, the
  // mission's dispatches end, the spawned drones get SIGTERM and leave cleanly and every DDS
  // participant is deleted (leaving no shared-memory segment behind), and it exits 0.
  sunfleet::process::catch_stop_signals();
  QTimer stop_poll;
  QObject::connect(&stop_poll, &QTimer::timeout, &window, [&] {
    if (!sunfleet::process::stop_requested()) return;
    stop_poll.stop();
    window.close();
    QApplication::quit();
  });
  stop_poll.start(100);
  return qt.exec();
}

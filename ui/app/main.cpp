// sunfleet-gui [--field F] [--domain D] [--spawn N] [--speed S] [--truth FILE] [--store DB] [--start]
// [--replay FILE] [--secure DIR [--identity NAME]]: the Qt6 ground station.
#include <cstdlib>
#include <iostream>
#include <string>

#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>

#include <sunfleet/dds/participant.hpp>
#include <sunfleet/gui/main_window.hpp>
#include <sunfleet/process/stop_signal.hpp>

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName("sunfleet");
  QApplication::setApplicationName("sunfleet-gui");
  sunfleet::gui::apply_theme(app);

  QCommandLineParser parser;
  parser.setApplicationDescription("sunfleet-gui: the ground station of the sunfleet drones");
  parser.addHelpOption();
  const QCommandLineOption field({"f", "field"}, "field JSON file (default: the last one, else the shipped field)", "F");
  const QCommandLineOption domain({"d", "domain"}, "DDS domain id (default: $SUNFLEET_DOMAIN, else the last one)", "D");
  const QCommandLineOption spawn("spawn", "start N simulated drones (sunfleet-vehicle) at once", "N");
  const QCommandLineOption store("store", "the station database (SQLite) to show findings from", "DB");
  const QCommandLineOption speed("speed", "sim time per wall time of the spawned drones", "S");
  const QCommandLineOption truth("truth",
                                 "ground truth the spawned drones' cameras render (default: the shipped one with the "
                                 "shipped field)",
                                 "FILE");
  const QCommandLineOption start("start", "preview and dispatch the mission once the drones are online");
  const QCommandLineOption replay("replay",
                                  "open a mission recording (FILE.sfrec) and replay it from the file, with a timeline "
                                  "(play, speed, seek)",
                                  "FILE");
  const QCommandLineOption secure("secure", "DDS-Security with this fleet PKI (scripts/fleet-pki), for the spawned "
                                  "drones too", "DIR");
  const QCommandLineOption identity("identity", "the station's identity in the --secure PKI (default: station)", "NAME");
  parser.addOptions({field, domain, spawn, store, speed, truth, start, replay, secure, identity});
  parser.process(app);

  sunfleet::gui::MainWindowOptions options;
  const auto integer = [&](const QCommandLineOption& o, int lo, int hi) {
    bool ok = false;
    const int v = parser.value(o).toInt(&ok);
    if (!ok || v < lo || v > hi) {
      std::cerr << "sunfleet-gui: --" << o.names().back().toStdString() << " must be an integer in [" << lo << ", "
                << hi << "], got '" << parser.value(o).toStdString() << "'\n";
      std::exit(2);
    }
    return v;
  };
  if (parser.isSet(domain)) {
    options.domain = integer(domain, 0, sunfleet::dds_io::max_domain);
  } else if (std::getenv("SUNFLEET_DOMAIN") != nullptr) {
    try {
      options.domain = sunfleet::dds_io::domain_from_env_or(0);
    } catch (const std::exception& e) {
      std::cerr << "sunfleet-gui: " << e.what() << "\n";
      return 2;
    }
  }
  if (parser.isSet(field)) options.field = parser.value(field).toStdString();
  if (parser.isSet(store)) options.store = parser.value(store).toStdString();
  if (parser.isSet(spawn)) options.spawn = integer(spawn, 0, 50);
  options.start = parser.isSet(start);
  if (parser.isSet(truth)) {
    options.truth = parser.value(truth).toStdString();
    if (!std::filesystem::exists(options.truth)) {
      std::cerr << "sunfleet-gui: --truth " << options.truth << ": no such file\n";
      return 2;
    }
  }
  if (parser.isSet(replay)) {
    options.replay = parser.value(replay).toStdString();
    if (!std::filesystem::exists(options.replay)) {
      std::cerr << "sunfleet-gui: --replay " << options.replay << ": no such file\n";
      return 2;
    }
  }
  if (parser.isSet(secure)) {
    options.secure = parser.value(secure).toStdString();
    if (!std::filesystem::is_directory(options.secure)) {
      std::cerr << "sunfleet-gui: --secure " << options.secure << ": no such directory\n";
      return 2;
    }
  }
  if (parser.isSet(identity)) options.identity = parser.value(identity).toStdString();
  if (parser.isSet(field) && !std::filesystem::exists(options.field)) {
    std::cerr << "sunfleet-gui: --field " << options.field << ": no such file\n";
    return 2;
  }

  if (parser.isSet(speed)) {
    bool ok = false;
    options.spawn_speed = parser.value(speed).toDouble(&ok);
    if (!ok || !(options.spawn_speed > 0.0 && options.spawn_speed <= 50.0)) {
      std::cerr << "sunfleet-gui: --speed must be a number in (0, 50], got '" << parser.value(speed).toStdString()
                << "'\n";
      return 2;
    }
  }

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
  return app.exec();
}

#include "sunfleet/gui/anomaly_panel.hpp"

#include <fstream>
#include <map>
#include <optional>
#include <vector>

#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QIcon>
#include <QImage>
#include <QItemSelectionModel>
#include <QLabel>
#include <QPixmap>
#include <QPushButton>
#include <QSpinBox>
#include <QTableView>
#include <QVBoxLayout>

#include <sunfleet/report_store/export.hpp>

#include "sunfleet/gui/style.hpp"

namespace sunfleet::gui {
namespace {

void write_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

AnomalyPanel::AnomalyPanel(ReportSource& source, QWidget* parent)
    : QWidget(parent),
      source_(source),
      model_(new ReportTableModel(source, this)),
      filter_(new ReportFilter(this)),
      view_(new QTableView(this)),
      class_box_(new QComboBox(this)),
      row_box_(new QSpinBox(this)),
      mission_box_(new QComboBox(this)),
      thumbnail_(new QLabel(this)),
      thermal_(new QLabel(this)),
      details_(new QLabel(this)),
      counts_(new QLabel(this)) {
  filter_->setSourceModel(model_);
  view_->setModel(filter_);
  view_->setSortingEnabled(true);
  view_->sortByColumn(ReportTableModel::confidence, Qt::DescendingOrder);
  view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  view_->setSelectionMode(QAbstractItemView::SingleSelection);
  view_->verticalHeader()->hide();
  view_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  view_->setAlternatingRowColors(true);

  class_box_->addItem("All classes");
  for (const auto c : report_store::kAnomalyClasses) {
    QPixmap swatch(12, 12);
    swatch.fill(style::anomaly(c));
    class_box_->addItem(QIcon(swatch), style::anomaly_name(c), static_cast<int>(c));
  }
  row_box_->setRange(0, 100000);
  row_box_->setSpecialValueText("All rows");
  row_box_->setPrefix("Row ");
  // As wide as the layout gives, not as the longest mission name: the dock keeps its width.
  mission_box_->setMinimumContentsLength(12);
  mission_box_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);

  connect(class_box_, &QComboBox::currentIndexChanged, this, [this](int i) {
    filter_->set_class(i <= 0 ? std::nullopt
                              : std::optional(static_cast<report_store::AnomalyClass>(class_box_->itemData(i).toInt())));
  });
  connect(row_box_, &QSpinBox::valueChanged, this,
          [this](int row) { filter_->set_row(row == 0 ? std::nullopt : std::optional(row)); });
  connect(mission_box_, &QComboBox::activated, this,
          [this](int i) { source_.set_mission(mission_box_->itemData(i).toString().toStdString()); });
  connect(view_->selectionModel(), &QItemSelectionModel::currentRowChanged, this, [this](const QModelIndex& current) {
    const QString id = filter_->data(filter_->index(current.row(), 0), ReportTableModel::kIdRole).toString();
    if (id.isEmpty() || id.toStdString() == shown_) return;
    show_report(id.toStdString());
    emit reportSelected(id);
  });
  connect(&source_, &ReportSource::changed, this, [this] {
    mission_box_->clear();
    for (const auto& m : source_.missions()) {
      mission_box_->addItem(QString::fromStdString(m.name.empty() ? m.id : m.name + " (" + m.id + ")"),
                            QString::fromStdString(m.id));
      if (m.id == source_.mission_id()) mission_box_->setCurrentIndex(mission_box_->count() - 1);
    }
    const auto counts = [this] {
      std::map<report_store::AnomalyClass, int> n;
      for (const auto& r : source_.reports()) ++n[r.anomaly_class];
      return n;
    }();
    QStringList parts;
    for (const auto& [c, n] : counts) parts << QString("%1 %2").arg(n).arg(style::anomaly_name(c));
    counts_->setText(QString("%1 findings").arg(source_.reports().size()) +
                     (parts.isEmpty() ? QString() : ": " + parts.join(", ")));
    if (!shown_.empty()) show_report(shown_);
  });

  auto* filters = new QHBoxLayout;
  filters->addWidget(new QLabel("Mission"));
  filters->addWidget(mission_box_, 1);
  filters->addWidget(class_box_);
  filters->addWidget(row_box_);

  auto* exports = new QHBoxLayout;
  const auto add_export = [&](const QString& text, ExportKind kind) {
    auto* b = new QPushButton(text, this);
    connect(b, &QPushButton::clicked, this, [this, kind] { choose_export(kind); });
    exports->addWidget(b);
  };
  exports->addWidget(counts_, 1);
  add_export("CSV…", ExportKind::csv);
  add_export("GeoJSON…", ExportKind::geojson);
  add_export("Summary page…", ExportKind::summary);

  for (QLabel* crop : {thumbnail_, thermal_}) {
    crop->setFixedSize(128, 128);
    crop->setAlignment(Qt::AlignCenter);
    crop->setStyleSheet("background: #111; border: 1px solid #444; color: #aaa");
  }
  details_->setTextFormat(Qt::RichText);
  details_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  // Wrapped: the findings' texts grow with the mission and must not widen the dock.
  details_->setWordWrap(true);
  counts_->setWordWrap(true);
  details_->setText("<i>Click a marker on the map or a row to see a finding.</i>");
  auto* detail_row = new QHBoxLayout;
  detail_row->addWidget(thumbnail_);
  detail_row->addWidget(thermal_);
  detail_row->addWidget(details_, 1);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(filters);
  layout->addWidget(view_, 1);
  layout->addLayout(detail_row);
  layout->addLayout(exports);
}

void AnomalyPanel::set_field(const field::Field& field) { field_ = field; }

void AnomalyPanel::set_unreachable(const std::string& mission_id, std::vector<report_store::UnreachablePanel> panels) {
  unreachable_[mission_id] = std::move(panels);
}

QString AnomalyPanel::unreachable_unknown() const {
  if (!field_ || field_->no_fly_zones.empty() || source_.mission_id().empty() ||
      unreachable_.contains(source_.mission_id())) {
    return {};
  }
  return QString("no panel is marked unreachable: the plan of mission %1 is not known here (the station database "
                 "does not keep it); the mission's own summary.html, in its folder, marks them")
      .arg(QString::fromStdString(source_.mission_id()));
}

void AnomalyPanel::show_report(const std::string& report_id) {
  const report_store::Report* r = source_.find(report_id);
  shown_ = r != nullptr ? report_id : std::string();
  if (r == nullptr) {
    thumbnail_->clear();
    thermal_->clear();
    thermal_->setToolTip({});
    details_->setText("<i>Click a marker on the map or a row to see a finding.</i>");
    return;
  }
  // Either crop shows what it can and says why when it cannot: a hot spot is seen in the
  // thermal one, a crack or sand in the visible one.
  const auto show = [](QLabel* label, const std::vector<std::uint8_t>& bytes, const char* format, const QString& missing) {
    const QImage image = QImage::fromData(bytes.data(), static_cast<int>(bytes.size()), format);
    if (image.isNull()) {
      label->setPixmap({});
      label->setText(missing);
      return;
    }
    label->setPixmap(QPixmap::fromImage(image).scaled(label->size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
  };
  const std::optional<report_store::FalseColour> thermal =
      r->thumbnail && r->thumbnail->thermal ? report_store::false_colour(*r->thumbnail->thermal) : std::nullopt;
  show(thumbnail_, r->thumbnail ? r->thumbnail->jpeg : std::vector<std::uint8_t>{}, "JPEG",
       r->thumbnail ? "unreadable\nthumbnail" : "no thumbnail");
  show(thermal_, thermal ? thermal->png : std::vector<std::uint8_t>{}, "PNG",
       r->thumbnail && r->thumbnail->thermal ? "unreadable\nthermal crop" : "no thermal\ncrop");
  thermal_->setToolTip(thermal ? QString("thermal, false colour: %1 °C (dark) to %2 °C (bright)")
                                     .arg(thermal->low_c, 0, 'f', 1)
                                     .arg(thermal->high_c, 0, 'f', 1)
                               : QString());
  const std::string_view severity_name = report_store::to_string(report_store::severity(*r));
  QString severity = QString::fromUtf8(severity_name.data(), static_cast<qsizetype>(severity_name.size()));
  // As the summary page has it: a hot spot without a ΔT (one of a recording made before reports
  // carried it) was not measured, which is not 0 °C.
  if (r->delta_t_c) {
    severity += QString(", ΔT %1 °C above the panel").arg(*r->delta_t_c, 0, 'f', 1);
  } else if (r->anomaly_class == report_store::AnomalyClass::hot_spot) {
    severity += ", ΔT not measured";
  }
  details_->setText(QString("<b style='color:%1'>%2</b> on panel <b>%3</b>, %14<br>confidence %4, %5 sighting(s)<br>"
                            "at (%6, %7, %8) m, on the panel (%9, %10) m<br>first seen %11 s by %12<br>"
                            "<span style='color:#888'>%13</span>")
                        .arg(style::anomaly(r->anomaly_class).name(), style::anomaly_name(r->anomaly_class),
                             QString::fromStdString(field::to_string(r->panel)))
                        .arg(r->confidence, 0, 'f', 2)
                        .arg(r->observations)
                        .arg(r->position.x(), 0, 'f', 2)
                        .arg(r->position.y(), 0, 'f', 2)
                        .arg(r->position.z(), 0, 'f', 2)
                        .arg(r->panel_uv.x(), 0, 'f', 2)
                        .arg(r->panel_uv.y(), 0, 'f', 2)
                        .arg(r->first_seen_s, 0, 'f', 1)
                        .arg(QString::fromStdString(r->first_vehicle), QString::fromStdString(r->id), severity));
  for (int i = 0; i < filter_->rowCount(); ++i) {
    if (filter_->data(filter_->index(i, 0), ReportTableModel::kIdRole).toString().toStdString() == report_id) {
      view_->selectionModel()->setCurrentIndex(filter_->index(i, 0),
                                               QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
      view_->scrollTo(filter_->index(i, 0));
      break;
    }
  }
}

QString AnomalyPanel::details_text() const { return details_->text(); }
bool AnomalyPanel::thumbnail_shown() const { return !thumbnail_->pixmap().isNull(); }
bool AnomalyPanel::thermal_shown() const { return !thermal_->pixmap().isNull(); }

QString AnomalyPanel::export_to(ExportKind kind, const std::filesystem::path& file) const {
  try {
    const std::vector<report_store::Report> reports = filter_->visible();
    switch (kind) {
      case ExportKind::csv:
        write_file(file, report_store::to_csv(reports, field_ ? field_->wgs84_origin : std::nullopt));
        break;
      case ExportKind::geojson:
        if (!field_) return "GeoJSON needs the field: open the field file first";
        write_file(file, report_store::to_geojson(reports, *field_).dump(2));
        break;
      case ExportKind::summary:
        if (!field_) return "the summary page needs the field: open the field file first";
        {
          report_store::MissionSummary summary = source_.summary();
          if (const auto it = unreachable_.find(summary.mission.id); it != unreachable_.end()) {
            summary.unreachable = it->second;
          }
          write_file(file, report_store::to_html(summary, *field_));
        }
        break;
    }
  } catch (const std::exception& e) {
    return QString::fromUtf8(e.what());
  }
  return {};
}

void AnomalyPanel::choose_export(ExportKind kind) {
  const char* filter = kind == ExportKind::csv ? "CSV (*.csv)" : kind == ExportKind::geojson ? "GeoJSON (*.geojson)" : "HTML (*.html)";
  const QString suffix = kind == ExportKind::csv ? ".csv" : kind == ExportKind::geojson ? ".geojson" : ".html";
  const QString file = QFileDialog::getSaveFileName(this, "Export findings", QString::fromStdString(source_.mission_id()) + suffix, filter);
  if (file.isEmpty()) return;
  const QString problem = export_to(kind, file.toStdString());
  const QString unknown = kind == ExportKind::summary ? unreachable_unknown() : QString();
  emit message(!problem.isEmpty() ? "export failed: " + problem
               : unknown.isEmpty() ? "exported to " + file
                                   : "exported to " + file + "; " + unknown);
}

}  // namespace sunfleet::gui

#include "ui/session_list_model.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QLocale>

#include <cmath>

#include "core/control/controller_config_json.h"
#include "ui/controller_defaults.h"

namespace hybridarm::ui {
namespace {

QString tr(const char* s) { return QCoreApplication::translate("SessionListModel", s); }

// The session's own time (core::sessionDurationS), not the wall clock's (#17).
QString duration(const core::SessionSummary& s) {
  const auto total = static_cast<qint64>(std::llround(core::sessionDurationS(s)));
  return QStringLiteral("%1:%2").arg(total / 60).arg(total % 60, 2, 10, QLatin1Char('0'));
}

}  // namespace

QString endText(const core::SessionSummary& s) {
  if (!s.end_reason) return tr("still recording");
  QString text;
  switch (*s.end_reason) {
    case core::EndReason::kCompleted:
      text = tr("completed");
      break;
    case core::EndReason::kStopped:
      text = tr("stopped");
      break;
    case core::EndReason::kFault:
      text = tr("fault");
      break;
    case core::EndReason::kCrashed:
      text = tr("interrupted (crash)");
      break;
  }
  if (!s.incomplete_reason.empty()) text += tr(", incomplete");
  return text;
}

QString modeText(const std::string& record_name) {
  for (const auto m : {core::ControlMode::kPatientInCharge, core::ControlMode::kRobotInCharge,
                       core::ControlMode::kAssistResist}) {
    if (core::modeRecordName(m) == record_name) return modeTitle(m);
  }
  return QString::fromStdString(record_name);
}

SessionListModel::SessionListModel(QObject* parent) : QAbstractTableModel(parent) {}

void SessionListModel::setSessions(std::vector<core::SessionSummary> sessions) {
  beginResetModel();
  sessions_ = std::move(sessions);
  endResetModel();
}

int SessionListModel::rowOf(std::int64_t session_id) const {
  for (std::size_t i = 0; i < sessions_.size(); ++i) {
    if (sessions_[i].id == session_id) return static_cast<int>(i);
  }
  return -1;
}

int SessionListModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(sessions_.size());
}

int SessionListModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant SessionListModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const core::SessionSummary& s = sessions_[static_cast<std::size_t>(index.row())];
  if (role == Qt::UserRole) return QVariant::fromValue<qint64>(s.id);
  if (role == Qt::ToolTipRole) {
    return tr("Session %1 · %2 · %3 · software %4")
        .arg(s.id)
        .arg(QString::fromStdString(s.device_name), QString::fromStdString(s.profile_name),
             QString::fromStdString(s.software_version));
  }
  if (role == Qt::TextAlignmentRole &&
      (index.column() == kSamples || index.column() == kDuration)) {
    return QVariant(Qt::AlignRight | Qt::AlignVCenter);
  }
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case kStarted:
      return QDateTime::fromMSecsSinceEpoch(s.started_unix_ns / 1'000'000)
          .toString(QStringLiteral("yyyy-MM-dd HH:mm"));
    case kPatient:
      return QString::fromStdString(s.patient_code);
    case kTherapist:
      return QString::fromStdString(s.therapist);
    case kMode:
      return modeText(s.mode);
    case kDuration:
      return duration(s);
    case kEnd:
      return endText(s);
    case kSamples:
      return QLocale().toString(static_cast<qlonglong>(s.samples_written));
    default:
      return {};
  }
}

QVariant SessionListModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case kStarted:
      return tr("Started");
    case kPatient:
      return tr("Patient");
    case kTherapist:
      return tr("Therapist");
    case kMode:
      return tr("Mode");
    case kDuration:
      return tr("Duration");
    case kEnd:
      return tr("Ended");
    case kSamples:
      return tr("Samples");
    default:
      return {};
  }
}

}  // namespace hybridarm::ui

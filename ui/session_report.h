#pragma once
/// A session's report for the patient file as PDF (#17): core::collectSessionReport's contents
/// laid out with QTextDocument and written with QPdfWriter (A4), the angle and the torques drawn
/// by the review's own drawing (SessionPlot) into the document. What `hybridarm-cli sessions
/// report` and the review's Report… write. Needs a QApplication (the offscreen platform is
/// enough); GUI thread or the CLI's main thread. The file is created 0600 (patient data).

#include <QString>

#include <cstdint>

#include "core/store/session_report.h"

namespace hybridarm::core {
class SessionReview;
}  // namespace hybridarm::core

namespace hybridarm::ui {

/// The report as HTML for QTextDocument; the plot is the image resource "plot://session".
/// `plot_width` the width of the text column the plot image fills, in the document's units.
[[nodiscard]] QString sessionReportHtml(const core::SessionReportData& data,
                                        double plot_width = 640.0);

/// Writes the report of `data` (collectSessionReport's) to `path`, its plot drawn from `review`
/// (the GUI's connection: SessionPlot loads one bucket per pixel column, quick for any length).
/// False and *error when it cannot; *warning as below.
bool writeSessionReportPdf(core::SessionReview& review, const core::SessionReportData& data,
                           const QString& path, QString* error, QString* warning = nullptr);

/// Writes the report of session `session_id` to `path`. False and *error (the store's or the
/// file's sentence) when it cannot; *warning names a file others may read (core/store/
/// file_permissions.h), "" otherwise.
bool writeSessionReportPdf(core::SessionReview& review, std::int64_t session_id,
                           const core::SessionReportOptions& options, const QString& path,
                           QString* error, QString* warning = nullptr);

}  // namespace hybridarm::ui

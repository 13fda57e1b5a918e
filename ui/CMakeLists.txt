# hybridarm_figures: the plots both executables draw (QCustomPlot on Qt 6 Widgets): the paper's
# figures, the plot style, a stored session's plot (the review's drawing, #17) and its report. The
# CLI links this, not the GUI's panels, and creates its QApplication only for the commands that
# render.
set(CMAKE_AUTOMOC ON)
add_library(hybridarm_figures STATIC figure_plot.cpp plot_style.cpp session_plot.cpp
            stored_session_plot.cpp session_report.cpp)
target_include_directories(hybridarm_figures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_figures
  PUBLIC hybridarm_core hybridarm_store Qt6::Widgets Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6
  PRIVATE hybridarm_warnings)
if(NOT HYBRIDARM_BUILD_UI)
  return()
endif()

# hybridarm_ui: Qt 6 Widgets and QCustomPlot. Talks to core through its public headers only: the
# session service (core/session) and its facade, the session store (core/store) and the models.
# Never device/.
add_library(hybridarm_ui STATIC
  paper_figures_panel.cpp
  controller_defaults.cpp
  live_trace_buffer.cpp
  facade_adapter.cpp
  session_database.cpp
  session_controller.cpp
  emergency_stop_filter.cpp
  field_row.cpp
  mode_panel.cpp
  parameters_panel.cpp
  live_plot_panel.cpp
  therapy_controls.cpp
  therapy_page.cpp
  patient_dialog.cpp
  session_bar.cpp
  session_status_bar.cpp
  session_list_model.cpp
  review_summary.cpp
  review_plot.cpp
  report_dialog.cpp
  review_panel.cpp
  progress_plots.cpp
  progress_panel.cpp
  simulated_arm_dialog.cpp
  session_limits_dialog.cpp
  calibration_dialog.cpp
  main_window.cpp
)
add_library(hybridarm::ui ALIAS hybridarm_ui)
target_include_directories(hybridarm_ui PUBLIC ${PROJECT_SOURCE_DIR})
# Qt's `emit` keyword is an empty macro; core is Qt-free and may use the word as a name
# (SafetySupervisor::emit). Code that includes both uses Q_EMIT.
target_compile_definitions(hybridarm_ui PUBLIC QT_NO_EMIT)
target_link_libraries(hybridarm_ui
  PUBLIC hybridarm_figures hybridarm_core hybridarm_control hybridarm_store hybridarm_session
  PRIVATE hybridarm_warnings)

# hybridarm_ui: Qt 6 Widgets and QCustomPlot. Talks to core only through its public headers.
set(CMAKE_AUTOMOC ON)

add_library(hybridarm_ui STATIC
  figure_plot.cpp
  paper_figures_panel.cpp
  main_window.cpp
)
add_library(hybridarm::ui ALIAS hybridarm_ui)
target_include_directories(hybridarm_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hybridarm_ui
  PUBLIC hybridarm_core Qt6::Widgets Qt6::PrintSupport QCustomPlotQt6::QCustomPlotQt6
  PRIVATE hybridarm_warnings)

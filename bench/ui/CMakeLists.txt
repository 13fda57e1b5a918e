# The UI's benchmarks (issue #6): a live-plot frame with every trace on, launch to a ready window,
# and the GUI thread's CPU with 1 kHz telemetry flowing. They need a QApplication: the offscreen
# platform by default (QT_QPA_PLATFORM=offscreen), or xvfb-run for real X11 blits.
hybridarm_add_bench(ui_bench ui_bench.cpp)
target_link_libraries(ui_bench PRIVATE hybridarm_gui hybridarm_store_testing)

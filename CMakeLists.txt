cmake_minimum_required(VERSION 3.25)
project(HybridArm VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Therapist application for a hybrid pneumatic/electric arm exoskeleton")

# The application's ID, a reverse domain name: the .desktop file's name, the AppStream component's
# ID and the desktop file name the GUI reports (Wayland's app_id). "org.hybridarm" stands in until
# the project names a domain of its own (docs/packaging.md).
set(HYBRIDARM_APP_ID "org.hybridarm.hybridarm")
# The icon's sizes in the hicolor theme, rendered from resources/icons/hybridarm.svg (app/).
set(HYBRIDARM_ICON_SIZES 16 22 24 32 48 64 128 256 512)
set(HYBRIDARM_ICON_DIR ${PROJECT_BINARY_DIR}/icons)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HYBRIDARM_WERROR "Treat warnings in our own code as errors" OFF)
option(HYBRIDARM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HYBRIDARM_TSAN "Build with ThreadSanitizer (the threaded tests: label threads)" OFF)
option(HYBRIDARM_BUILD_UI "Build the GUI (ui/, the hybridarm executable and its tests)" ON)
option(HYBRIDARM_BUILD_CLI "Build hybridarm-cli (Qt Core; Qt Widgets only to render figures)" ON)
option(HYBRIDARM_BUILD_TESTS "Build the tests" ON)
option(HYBRIDARM_BUILD_BENCH "Build the benchmarks" ON)
option(HYBRIDARM_PACKAGE "The data files' install rules and the Debian package (installer/)" ON)
option(HYBRIDARM_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)

include(cmake/HybridArmWarnings.cmake)
if(HYBRIDARM_FUZZ)
  include(cmake/HybridArmFuzz.cmake)
endif()

# Third-party headers come in as SYSTEM so their warnings never fail our build.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

add_subdirectory(core)
add_subdirectory(device)

if(HYBRIDARM_BUILD_UI OR HYBRIDARM_BUILD_CLI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets PrintSupport)
  find_package(QCustomPlotQt6 REQUIRED)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
if(HYBRIDARM_PACKAGE AND HYBRIDARM_BUILD_UI AND HYBRIDARM_BUILD_CLI)
  include(installer/packaging.cmake)
endif()

if(HYBRIDARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(HYBRIDARM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(HYBRIDARM_FUZZ)
  add_subdirectory(fuzz)
endif()

# Every third-party library Sortie uses, found in one place. Each comes from a Debian
# package listed in deploy/packages.txt; a later component adds its line here and there.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)          # libeigen3-dev
find_package(PkgConfig REQUIRED)                     # pkg-config
# GeographicLib's CMake module lives outside CMake's default module path on Debian;
# its pkg-config file is on the default search path, so use that.
pkg_check_modules(GeographicLib REQUIRED IMPORTED_TARGET geographiclib>=2.0)  # libgeographiclib-dev
find_package(fmt REQUIRED)                           # libfmt-dev
find_package(spdlog REQUIRED)                        # libspdlog-dev
find_package(CLI11 REQUIRED)                         # libcli11-dev
find_package(GTest REQUIRED)                         # libgtest-dev, libgmock-dev
find_package(benchmark REQUIRED)                     # libbenchmark-dev
find_program(SORTIE_GNUPLOT gnuplot)                 # gnuplot-nox (figures; optional at build time)
find_package(Boost 1.74 REQUIRED)                    # libboost-dev (Asio is header-only)
find_package(Protobuf REQUIRED)                      # libprotobuf-dev, protobuf-compiler
find_package(SQLiteCpp REQUIRED)                     # libsqlitecpp-dev (brings SQLite3)
find_package(tomlplusplus REQUIRED)                  # libtomlplusplus-dev
find_package(tinyobjloader REQUIRED)                 # libtinyobjloader-dev (target tinyobjloader_double)
find_package(GDAL REQUIRED)                          # libgdal-dev (DEM loading, sortie_dem only; gdal-bin for the test DEM)
# libzip-dev (the .zip.acmi export); by pkg-config: its CMake file names tools of
# another package (zipcmp, zipmerge), which Debian ships apart.
pkg_check_modules(libzip REQUIRED IMPORTED_TARGET libzip)
find_package(Threads REQUIRED)
# sortie-station (client/station): window, input and audio, OpenGL, HUD, screenshots.
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)       # libsdl2-dev
pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)     # libepoxy-dev
pkg_check_modules(imgui REQUIRED IMPORTED_TARGET imgui)     # libimgui-dev (its SDL2 and OpenGL3 backends included)
pkg_check_modules(stb REQUIRED IMPORTED_TARGET stb)         # libstb-dev

find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)

skyshield_add_test(plot_test
  SOURCES
    axes_test.cc
    color_test.cc
    figure_test.cc
    heat_grid_test.cc
    png_reader.cc
    polyline_decimation_test.cc
    ticks_test.cc
    transform_test.cc
  DEPS skyshield::plot PkgConfig::LIBXML2)

skyshield_add_benchmark(plot_benchmark SOURCES plot_benchmark.cc DEPS skyshield::plot)

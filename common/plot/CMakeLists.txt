# Static figures (PNG, SVG) with cairo: colours, ticks, panels, figures. Knows nothing of the project's data.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

skyshield_add_library(plot
  SOURCES
    axes.cc
    color.cc
    colorbar.cc
    figure.cc
    figure_renderer.cc
    heat_grid.cc
    item_drawing.cc
    legend.cc
    panel_layout.cc
    panel_renderer.cc
    polyline_decimation.cc
    text.cc
    ticks.cc
    transform.cc
    viridis_table.cc
  DEPS PkgConfig::CAIRO)

#pragma once

#include <string>
#include <vector>

#include "plot/axes.h"
#include "plot/transform.h"

namespace skyshield::plot {

/// A figure of rows × cols equal panels (Axes) under an optional title, rendered with cairo to PNG or SVG.
///
/// Rendering is deterministic: the same calls give byte-identical PNG and SVG bytes, within a process and
/// across processes on the same cairo, pixman, FreeType and font build. (cairo names the SVG root group after
/// a process-wide surface counter, "surface7"; EncodeSvg renames it "surface1".) Layout is measured on a
/// private image surface with hinting off, so PNG and SVG place everything at the same coordinates; SVG text
/// is embedded as glyph outlines, so the file needs no fonts.
class Figure {
 public:
  static constexpr int kMaxSizePx = 20000;
  static constexpr int kMaxPanelsPerSide = 100;

  /// @param width_px, height_px size in pixels, 1..kMaxSizePx.
  /// @param rows, cols panel grid, 1..kMaxPanelsPerSide each.
  /// @throws std::invalid_argument if a size is < 1 or > kMaxSizePx.
  /// @throws std::invalid_argument if rows or cols is < 1 or > kMaxPanelsPerSide.
  Figure(int width_px, int height_px, int rows = 1, int cols = 1);

  /// The figure title, centred on top.
  void SetTitle(std::string title);

  /// The panel at (row, col), row 0 on top; the reference stays valid for the Figure's lifetime.
  /// @throws std::out_of_range if row ∉ [0, rows) or col ∉ [0, cols).
  Axes& At(int row, int col);
  const Axes& At(int row, int col) const;

  /// Renders to a PNG file (cairo image surface, ARGB32, white background).
  /// @throws std::runtime_error with the path and cairo's status string if rendering or writing fails
  ///         (e.g. an unwritable directory).
  void WritePng(const std::string& path) const;
  /// Renders to an SVG file (cairo_svg_surface, document unit px: width="Wpx" height="Hpx"); the file holds
  /// exactly EncodeSvg().
  /// @throws std::runtime_error with the path and cairo's status string if rendering or writing fails
  ///         (writing adds the system's error text, e.g. "No such file or directory").
  void WriteSvg(const std::string& path) const;
  /// The PNG file's bytes, without touching the file system (e.g. to embed in HTML).
  /// @throws std::runtime_error with cairo's status string if rendering fails.
  std::string EncodePng() const;
  /// The SVG document, without touching the file system.
  /// @throws std::runtime_error with cairo's status string if rendering fails.
  std::string EncodeSvg() const;

  /// The data → pixel map that rendering uses for panel (row, col): PNG pixel (⌊px⌋, ⌊py⌋) shows data (x, y).
  /// @throws std::out_of_range if row ∉ [0, rows) or col ∉ [0, cols).
  DataToPixel PanelTransform(int row, int col) const;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }

 private:
  std::size_t Index(int row, int col) const;

  int width_px_, height_px_, rows_, cols_;
  std::string title_;
  std::vector<Axes> axes_;
};

}  // namespace skyshield::plot

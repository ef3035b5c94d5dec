#pragma once

namespace skyshield::plot {

/// An sRGB colour with straight (non-premultiplied) alpha; every component in [0, 1].
struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};

/// The colour (r, g, b) / 255 with alpha a.
/// @param r, g, b components in 0..255.
/// @param a opacity in [0, 1].
/// @throws std::invalid_argument if a component is outside 0..255 or a is outside [0, 1] (or NaN).
Color Rgb(int r, int g, int b, double a = 1.0);

/// The viridis perceptually uniform sequential colormap (S. van der Walt and N. Smith, "A better default
/// colormap for Matplotlib", SciPy 2015), sampled from matplotlib's published 256-entry table
/// (viridis_table.cc). Sampled as matplotlib's ListedColormap does: entry min(⌊t·256⌋, 255), so
/// Viridis(t) equals matplotlib.cm.viridis(t) exactly; Viridis(0) = #440154, Viridis(1) = #fde725.
/// @param t position in [0, 1]; values outside are clamped (±∞ included).
/// @throws std::invalid_argument if t is NaN.
Color Viridis(double t);

/// The 10-colour qualitative "Tableau 10" palette (Tableau's category10, matplotlib's "tab10"), for
/// telling series apart: #1f77b4, #ff7f0e, #2ca02c, #d62728, #9467bd, #8c564b, #e377c2, #7f7f7f, #bcbd22,
/// #17becf. The index cycles: Palette(i) == Palette(i + 10), negative indices included.
Color Palette(int index);

/// The colour with its alpha replaced.
/// @throws std::invalid_argument if a is outside [0, 1] (or NaN).
Color WithAlpha(Color c, double a);

}  // namespace skyshield::plot

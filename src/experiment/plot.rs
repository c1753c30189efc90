//! Charts for the experiments (plotters, SVG): mean ± std bands, heat maps.

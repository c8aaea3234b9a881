//! Drawing a validated [`Figure`] with plotters, onto SVG or PNG backends.

use crate::decimate::keep_indices;
use crate::{Figure, LineStyle, Panel, PlotError, PALETTE};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// DejaVu Sans (Bitstream Vera licence, see `assets/README.md`).
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Registered under plotters' `sans-serif` family, so SVG text also names a
/// family every viewer has.
const FAMILY: &str = "sans-serif";

fn ensure_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT_BYTES).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

pub(crate) fn svg_string(fig: &Figure) -> Result<String, PlotError> {
    ensure_font()?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, fig.pixel_size()).into_drawing_area();
        draw(fig, &root, false)?;
        root.present().map_err(render_error)?;
    }
    Ok(out)
}

pub(crate) fn png_file(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    ensure_font()?;
    let root = BitMapBackend::new(path, fig.pixel_size()).into_drawing_area();
    draw(fig, &root, true)?;
    // Encoding and writing happen here; failures are the file's.
    root.present().map_err(|e| PlotError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

fn render_error<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Render {
        message: e.to_string(),
    }
}

/// Shared x range of all panels, padded when degenerate.
fn x_range(fig: &Figure) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in fig.panels.iter().flat_map(|p| &p.series) {
        for &x in &s.x {
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    if hi > lo {
        (lo, hi)
    } else {
        let pad = if lo != 0.0 { 0.05 * lo.abs() } else { 0.5 };
        (lo - pad, hi + pad)
    }
}

/// Y range of a panel with a 5 % margin below and, when the panel has a
/// legend, 20 % above so the legend box rarely hides the data
/// (multiplicative on a log axis).
fn y_range(panel: &Panel) -> (f64, f64) {
    let top = if panel.series.iter().any(|s| !s.name.is_empty()) {
        0.20
    } else {
        0.05
    };
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &panel.series {
        for &y in &s.y {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    if panel.log_y {
        // Whole decades, so there are always labelled ticks (a range inside
        // one decade would show one label or none); legend headroom on top.
        let span = if hi > lo { hi / lo } else { 1.0 };
        let lo = 10f64.powf((lo / span.powf(0.05)).log10().floor());
        let hi = 10f64.powf((hi * span.powf(top)).log10().ceil());
        if hi > lo {
            (lo, hi)
        } else {
            (lo / 10.0, hi * 10.0)
        }
    } else if hi > lo {
        let span = hi - lo;
        (lo - 0.05 * span, hi + top * span)
    } else {
        let pad = if lo != 0.0 { 0.1 * lo.abs() } else { 1.0 };
        (lo - pad, hi + pad)
    }
}

/// Tick label of a log axis: `1e-3` for powers of ten, else three
/// significant digits (`2.5e-4`, `0.05`, `300`).
fn log_tick(v: f64) -> String {
    if !(v.is_finite() && v > 0.0) {
        return format!("{v}");
    }
    let e = v.log10().round();
    if (v / 10f64.powf(e) - 1.0).abs() < 1e-6 {
        return if (-2.0..=3.0).contains(&e) {
            format!("{}", 10f64.powf(e))
        } else {
            format!("1e{e}")
        };
    }
    let s = format!("{v:.2e}");
    match s.split_once('e') {
        Some((m, x)) => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{x}")
        }
        None => s,
    }
}

/// Tick label of a linear axis spanning `span`: plain decimals without float
/// noise (`0.30000000000000004` → `0.3`, `-5.55e-17` → `0`), with as many
/// digits as the span needs; exponent form on axes spanning less than 1e-3
/// or for magnitudes from 1e5, so one axis never mixes the two.
fn linear_tick(v: f64, span: f64) -> String {
    let a = v.abs();
    let span = span.abs();
    if a <= 1e-9 * span || v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    if span < 1e-3 || a >= 1e5 {
        let s = log_tick(a);
        return if v < 0.0 { format!("-{s}") } else { s };
    }
    let digits = (3 - span.log10().floor() as i32).clamp(0, 9) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Configures the mesh and draws every series and the legend of one panel.
/// A macro because the linear and log charts have different coordinate types.
macro_rules! draw_panel {
    ($chart:ident, $fig:expr, $panel:expr, $last:expr, $x_span:expr, $y_fmt:expr, $separate_segments:expr) => {{
        let x_desc = if $last { $fig.x_label.as_str() } else { "" };
        $chart
            .configure_mesh()
            .x_label_formatter(&|v: &f64| linear_tick(*v, $x_span))
            .y_label_formatter($y_fmt)
            .x_desc(x_desc)
            .y_desc($panel.y_label.as_str())
            .label_style((FAMILY, 14))
            .axis_desc_style((FAMILY, 16))
            .light_line_style(RGBColor(238, 238, 238))
            .bold_line_style(RGBColor(215, 215, 215))
            .x_labels(10)
            .y_labels(8)
            .draw()
            .map_err(render_error)?;
        let mut any_named = false;
        for (k, s) in $panel.series.iter().enumerate() {
            let c = s.color.unwrap_or(PALETTE[k % PALETTE.len()]);
            let style = RGBColor(c.0, c.1, c.2).stroke_width(2);
            let keep = keep_indices(&s.y, $fig.max_points_per_series);
            let points = keep.iter().map(|&i| (s.x[i], s.y[i]));
            let anno =
                match (s.style, $separate_segments) {
                    (LineStyle::Solid, false) => $chart.draw_series(LineSeries::new(points, style)),
                    // One two-point path per segment: no mitred joins, so no spikes
                    // out of the panel at sharp reversals (see `draw`).
                    (LineStyle::Solid, true) => $chart.draw_series(keep.windows(2).map(|w| {
                        PathElement::new(vec![(s.x[w[0]], s.y[w[0]]), (s.x[w[1]], s.y[w[1]])], style)
                    })),
                    (LineStyle::Dashed, _) => $chart.draw_series(DashedLineSeries::new(points, 9, 6, style)),
                }
                .map_err(render_error)?;
            if !s.name.is_empty() {
                any_named = true;
                let gap_end = if s.style == LineStyle::Dashed { 13 } else { 8 };
                anno.label(s.name.as_str()).legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (8, 0)], style)
                        + PathElement::new(vec![(gap_end, 0), (22, 0)], style)
                });
            }
        }
        if any_named {
            $chart
                .configure_series_labels()
                .label_font((FAMILY, 14))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(render_error)?;
        }
    }};
}

/// Draws `fig` on `root`. `separate_segments`: draw solid lines segment by
/// segment. The bitmap backend strokes a wide polyline as polygons with
/// unlimited mitre joins, so a rapidly reversing series (a saturating
/// command) grows spikes far outside its panel (plotters issue 549); SVG
/// viewers limit mitres themselves, so the SVG keeps one polyline per series.
fn draw<DB: DrawingBackend>(
    fig: &Figure,
    root: &DrawingArea<DB, Shift>,
    separate_segments: bool,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(render_error)?;
    let body = root
        .margin(8, 0, 0, 0)
        .titled(&fig.title, (FAMILY, 24))
        .map_err(render_error)?;
    let areas = body.split_evenly((fig.panels.len(), 1));
    let (x0, x1) = x_range(fig);
    let n = fig.panels.len();
    for (i, (panel, area)) in fig.panels.iter().zip(areas.iter()).enumerate() {
        let last = i + 1 == n;
        let (y0, y1) = y_range(panel);
        let mut builder = ChartBuilder::on(area);
        builder
            .margin_left(10)
            .margin_right(25)
            .margin_top(6)
            .margin_bottom(4)
            .x_label_area_size(if last { 48 } else { 26 })
            .y_label_area_size(86);
        if !panel.title.is_empty() {
            builder.caption(&panel.title, (FAMILY, 17));
        }
        if panel.log_y {
            let mut chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(render_error)?;
            draw_panel!(
                chart,
                fig,
                panel,
                last,
                x1 - x0,
                &|v: &f64| log_tick(*v),
                separate_segments
            );
        } else {
            let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(render_error)?;
            draw_panel!(
                chart,
                fig,
                panel,
                last,
                x1 - x0,
                &|v: &f64| linear_tick(*v, y1 - y0),
                separate_segments
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{linear_tick, log_tick};

    #[test]
    fn tick_labels_have_no_float_noise() {
        assert_eq!(log_tick(1e-5), "1e-5");
        assert_eq!(log_tick(9.99999999e-5), "1e-4");
        assert_eq!(log_tick(0.01), "0.01");
        assert_eq!(log_tick(100.0), "100");
        assert_eq!(log_tick(2.5e-4), "2.5e-4");
        assert_eq!(linear_tick(0.30000000000000004, 1.0), "0.3");
        assert_eq!(linear_tick(-1.5, 1.0), "-1.5");
        assert_eq!(linear_tick(2e-5, 1e-4), "2e-5");
        assert_eq!(linear_tick(0.0, 1.0), "0");
        assert_eq!(linear_tick(-5.55e-17, 0.8), "0");
        assert_eq!(linear_tick(8e-4, 1.5e-3), "0.0008");
        assert_eq!(linear_tick(0.0012, 1.5e-3), "0.0012");
        assert_eq!(linear_tick(250.0, 1000.0), "250");
    }
}

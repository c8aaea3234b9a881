//! Writes real PNG and SVG files and checks them independently: the PNG is
//! decoded by the `png` crate, the SVG is searched for the title and the
//! series' polylines; every kind of bad input gives its typed error.

use armctl_plot::{Axis, Figure, Panel, PlotError, Series};
use std::path::PathBuf;

fn out_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("armctl-plot-test-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn two_panel() -> Figure {
    let t: Vec<f64> = (0..500).map(|i| i as f64 * 0.002).collect();
    let a: Vec<f64> = t.iter().map(|t| (7.0 * t).sin()).collect();
    let b: Vec<f64> = t.iter().map(|t| (7.0 * t).cos()).collect();
    Figure::new("Joints 3 and 4 TitleMarker", "time (s)")
        .panel(
            Panel::new("q3 (m)")
                .series(Series::new("actual-q3", t.clone(), a.clone()))
                .series(Series::new("nominal-q3", t.clone(), b.clone()).dashed()),
        )
        .panel(Panel::new("q4 (rad)").series(Series::new("actual-q4", t, a)))
        .size(800, 600)
}

#[test]
fn png_is_valid_and_has_the_requested_size() {
    let dir = out_dir("png");
    let path = dir.join("fig.png");
    two_panel().save_png(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (800, 600));
    // Not a blank canvas: some pixels are coloured (the lines) and most are white.
    let px = &buf[..info.buffer_size()];
    let channels = px.len() / (800 * 600);
    let coloured = px
        .chunks(channels)
        .filter(|p| {
            let (r, g, b) = (p[0] as i32, p[1] as i32, p[2] as i32);
            (r - g).abs() > 60 || (g - b).abs() > 60 || (r - b).abs() > 60
        })
        .count();
    assert!(coloured > 1000, "only {coloured} coloured pixels");
    assert!(
        coloured < 800 * 600 / 4,
        "{coloured} coloured pixels: not a line plot"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn png_text_is_drawn_with_the_embedded_font() {
    // The same figure with and without a long title must differ in dark pixels:
    // proves glyphs are rasterised (no system font is installed on CI).
    let dir = out_dir("font");
    let dark = |fig: &Figure, name: &str| {
        let path = dir.join(name);
        fig.save_png(&path).unwrap();
        let mut reader = png::Decoder::new(std::fs::File::open(&path).unwrap())
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        let c = buf.len() / (info.width * info.height) as usize;
        buf[..info.buffer_size()]
            .chunks(c)
            .filter(|p| p[0] < 80 && p[1] < 80 && p[2] < 80)
            .count()
    };
    let mut fig = two_panel();
    fig.title = String::new();
    let without = dark(&fig, "a.png");
    fig.title = "A long title with many glyphs WWWWWWWW".into();
    let with = dark(&fig, "b.png");
    assert!(
        with > without + 200,
        "title added only {} dark pixels",
        with - without
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn svg_contains_title_polylines_and_legend() {
    let dir = out_dir("svg");
    let path = dir.join("fig.svg");
    let fig = two_panel();
    fig.save_svg(&path).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..40]);
    assert!(svg.contains("TitleMarker"));
    assert!(svg.contains("actual-q3") && svg.contains("nominal-q3") && svg.contains("actual-q4"));
    assert!(svg.contains("time (s)") && svg.contains("q4 (rad)"));
    // Two solid series → at least two polylines with ~500 points each.
    let long_polylines = svg
        .split("<polyline")
        .skip(1)
        .filter(|p| {
            p.split("points=\"")
                .nth(1)
                .is_some_and(|pts| pts.split(' ').count() > 400)
        })
        .count();
    assert!(long_polylines >= 2, "{long_polylines} long polylines");
    assert_eq!(fig.to_svg_string().unwrap(), svg, "deterministic output");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn log_axis_and_long_series_render() {
    let t: Vec<f64> = (0..50_000).map(|i| i as f64 * 1e-3).collect();
    let e: Vec<f64> = t.iter().map(|t| 1e-4 + (-t).exp()).collect();
    let fig = Figure::single("log", "t (s)", "e (m)", vec![Series::new("e", t, e)]);
    let mut fig = fig;
    fig.panels[0].log_y = true;
    let svg = fig.to_svg_string().unwrap();
    // Thinned to at most ~max_points_per_series points.
    let longest = svg
        .split("points=\"")
        .skip(1)
        .map(|p| p.split('"').next().unwrap().split(' ').count())
        .max()
        .unwrap();
    assert!(longest <= fig.max_points_per_series + 4, "{longest}");
    assert!(longest > 1000, "{longest}");
}

#[test]
fn constant_and_single_point_series_render() {
    let fig = Figure::single(
        "flat",
        "t",
        "y",
        vec![
            Series::new("zero", vec![0.0, 1.0], vec![0.0, 0.0]),
            Series::new("one point", vec![0.5], vec![0.0]),
        ],
    );
    fig.to_svg_string().unwrap();
}

#[test]
fn bad_input_gives_typed_errors() {
    let ok = || Series::new("s", vec![0.0, 1.0], vec![1.0, 2.0]);
    let fig1 = |s: Series| Figure::single("t", "x", "y", vec![s]);

    assert_eq!(Figure::new("t", "x").to_svg_string(), Err(PlotError::NoPanels));
    assert_eq!(
        Figure::new("t", "x").panel(Panel::new("y")).to_svg_string(),
        Err(PlotError::EmptyPanel { panel: 0 })
    );
    assert_eq!(
        fig1(Series::new("empty", vec![], vec![])).to_svg_string(),
        Err(PlotError::EmptySeries {
            panel: 0,
            series: "empty".into()
        })
    );
    assert_eq!(
        fig1(Series::new("m", vec![0.0, 1.0, 2.0], vec![1.0])).to_svg_string(),
        Err(PlotError::LengthMismatch {
            panel: 0,
            series: "m".into(),
            x_len: 3,
            y_len: 1
        })
    );
    match fig1(Series::new("n", vec![0.0, 1.0], vec![1.0, f64::NAN])).save_svg("/nonexistent/x.svg") {
        Err(PlotError::NonFinite {
            panel: 0,
            axis: Axis::Y,
            index: 1,
            ref series,
            ..
        }) if series == "n" => {}
        other => panic!("{other:?}"),
    }
    match fig1(Series::new("i", vec![f64::INFINITY, 1.0], vec![1.0, 1.0])).to_svg_string() {
        Err(PlotError::NonFinite {
            axis: Axis::X,
            index: 0,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    // Second panel, log axis, a zero.
    let fig = Figure::new("t", "x").panel(Panel::new("a").series(ok())).panel(
        Panel::new("b")
            .log_y()
            .series(Series::new("z", vec![0.0, 1.0], vec![1.0, 0.0])),
    );
    assert_eq!(
        fig.to_svg_string(),
        Err(PlotError::NonPositiveOnLogAxis {
            panel: 1,
            series: "z".into(),
            index: 1,
            value: 0.0
        })
    );
    assert_eq!(
        fig1(ok()).size(10, 10).to_svg_string(),
        Err(PlotError::InvalidSize {
            width: 10,
            height: 10
        })
    );
    assert!(matches!(
        fig1(ok()).save_png("figure.svg"),
        Err(PlotError::WrongExtension { expected: "png", .. })
    ));
    let missing_dir = std::env::temp_dir().join("armctl-plot-no-such-dir/x/y.png");
    match fig1(ok()).save_png(&missing_dir) {
        Err(PlotError::Io { path, .. }) => assert_eq!(path, missing_dir),
        other => panic!("{other:?}"),
    }
    match fig1(ok()).save_svg(missing_dir.with_extension("svg")) {
        Err(e @ PlotError::Io { .. }) => assert!(e.to_string().contains("y.svg")),
        other => panic!("{other:?}"),
    }
}

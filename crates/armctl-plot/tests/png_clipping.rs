//! PNG lines stay inside their panels. plotters draws a line wider than one
//! pixel as polygons with mitred joins, and at the sharp reversals of a
//! rapidly oscillating signal (a saturating command) those mitres become
//! spikes far outside the plotting area (plotters issue 549; the SVG is
//! fine because the viewer limits mitres). Checked on the decoded pixels.

use armctl_plot::{Figure, Panel, Series, PALETTE};

/// A command that flips between its limits every sample.
fn zigzag_figure() -> Figure {
    let t: Vec<f64> = (0..3000).map(|i| i as f64 * 1e-3).collect();
    let u: Vec<f64> = (0..3000)
        .map(|i| if i % 2 == 0 { 10.0 } else { -10.0 } * (1.0 + 1e-3 * i as f64))
        .collect();
    let v: Vec<f64> = (0..3000).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect();
    Figure::new("commands", "time (s)")
        .panel(Panel::new("u0").series(Series::new("", t.clone(), u)))
        .panel(Panel::new("u1").series(Series::new("", t, v)))
        .size(900, 400)
}

fn decode(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::fs::File::open(path).unwrap())
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

#[test]
fn oscillating_series_do_not_spill_out_of_their_panels() {
    let dir = std::env::temp_dir().join(format!("armctl-plot-clip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("zigzag.png");
    zigzag_figure().save_png(&path).unwrap();
    let (w, h, px) = decode(&path);
    let series = PALETTE[0];
    let is_series = |x: u32, y: u32| {
        let i = 3 * (y * w + x) as usize;
        let (r, g, b) = (px[i], px[i + 1], px[i + 2]);
        // the line colour, allowing for anti-aliasing toward white
        (i32::from(r) - i32::from(series.0)).abs() < 40
            && (i32::from(g) - i32::from(series.1)).abs() < 40
            && (i32::from(b) - i32::from(series.2)).abs() < 40
    };
    let mut inside = 0usize;
    let mut outside = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if !is_series(x, y) {
                continue;
            }
            // the title band, the y-label area (86 px + margin) and the right margin are
            // never part of a plotting area
            if y < 34 || x < 90 || x >= w - 20 {
                outside.push((x, y));
            } else {
                inside += 1;
            }
        }
    }
    assert!(inside > 1000, "the series is drawn ({inside} px)");
    assert!(
        outside.is_empty(),
        "{} series pixels outside the panels, e.g. {:?}",
        outside.len(),
        &outside[..outside.len().min(5)]
    );
}

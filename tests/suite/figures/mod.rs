//! `geardyn plot` and the figure `geardyn map --png` writes, as a user runs them: the files
//! by their extension, bad input one line with exit 2 and nothing written; the studies'
//! figures in [`studies`].

mod studies;

use crate::command::geardyn;
use std::path::Path;

fn text(path: &Path) -> &str {
    path.to_str().expect("utf-8")
}

/// A short paper-fig4 run directory.
fn run_dir(dir: &Path) -> std::path::PathBuf {
    let out = dir.join("run");
    let o = geardyn(&[
        "run",
        "--preset",
        "paper-fig4",
        "--set",
        "transient_periods=20",
        "--set",
        "record_periods=32",
        "--set",
        "lyapunov_periods=0",
        "--out",
        text(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn plot_writes_svg_pdf_and_png_by_the_extension() {
    let dir = tempfile::tempdir().expect("temp dir");
    let run = run_dir(dir.path());
    for (kind, file, magic) in [
        ("poincare", "p.svg", &b"<svg"[..]),
        ("history", "h.pdf", &b"%PDF"[..]),
        ("spectrum", "s.png", &b"\x89PNG"[..]),
        ("phase", "nested/dir/f.svg", &b"<svg"[..]),
    ] {
        let out = dir.path().join(file);
        let o = geardyn(&[
            "plot",
            kind,
            "--from",
            text(&run),
            "--out",
            text(&out),
            "--size",
            "170x100",
            "--style",
            "mono",
        ]);
        assert!(
            o.status.success(),
            "{kind}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let bytes = std::fs::read(&out).expect("written");
        assert!(bytes.starts_with(magic), "{kind}");
        let said = String::from_utf8_lossy(&o.stdout);
        assert!(
            said.contains("170 × 100 mm") && said.contains(file),
            "{said}"
        );
    }
}

#[test]
fn bad_plot_input_is_one_line_exit_2_and_nothing_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    let run = run_dir(dir.path());
    let empty = dir.path().join("empty.csv");
    std::fs::write(&empty, "").expect("empty");
    let orphan = dir.path().join("orphan.csv");
    std::fs::write(&orphan, "speed,input_torque\n0.5,10\n").expect("csv");
    // A map's JSON whose CSV is gone.
    let widowed = dir.path().join("widowed.csv");
    std::fs::write(widowed.with_extension("json"), "{}").expect("json");
    let out = dir.path().join("fig.svg");
    let r = text(&run);
    for (args, says) in [
        (
            vec!["poincare", "--from", r, "--out", "fig.eps"],
            "must end in .svg, .pdf or .png",
        ),
        (
            vec!["poincare", "--from", r, "--size", "5x60"],
            "--size = 5 is outside the allowed range [20, 1000]",
        ),
        (
            vec!["poincare", "--from", r, "--size", "85"],
            "--size = 85: expected WxH in mm",
        ),
        (
            vec!["poincare", "--from", r, "--font-size", "0"],
            "--font-size = 0 is outside",
        ),
        (
            vec!["poincare", "--from", r, "--x-range", "3:1"],
            "--x-range = 3:1: expected A:B with A < B",
        ),
        (
            vec!["history", "--from", r, "--observable", "nothing"],
            "invalid value 'nothing' for '--observable",
        ),
        (
            vec!["history", "--from", "/nonexistent/run"],
            "not a directory",
        ),
        (vec!["map", "--from", text(&empty)], "empty.json"),
        (vec!["map", "--from", text(&orphan)], "orphan.json"),
        (vec!["map", "--from", text(&widowed)], "widowed.csv"),
    ] {
        let mut all = vec!["plot"];
        all.extend(&args);
        if !args.contains(&"--out") {
            all.extend(["--out", text(&out)]);
        }
        let o = geardyn(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!out.exists(), "{args:?} wrote a figure");
    }
    // An empty CSV in a run directory.
    std::fs::write(run.join("poincare.csv"), "").expect("empty");
    let o = geardyn(&["plot", "poincare", "--from", r, "--out", text(&out)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("poincare.csv: empty"));
    assert!(!out.exists());
}

/// A PNG's size, `Title` text and pixels.
fn decode(path: &Path) -> ((u32, u32), String, Vec<u8>) {
    let file = std::fs::File::open(path).expect("png");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("png");
    let info = reader.info();
    let size = (info.width, info.height);
    let title = info
        .utf8_text
        .iter()
        .find(|t| t.keyword == "Title")
        .and_then(|t| t.get_text().ok())
        .unwrap_or_default();
    let mut pixels = vec![0; reader.output_buffer_size().expect("size")];
    reader.next_frame(&mut pixels).expect("pixels");
    (size, title, pixels)
}

#[test]
fn a_map_png_is_a_figure_with_axes_a_key_and_a_title() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (csv, png_path) = (dir.path().join("m.csv"), dir.path().join("m.png"));
    let o = geardyn(&[
        "map",
        "--preset",
        "regime-map",
        "--x-steps",
        "8",
        "--y-steps",
        "6",
        "--transient",
        "100",
        "--record",
        "32",
        "--out",
        text(&csv),
        "--png",
        text(&png_path),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (size, title, first) = decode(&png_path);
    // 160 × 120 mm at 150 dpi.
    assert_eq!(size, (945, 709));
    assert!(
        title.starts_with("Regime map, 8 × 6 cells, period"),
        "{title}"
    );
    // The same figure again from the files.
    let again = dir.path().join("again.png");
    let o = geardyn(&[
        "plot",
        "map",
        "--from",
        text(&csv),
        "--out",
        text(&again),
        "--size",
        "160x120",
        "--font-size",
        "9",
        "--dpi",
        "150",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, _, second) = decode(&again);
    assert!(
        first == second,
        "the map's PNG and its figure from the files differ"
    );
    // The cells are painted: a good share of saturated pixels, not a white page of axes.
    let painted = first
        .chunks_exact(4)
        .filter(|p| p[..3].iter().max().unwrap_or(&0) - p[..3].iter().min().unwrap_or(&0) > 40)
        .count();
    assert!(painted * 4 > first.len() / 4, "{painted} coloured pixels");
}

/// Runs `geardyn` and asserts it succeeded.
fn ok(args: &[&str]) {
    let o = geardyn(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A period-2 orbit's two Poincaré points in `geardyn plot poincare` are inside the plot's
/// frame by more than their radius (issue 42, point 1): the automatic range is padded.
#[test]
fn a_poincare_figures_points_keep_a_margin_from_the_frame() {
    let dir = tempfile::tempdir().expect("temp dir");
    let run = dir.path().join("run");
    let figure = dir.path().join("p.svg");
    ok(&[
        "run",
        "--preset",
        "regime-map",
        "--set",
        "record_periods=40",
        "--set",
        "lyapunov_periods=0",
        "--out",
        text(&run),
    ]);
    ok(&[
        "plot",
        "poincare",
        "--from",
        text(&run),
        "--out",
        text(&figure),
    ]);
    let svg = std::fs::read_to_string(&figure).expect("written");
    let numbers = |s: &str| -> Vec<f64> {
        s.split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .filter_map(|t| t.parse().ok())
            .collect()
    };
    let clip = svg
        .split("<clipPath id=\"plot\"><rect ")
        .nth(1)
        .and_then(|s| s.split("/>").next())
        .expect("the plot's clip rectangle");
    let [x, y, width, height] = numbers(clip)[..] else {
        panic!("{clip}")
    };
    let radius = svg
        .split("<circle r=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .and_then(|r| r.parse::<f64>().ok())
        .expect("a marker");
    let points: std::collections::BTreeSet<String> = svg
        .split("transform=\"translate(")
        .skip(1)
        .filter_map(|s| s.split(')').next().map(str::to_string))
        .collect();
    assert_eq!(points.len(), 2, "a period-2 orbit: {points:?}");
    for point in &points {
        let [px, py] = numbers(point)[..] else {
            panic!("{point}")
        };
        let room = (px - x)
            .min(x + width - px)
            .min(py - y)
            .min(y + height - py);
        assert!(room >= radius + 3.0, "{point} {room:.2} pt from the frame");
    }
}

//! The studies' figures as a user makes them from a sweep's, a continuation's, a map's and a
//! basin picture's files: a response, a bifurcation diagram, a basin picture, curves over a
//! map; bad study data one line with exit 2.

use std::path::Path;

use super::{decode, geardyn, ok, text};

/// The jump-phenomenon preset's sweep (both directions) and continuation, as a user makes
/// them: `(sweep.csv, cont.csv)`, each with its JSON beside it.
fn studies(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let (sweep, cont) = (dir.join("sweep.csv"), dir.join("cont.csv"));
    ok(&[
        "sweep",
        "--preset",
        "jump-phenomenon",
        "--steps",
        "30",
        "--direction",
        "both",
        "--out",
        text(&sweep),
    ]);
    ok(&[
        "continue",
        "--preset",
        "jump-phenomenon",
        "--out",
        text(&cont),
    ]);
    (sweep, cont)
}

/// The figure `geardyn plot KIND --from FILES` draws, read in-process from the same files.
fn figure_of(kind: geardyn_figure::kinds::Kind, from: &[&Path]) -> geardyn_figure::Figure {
    let from = from.iter().map(|p| p.to_path_buf()).collect();
    geardyn_figure::kinds::figure(&geardyn_figure::kinds::Plot::new(
        kind,
        from,
        geardyn_figure::Page::default(),
    ))
    .expect("a figure")
}

/// The named series of `figure`: (name, shape, points).
fn series(figure: &geardyn_figure::Figure) -> Vec<(&str, &geardyn_figure::Shape, &[[f64; 2]])> {
    figure
        .layers
        .iter()
        .filter_map(|l| match l {
            geardyn_figure::Layer::Series {
                name,
                shape,
                points,
                ..
            } => Some((name.as_str(), shape, points.as_slice())),
            geardyn_figure::Layer::Image(_) => None,
        })
        .collect()
}

#[test]
fn a_response_draws_the_branches_stable_solid_unstable_dashed_with_their_special_points() {
    use geardyn_figure::{Dash, Shape};
    let dir = tempfile::tempdir().expect("temp dir");
    let (sweep, cont) = studies(dir.path());
    let fig = dir.path().join("response.svg");
    ok(&[
        "plot",
        "response",
        "--from",
        text(&sweep),
        "--from",
        text(&cont),
        "--out",
        text(&fig),
    ]);
    let svg = std::fs::read_to_string(&fig).expect("svg");
    assert!(svg.contains("stroke-dasharray"), "no dashed branch");
    for word in [
        "stable orbits",
        "unstable orbits",
        "sweep up",
        "sweep down",
        "fold",
        "period doubling",
        "grazing",
    ] {
        assert!(
            svg.contains(&format!(">{word}</text>")),
            "no legend entry {word}"
        );
    }
    let figure = figure_of(geardyn_figure::kinds::Kind::Response, &[&sweep, &cont]);
    let drawn = series(&figure);
    assert!(
        drawn
            .iter()
            .any(|(n, s, _)| *n == "stable orbits" && **s == Shape::Line(Dash::Solid))
    );
    assert!(
        drawn
            .iter()
            .any(|(n, s, _)| *n == "unstable orbits" && **s == Shape::Line(Dash::Dashed))
    );
    // The fold is drawn where the continuation found it, at its DTE.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cont.with_extension("json")).expect("json"))
            .expect("json");
    let fold = summary["branches"]
        .as_array()
        .expect("branches")
        .iter()
        .flat_map(|b| b["special_points"].as_array().expect("points").iter())
        .find(|p| p["kind"] == "fold")
        .and_then(|p| p["value"].as_f64())
        .expect("the jump preset has a fold");
    let (_, _, marks) = drawn
        .iter()
        .find(|(n, ..)| *n == "fold")
        .expect("fold marked");
    assert_eq!(marks.len(), 1);
    assert!((marks[0][0] - fold).abs() < 1e-9, "{marks:?} vs {fold}");
    // The sweep's points: one per value and direction, 30 each way.
    for name in ["sweep up", "sweep down"] {
        let (_, _, points) = drawn.iter().find(|(n, ..)| *n == name).expect("sweep");
        assert_eq!(points.len(), 30, "{name}");
    }
    // The DTE's RMS in its place.
    let rms = dir.path().join("rms.svg");
    ok(&[
        "plot",
        "response",
        "--from",
        text(&sweep),
        "--measure",
        "dte_rms",
        "--out",
        text(&rms),
    ]);
    let svg = std::fs::read_to_string(&rms).expect("svg");
    assert!(svg.contains(">δ1 RMS ["), "no RMS axis");
    // The branches alone, or the sweep alone, make a figure too.
    for from in [&cont, &sweep] {
        let out = dir.path().join("one.pdf");
        ok(&[
            "plot",
            "response",
            "--from",
            text(from),
            "--out",
            text(&out),
        ]);
    }
}

#[test]
fn a_bifurcation_diagram_shows_every_strobe_of_the_sweep() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (sweep, _) = studies(dir.path());
    let fig = dir.path().join("bifurcation.png");
    ok(&[
        "plot",
        "bifurcation",
        "--from",
        text(&sweep),
        "--out",
        text(&fig),
    ]);
    let (_, title, _) = decode(&fig);
    assert!(title.starts_with("Bifurcation diagram"), "{title}");
    let figure = figure_of(geardyn_figure::kinds::Kind::Bifurcation, &[&sweep]);
    let rows = std::fs::read_to_string(&sweep)
        .expect("csv")
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(3).is_some_and(|v| !v.is_empty()))
        .count();
    let drawn: usize = series(&figure).iter().map(|(_, _, p)| p.len()).sum();
    assert_eq!(drawn, rows);
    assert!(
        figure.y.label.starts_with("delta1 [b_c]"),
        "{}",
        figure.y.label
    );
}

#[test]
fn a_basin_picture_is_a_figure_with_its_attractors_named_and_marked() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (csv, png_path) = (dir.path().join("b.csv"), dir.path().join("b.png"));
    ok(&[
        "basins",
        "--preset",
        "coexisting-attractors",
        "--x-steps",
        "24",
        "--y-steps",
        "24",
        "--out",
        text(&csv),
        "--png",
        text(&png_path),
    ]);
    let (size, title, first) = decode(&png_path);
    assert_eq!(size, (945, 709));
    assert!(
        title.starts_with("Basins of attraction, 24 × 24 cells"),
        "{title}"
    );
    let again = dir.path().join("again.png");
    ok(&[
        "plot",
        "basins",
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
    let (_, _, second) = decode(&again);
    assert!(
        first == second,
        "the basins' PNG and its figure from the files differ"
    );
    let figure = figure_of(geardyn_figure::kinds::Kind::Basins, &[&csv]);
    let geardyn_figure::Key::Categories(entries) = &figure.key else {
        panic!("a basin picture names its attractors")
    };
    // Each attractor with its share; the shares add up to the whole plane.
    let total: f64 = entries
        .iter()
        .map(|(name, _)| {
            name.rsplit(", ")
                .next()
                .and_then(|s| s.trim_end_matches(" %").parse::<f64>().ok())
                .expect("a share")
        })
        .sum();
    assert!((total - 100.0).abs() < 0.2, "{entries:?}");
    assert!(
        entries.len() >= 2,
        "the preset has two attractors: {entries:?}"
    );
    // Their Poincaré points marked, one per periodic attractor.
    let (_, _, marks) = series(&figure)
        .into_iter()
        .find(|(n, ..)| n.contains("Poincaré points"))
        .expect("marked");
    assert_eq!(
        marks.len(),
        entries
            .iter()
            .filter(|(n, _)| n.contains("period-1"))
            .count()
    );
}

#[test]
fn bad_study_data_is_one_line_exit_2_and_nothing_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (sweep, cont) = studies(dir.path());
    let lone = dir.path().join("lone.csv");
    std::fs::copy(&sweep, &lone).expect("copy");
    let out = dir.path().join("fig.svg");
    let (s, c) = (text(&sweep), text(&cont));
    for (args, says) in [
        (
            vec!["bifurcation", "--from", c],
            "reads a `geardyn sweep` CSV",
        ),
        (
            vec!["response", "--from", s, "--from", s],
            "not two of a kind",
        ),
        (
            vec!["response", "--from", s, "--measure", "nothing"],
            "--measure",
        ),
        (
            vec!["history", "--from", s, "--observable", "dte_rms"],
            "--observable",
        ),
        (
            vec!["bifurcation", "--from", s, "--from", c],
            "reads one --from",
        ),
        (vec!["bifurcation", "--from", text(&lone)], "lone.json"),
        (vec!["basins", "--from", s], "no grid"),
    ] {
        let mut all = vec!["plot"];
        all.extend(&args);
        all.extend(["--out", text(&out)]);
        let o = geardyn(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!out.exists(), "{args:?} wrote a figure");
    }
}

#[test]
fn a_map_figure_draws_the_curves_of_its_plane_over_it() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (map, curves, fig) = (
        dir.path().join("m.csv"),
        dir.path().join("pd.csv"),
        dir.path().join("m.svg"),
    );
    ok(&[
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
        text(&map),
    ]);
    ok(&[
        "curves",
        "--preset",
        "regime-map",
        "--kind",
        "period-doubling",
        "--seeds",
        "3",
        "--out",
        text(&curves),
    ]);
    ok(&[
        "plot",
        "map",
        "--from",
        text(&map),
        "--from",
        text(&curves),
        "--out",
        text(&fig),
    ]);
    let svg = std::fs::read_to_string(&fig).expect("svg");
    assert!(
        svg.contains(">period-doubling curves</text>"),
        "no legend entry"
    );
    assert!(svg.contains("stroke-dasharray=\"4 2\""), "no dashed curve");
    // The legend covers none of the map's cells: above the plot (issue 42, point 8).
    let attribute = |tag: &str, name: &str| -> f64 {
        tag.split(&format!(" {name}=\""))
            .nth(1)
            .and_then(|s| s.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{name} of {tag}"))
    };
    let plot_top = attribute(
        svg.split("<clipPath id=\"plot\"><rect")
            .nth(1)
            .expect("the plot's clip"),
        "y",
    );
    let entry = svg
        .split("<text")
        .find(|t| t.contains(">period-doubling curves</text>"))
        .expect("the entry");
    assert!(
        attribute(entry, "y") < plot_top,
        "the legend over the map: {entry}"
    );
    let figure = figure_of(geardyn_figure::kinds::Kind::Map, &[&map, &curves]);
    let rows = std::fs::read_to_string(&curves)
        .expect("csv")
        .lines()
        .count()
        - 1;
    let drawn: usize = series(&figure)
        .iter()
        .filter(|(n, ..)| *n == "period-doubling curves")
        .map(|(_, _, p)| p.len())
        .sum();
    assert_eq!(drawn, rows, "every curve point drawn");
    // Curves of another plane: one line, exit 2.
    let other = dir.path().join("jump.csv");
    let mut args = vec!["curves"];
    args.extend(crate::curves::JUMP_PLANE);
    args.extend(["--seeds", "2", "--out", text(&other)]);
    ok(&args);
    let out = dir.path().join("bad.svg");
    let o = geardyn(&[
        "plot",
        "map",
        "--from",
        text(&map),
        "--from",
        text(&other),
        "--out",
        text(&out),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("its curves vary speed × mesh_damping, the map speed × input_torque"),
        "{err}"
    );
    assert!(!out.exists());
}

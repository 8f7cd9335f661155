//! A gearbox file: a five-speed layshaft layout read and joined into rotors on a mesh tree
//! with the speeds of its rigid rotation worked by hand (docs/model.md (G11)–(G12)), and every
//! fault one line naming its table and key.

use crate::command::geardyn;
use geardyn::gearbox::{Gearbox, GearboxError, Rotors};

/// A five-speed layshaft gearbox: a constant-mesh pair from the input shaft to the
/// countershaft, five speed pairs from the countershaft to loose gears on the main shaft,
/// `engaged` the one its synchroniser locks.
pub fn five_speed(engaged: &str) -> String {
    let mut text = String::from(
        r#"
[[shaft]]
name = "input"
span = 0.12
rigidity = 1.0e4

[[shaft]]
name = "counter"
span = 0.30
rigidity = 2.5e4

[[shaft]]
name = "main"
span = 0.30
rigidity = 2.0e4

[[gear]]
name = "input cm"
shaft = "input"
position = 0.09
teeth = 23
mounting = "fixed"

[[gear]]
name = "counter cm"
shaft = "counter"
position = 0.03
teeth = 41
mounting = "fixed"

[[pair]]
gears = ["input cm", "counter cm"]
module = 0.0025
helix_angle = 25
face_width = 0.02
"#,
    );
    // (speed, countershaft teeth, main shaft teeth, position on both)
    let speeds = [
        ("1st", 14, 45, 0.27),
        ("2nd", 21, 39, 0.22),
        ("3rd", 27, 33, 0.17),
        ("4th", 32, 28, 0.12),
        ("5th", 37, 23, 0.07),
    ];
    for (speed, counter, main, at) in speeds {
        let mounting = if speed == engaged { "engaged" } else { "free" };
        text += &format!(
            r#"
[[gear]]
name = "{speed} counter"
shaft = "counter"
position = {at}
teeth = {counter}
mounting = "fixed"

[[gear]]
name = "{speed} main"
shaft = "main"
position = {at}
teeth = {main}
mounting = "{mounting}"

[[pair]]
gears = ["{speed} counter", "{speed} main"]
module = 0.0025
helix_angle = 25
face_width = 0.016
"#
        );
    }
    text
}

#[test]
fn a_five_speed_layshaft_gearbox_is_seven_rotors_on_a_tree_with_its_ratios() {
    let gearbox = Gearbox::from_toml(&five_speed("3rd")).expect("a gearbox");
    assert_eq!(
        (
            gearbox.shafts.len(),
            gearbox.gears.len(),
            gearbox.pairs.len()
        ),
        (3, 12, 6)
    );
    let rotors = Rotors::of(&gearbox).expect("a tree");
    assert_eq!(
        rotors.names,
        [
            "input", "counter", "main", "1st main", "2nd main", "4th main", "5th main"
        ]
    );
    // By hand: the countershaft at 23/41 of the input; the main shaft through 3rd at
    // 23/41 · 27/33 (an overall ratio of 41·33/(23·27) = 2.1787); each idle loose gear at the
    // countershaft's speed times its pair's teeth.
    let counter = 23.0 / 41.0;
    let expected = [
        1.0,
        counter,
        counter * 27.0 / 33.0,
        counter * 14.0 / 45.0,
        counter * 21.0 / 39.0,
        counter * 32.0 / 28.0,
        counter * 37.0 / 23.0,
    ];
    for (k, (got, want)) in rotors.speed.iter().zip(expected).enumerate() {
        assert!(
            (got / want - 1.0).abs() < 1e-15,
            "{}: {got} vs {want}",
            rotors.names[k]
        );
    }
    assert!((1.0 / rotors.speed[2] - 2.178_744).abs() < 5e-7);
    // The engaged gear turns with its shaft; an idle one is a rotor of its own.
    let gear = |name: &str| {
        gearbox
            .gears
            .iter()
            .position(|g| g.name == name)
            .expect(name)
    };
    assert_eq!(rotors.of_gear[gear("3rd main")], 2);
    assert_eq!(rotors.of_gear[gear("4th main")], 5);
    // Every pair's geometry: a helical pair meshes with a contact ratio above 1.
    for pair in &gearbox.pairs {
        assert!(pair.geometry.transverse_contact_ratio > 1.0);
        assert!(pair.geometry.overlap_ratio > 0.5);
    }
    // Another gear engaged: the main shaft's speed follows it.
    let second =
        Rotors::of(&Gearbox::from_toml(&five_speed("2nd")).expect("gearbox")).expect("tree");
    assert!((second.speed[2] - counter * 21.0 / 39.0).abs() < 1e-15);
}

/// Each fault of a gearbox file is one line naming the table and key, the value and what it
/// may be.
#[test]
fn every_fault_of_a_gearbox_file_names_its_key() {
    let good = five_speed("3rd");
    let cases: Vec<(String, &str)> = vec![
        (
            good.replacen(
                "shaft = \"counter\"\nposition = 0.03",
                "shaft = \"lay\"\nposition = 0.03",
                1,
            ),
            "gear[1].shaft = \"lay\": no shaft has that name; the shafts are \"input\", \"counter\", \"main\"",
        ),
        (
            good.replacen(
                "teeth = 28\nmounting = \"free\"",
                "teeth = 28\nmounting = \"engaged\"",
                1,
            ),
            "gear[9].mounting = \"engaged\": \"4th main\" and \"3rd main\" are both engaged on the shaft \"main\", which locks the gearbox; engage one",
        ),
        (
            good.replacen("teeth = 14", "teeth = 3", 1),
            "pair[1] (\"1st counter\", \"1st main\"): teeth = 3 is outside the allowed range",
        ),
        (
            good.replacen("face_width = 0.02", "face_width = 0", 1),
            "pair[0] (\"input cm\", \"counter cm\"): face_width = 0 is outside the allowed range",
        ),
        (
            good.replacen("teeth = 14", "teeth = 9", 1),
            "pair[1] (\"1st counter\", \"1st main\"): profile_shift = 0 undercuts the pinion's 9 teeth",
        ),
        (
            good.replacen("position = 0.09", "position = 0.5", 1),
            "gear[0].position = 0.5 is outside the allowed range",
        ),
        (
            good.replacen(
                "gears = [\"input cm\", \"counter cm\"]",
                "gears = [\"input cm\", \"input cm\"]",
                1,
            ),
            "pair[0].gears: \"input cm\" and \"input cm\" are both on the shaft \"input\"",
        ),
        (
            good.replacen("rigidity = 1.0e4", "rigidity = -1", 1),
            "shaft[0].rigidity = -1 is outside the allowed range",
        ),
        (
            good.replacen("span = 0.12", "span = 0.12\nlength = 3", 1),
            "line 5: unknown field `length`",
        ),
        (
            good.clone()
                + "\n[[pair]]\ngears = [\"2nd counter\", \"3rd main\"]\nmodule = 0.0025\nface_width = 0.016\n",
            "pair[6] closes a loop of meshes",
        ),
        (
            good.clone()
                + "\n[[gear]]\nname = \"idler\"\nshaft = \"input\"\nposition = 0.05\nteeth = 30\nmounting = \"fixed\"\n",
            "gear[12] \"idler\" meshes with no gear",
        ),
        (
            good.replacen(
                "name = \"input cm\"\nshaft = \"input\"",
                "name = \"input cm\"\nshaft = \"main\"",
                1,
            )
            .replacen("mounting = \"engaged\"", "mounting = \"free\"", 1),
            "is not driven from the input shaft \"input\"",
        ),
        (
            good.replacen("rigidity = 1.0e4", "rigidity = 1.0e4\nstiffness = 1e8", 1),
            "shaft[0] gives both rigidity and stiffness; give one",
        ),
        (
            good.replacen("rigidity = 1.0e4\n", "", 1),
            "shaft[0] gives neither rigidity (E I, N m²) nor stiffness",
        ),
        (
            good.replacen("teeth = 23\nmounting", "teeth = 23\nmass = -2\nmounting", 1),
            "gear[0].mass = -2 is outside the allowed range",
        ),
        (
            good.replacen("face_width = 0.02", "face_width = 0.02\nbacklash = 0.5", 1),
            "pair[0].backlash = 0.5 is outside the allowed range [0, 0.01]",
        ),
        (
            good.replacen(
                "face_width = 0.02",
                "face_width = 0.02\nstiffness_harmonics = [1e7, 1e13]",
                1,
            ),
            "pair[0].stiffness_harmonics[1] = 1e13 is outside the allowed range",
        ),
    ];
    for (text, says) in cases {
        let error: GearboxError = Gearbox::from_toml(&text).expect_err(says);
        let line = error.to_string();
        assert!(line.contains(says), "{line}\n  wanted: {says}");
        assert_eq!(line.lines().count(), 1, "{line}");
    }
}

/// `geardyn info --gearbox FILE` says each mesh's geometry and stiffness and each rotor's
/// speed; `--json` the same numbers by name, the mean stiffness c_γα b (G8); a faulty file one
/// line naming the file and the key, exit 2.
#[test]
fn info_of_a_gearbox_file_tells_its_meshes_and_rotors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("five.toml");
    std::fs::write(&path, five_speed("3rd")).expect("written");
    let file = path.to_str().expect("utf-8");
    let o = geardyn(&["info", "--gearbox", file]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        text.lines().filter(|l| l.starts_with("mesh ")).count(),
        6,
        "{text}"
    );
    assert!(
        text.contains("mesh 3: 3rd counter (27 teeth) with 3rd main (33 teeth)"),
        "{text}"
    );
    assert!(text.contains("main 0.45898"), "{text}");
    // The whole gearbox's modes: 12 lateral (1 + 6 + 5 gears) and 6 torsional.
    let frequencies = text
        .lines()
        .find_map(|l| l.strip_prefix("natural frequencies (the coordinate moving most): "))
        .unwrap_or_else(|| panic!("{text}"));
    assert_eq!(frequencies.matches(" Hz (").count(), 18, "{frequencies}");
    let o = geardyn(&["info", "--gearbox", file, "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let gearbox = Gearbox::from_toml(&five_speed("3rd")).expect("gearbox");
    for (k, mesh) in json["meshes"]
        .as_array()
        .expect("meshes")
        .iter()
        .enumerate()
    {
        let b_mm = gearbox.pairs[k].pair.face_width * 1e3;
        let mean = mesh["mean_stiffness_n_per_m"].as_f64().expect("k_m");
        let c_gamma = mesh["mesh_stiffness"].as_f64().expect("c_γα");
        assert!(
            (mean / (c_gamma * b_mm * 1e6) - 1.0).abs() < 1e-12,
            "{mesh}"
        );
        let eps = mesh["transverse_contact_ratio"].as_f64().expect("ε_α");
        assert_eq!(eps, gearbox.pairs[k].geometry.transverse_contact_ratio);
    }
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        five_speed("3rd").replacen("teeth = 14", "teeth = 3", 1),
    )
    .expect("written");
    let o = geardyn(&["info", "--gearbox", bad.to_str().expect("utf-8")]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("bad.toml: pair[1] (\"1st counter\", \"1st main\"): teeth = 3"),
        "{err}"
    );
}

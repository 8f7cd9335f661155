//! What a figure costs: a Poincaré figure of 65 536 points (the window's full buffer; a
//! Hénon attractor stands in for paper-fig4's cloud: the cost does not depend on where the
//! points came from) and a 200 × 200 regime map, each as SVG (the baseline), PDF and PNG.
//! The file sizes are printed once.

use criterion::{Criterion, criterion_group, criterion_main};

use geardyn_figure::{Axis, Figure, Image, Key, Layer, Marker, Page, Provenance, Shape, svg};

fn figure(layers: Vec<Layer>, key: Key, x: (f64, f64), y: (f64, f64)) -> Figure {
    let axis = |label: &str, range| Axis {
        label: label.into(),
        range,
        log: false,
    };
    Figure {
        page: Page::default(),
        title: "benchmark".into(),
        x: axis("y1g [µm]", x),
        y: axis("y1g_dot [m/s]", y),
        layers,
        key,
        notes: Vec::new(),
        provenance: Provenance::default(),
    }
}

fn poincare() -> Figure {
    let (mut x, mut y) = (0.1_f64, 0.1_f64);
    let points = (0..65_536)
        .map(|_| {
            (x, y) = (1.0 - 1.4 * x * x + y, 0.3 * x);
            [x, y]
        })
        .collect();
    let series = Layer::Series {
        name: String::new(),
        colour: [31, 119, 200],
        points,
        shape: Shape::Points(Marker::Disk, 2.0),
    };
    figure(vec![series], Key::None, (-1.5, 1.5), (-0.45, 0.45))
}

fn map() -> Figure {
    let (nx, ny) = (200, 200);
    let rgba = (0..nx * ny)
        .flat_map(|k| {
            let (i, j) = (k % nx, k / nx);
            [
                (i * 255 / nx) as u8,
                (j * 255 / ny) as u8,
                ((i ^ j) % 7 * 36) as u8,
                255,
            ]
        })
        .collect();
    let image = Layer::Image(Image {
        extent: [0.0, 1.0, 0.0, 1.0],
        width: nx,
        height: ny,
        rgba,
    });
    let key = Key::Scale {
        label: "λ per strobe period".into(),
        min: -0.5,
        max: 0.4,
        colours: (0..64).map(|k| [k * 4, 60, 255 - k * 4]).collect(),
    };
    figure(vec![image], key, (0.0, 1.0), (0.0, 1.0))
}

fn bench(c: &mut Criterion) {
    for (name, figure) in [("poincare_65536", poincare()), ("map_200x200", map())] {
        let svg_bytes = svg(&figure).len();
        let pdf_bytes = geardyn_figure::pdf(&figure).map_or(0, |b| b.len());
        let png_bytes = geardyn_figure::png(&figure, 300.0).map_or(0, |b| b.len());
        eprintln!("{name}: SVG {svg_bytes} B, PDF {pdf_bytes} B, PNG (300 dpi) {png_bytes} B");
        let mut group = c.benchmark_group(name);
        group.sample_size(10);
        group.bench_function("svg", |b| b.iter(|| svg(&figure)));
        group.bench_function("pdf", |b| b.iter(|| geardyn_figure::pdf(&figure)));
        group.bench_function("png_300dpi", |b| {
            b.iter(|| geardyn_figure::png(&figure, 300.0))
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

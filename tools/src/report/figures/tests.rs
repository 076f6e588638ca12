//! Figures rendered from synthetic runs: files, sizes, and what is drawn in them.

use std::fs;
use std::path::Path;

use plotters::style::RGBColor;

use super::canvas::{RUN, RUN_ESTIMATE, VS};
use super::synthetic::{metrics, run, temp_dir, without_estimates};
use super::write_all;
use crate::report::data::{Role, RunData};

/// Header (title + legend) height: pixels below it are plotted data, not legend.
const HEADER: u32 = 78;

/// Every figure of a full comparison, with its intended size.
const ALL: [(&str, u32, u32); 11] = [
    ("fig04_trajectory_3d.png", 1000, 860),
    ("fig05_phase_portraits.png", 1520, 548),
    ("fig08_position_tracking.png", 1200, 978),
    ("fig09_attitude_tracking.png", 1200, 978),
    ("fig10_rmse.png", 1200, 558),
    ("fig13_disturbance_position.png", 1600, 978),
    ("fig14_disturbance_attitude.png", 1600, 978),
    ("fig15_control_inputs.png", 1400, 738),
    ("fig16_rotor_thrust_torque.png", 1400, 1078),
    ("fig17_power.png", 1200, 498),
    ("fig18_rotor_speeds.png", 1400, 738),
];

/// A decoded PNG: size and 8-bit RGB pixels.
struct Image {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Image {
    fn open(path: &Path) -> Image {
        let file = fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let decoder = png::Decoder::new(std::io::BufReader::new(file));
        let mut reader = decoder.read_info().expect("PNG header");
        let mut rgb = vec![0; reader.output_buffer_size().expect("buffer size")];
        let info = reader.next_frame(&mut rgb).expect("PNG data");
        assert_eq!(info.color_type, png::ColorType::Rgb, "{}", path.display());
        assert_eq!(info.bit_depth, png::BitDepth::Eight, "{}", path.display());
        Image {
            width: info.width,
            height: info.height,
            rgb,
        }
    }

    /// Pixels below the header matching `keep`.
    fn count(&self, keep: impl Fn([u8; 3]) -> bool) -> usize {
        let row = self.width as usize * 3;
        self.rgb[HEADER as usize * row..]
            .chunks_exact(3)
            .filter(|p| keep([p[0], p[1], p[2]]))
            .count()
    }

    /// Pixels below the header of exactly `c`: lines are drawn without antialiasing.
    fn count_color(&self, c: RGBColor) -> usize {
        self.count(|p| p == [c.0, c.1, c.2])
    }
}

fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn pair() -> (RunData, RunData) {
    // 60 s at 100 Hz: 6001 samples, three times the decimation cap.
    (
        run("proposed", 60.0, 100.0, 0.05),
        run("baseline", 60.0, 100.0, 0.3),
    )
}

#[test]
fn every_figure_is_a_png_of_its_size_with_both_runs_drawn() {
    let dir = temp_dir("figures-all");
    let (a, b) = pair();
    let (ma, mb) = (metrics("proposed", 1.0), metrics("baseline", 2.5));
    let figs = write_all(&a, Some(&b), &ma, Some(&mb), &dir).unwrap();

    let listed: Vec<&str> = figs.iter().map(|f| f.file.as_str()).collect();
    let expected: Vec<&str> = ALL.iter().map(|f| f.0).collect();
    assert_eq!(listed, expected);
    assert_eq!(files(&dir), expected);
    for (fig, &(file, w, h)) in figs.iter().zip(&ALL) {
        let img = Image::open(&dir.join(file));
        assert_eq!((img.width, img.height), (w, h), "{file}");
        // A legend swatch is in the header; these pixels are the plotted data.
        let (run, vs) = (img.count_color(RUN), img.count_color(VS));
        assert!(run > 200, "{file}: {run} pixels of the run's colour");
        assert!(vs > 200, "{file}: {vs} pixels of the comparison's colour");
        assert!(
            !fig.title.is_empty() && fig.caption.contains("proposed"),
            "{file}: {fig:?}"
        );
        assert!(
            fig.caption.contains("baseline"),
            "{file}: caption without the comparison: {fig:?}"
        );
    }
    // Estimates are drawn where the run has them.
    for file in ["fig08_position_tracking.png", "fig09_attitude_tracking.png"] {
        let n = Image::open(&dir.join(file)).count_color(RUN_ESTIMATE);
        assert!(n > 200, "{file}: {n} pixels of the estimate colour");
    }
    // The synthetic rotors pass the clamp now and then: shaded spans (orange at 25 %
    // over white) in the rotor-speed figure only.
    let shaded = |file: &str| {
        Image::open(&dir.join(file))
            .count(|[r, g, b]| r == 255 && (228..=234).contains(&g) && (188..=194).contains(&b))
    };
    assert!(
        shaded("fig18_rotor_speeds.png") > 5000,
        "no saturation shading"
    );
    assert_eq!(shaded("fig17_power.png"), 0);
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn without_estimates_the_estimate_figures_are_skipped() {
    let dir = temp_dir("figures-noest");
    let (a, b) = pair();
    let (a, b) = (without_estimates(a), without_estimates(b));
    let figs = write_all(&a, Some(&b), &metrics("proposed", 1.0), None, &dir).unwrap();
    let expected: Vec<&str> = ALL
        .iter()
        .map(|f| f.0)
        .filter(|f| !f.starts_with("fig13") && !f.starts_with("fig14"))
        .collect();
    assert_eq!(
        figs.iter().map(|f| f.file.as_str()).collect::<Vec<_>>(),
        expected
    );
    assert_eq!(files(&dir), expected);
    let img = Image::open(&dir.join("fig08_position_tracking.png"));
    assert_eq!(
        img.count_color(RUN_ESTIMATE),
        0,
        "estimate drawn without estimates"
    );
    assert!(img.count_color(RUN) > 200 && img.count_color(VS) > 200);
    // Without comparison metrics the RMSE bars are the run's only.
    let rmse = Image::open(&dir.join("fig10_rmse.png"));
    assert!(rmse.count_color(RUN) > 1000);
    assert_eq!(rmse.count_color(VS), 0);
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_disturbance_figures_use_the_comparison_estimates_when_the_run_has_none() {
    let dir = temp_dir("figures-pid-first");
    let (a, b) = pair();
    let a = without_estimates(a);
    let figs = write_all(&a, Some(&b), &metrics("proposed", 1.0), None, &dir).unwrap();
    let f13 = figs
        .iter()
        .find(|f| f.file == "fig13_disturbance_position.png")
        .expect("fig13");
    assert!(
        f13.caption.contains("baseline (red)") && !f13.caption.contains("proposed (blue)"),
        "{f13:?}"
    );
    let img = Image::open(&dir.join(&f13.file));
    assert!(img.count_color(VS) > 200);
    assert_eq!(img.count_color(RUN), 0);
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_run_with_only_positions_gets_the_position_figures() {
    let dir = temp_dir("figures-posonly");
    let mut a = run("solo", 20.0, 50.0, 0.1);
    a.roles.retain(|r, _| *r == Role::Position);
    let mut m = metrics("solo", 1.0);
    m.attitude = None;
    let figs = write_all(&a, None, &m, None, &dir).unwrap();
    let names: Vec<&str> = figs.iter().map(|f| f.file.as_str()).collect();
    assert_eq!(
        names,
        [
            "fig04_trajectory_3d.png",
            "fig08_position_tracking.png",
            "fig10_rmse.png"
        ]
    );
    // One group of bars: the RMSE figure is narrower.
    let img = Image::open(&dir.join("fig10_rmse.png"));
    assert_eq!((img.width, img.height), (650, 558));
    assert_eq!(img.count_color(VS), 0);

    // Nothing to draw is not an error.
    a.roles.clear();
    m.position = None;
    let empty = temp_dir("figures-empty");
    assert_eq!(write_all(&a, None, &m, None, &empty).unwrap(), vec![]);
    assert!(files(&empty).is_empty());
    fs::remove_dir_all(dir).unwrap();
    fs::remove_dir_all(empty).unwrap();
}

#[test]
fn same_data_gives_the_same_bytes() {
    let (a, b) = pair();
    let (ma, mb) = (metrics("proposed", 1.0), metrics("baseline", 2.5));
    let dirs = [temp_dir("figures-det1"), temp_dir("figures-det2")];
    for d in &dirs {
        write_all(&a, Some(&b), &ma, Some(&mb), d).unwrap();
    }
    let names = files(&dirs[0]);
    assert_eq!(names.len(), ALL.len());
    for name in &names {
        let x = fs::read(dirs[0].join(name)).unwrap();
        let y = fs::read(dirs[1].join(name)).unwrap();
        assert!(
            x == y,
            "{name} differs between two renders of the same data"
        );
    }
    for d in dirs {
        fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn an_unwritable_folder_is_an_error_naming_the_file() {
    let dir = temp_dir("figures-missing").join("no/such/dir");
    let a = run("x", 2.0, 10.0, 0.1);
    let err = write_all(&a, None, &metrics("x", 1.0), None, &dir).unwrap_err();
    assert!(err.contains("no/such/dir/fig04_trajectory_3d.png"), "{err}");
}

/// Renders the synthetic 180 s / 100 Hz report into `$FERROLINK_PREVIEW_DIR` and
/// prints how long it took: `FERROLINK_PREVIEW_DIR=/tmp/p cargo test --release -p
/// ferrolink-tools preview -- --ignored --nocapture`.
#[test]
#[ignore = "writes a preview for eyeballing; needs FERROLINK_PREVIEW_DIR"]
fn preview() {
    let dir = std::env::var_os("FERROLINK_PREVIEW_DIR")
        .expect("set FERROLINK_PREVIEW_DIR to the output folder");
    let dir = Path::new(&dir);
    fs::create_dir_all(dir).unwrap();
    let a = run("paper_lissajous", 180.0, 100.0, 0.05);
    let b = without_estimates(run("pid_lissajous", 180.0, 100.0, 0.3));
    let (ma, mb) = (
        metrics("paper_lissajous", 1.0),
        metrics("pid_lissajous", 2.5),
    );
    let start = std::time::Instant::now();
    let figs = write_all(&a, Some(&b), &ma, Some(&mb), dir).unwrap();
    let figures = start.elapsed();
    let page = crate::report::html::write_index(dir, &ma, Some(&mb), &figs).unwrap();
    println!(
        "{} figures in {:.2} s, page {} in {:.2} s total",
        figs.len(),
        figures.as_secs_f64(),
        page.display(),
        start.elapsed().as_secs_f64()
    );
}

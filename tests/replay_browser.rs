//! The 3D replay (src/replay.rs) in a real browser: headless Chromium loads the generated file
//! from disk; the page's readout and slider follow the time in the URL hash (clamped to the
//! trajectory); screenshots at the start and near the end are not blank and differ where the
//! frame is drawn. That test needs Chromium (Debian's chromium package) and is `#[ignore]`d in
//! the plain test run; `.ci/run` installs Chromium and runs it, and fails without it:
//!
//!     cargo test --release --test replay_browser -- --ignored

#[path = "../src/replay.rs"]
mod replay;

use replay::{ReplaySample, ReplayScene, replay_html};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Cube edge, m.
const EDGE: f64 = 0.2;
/// Trajectory length, s, and sample rate, Hz.
const DURATION: f64 = 3.0;
const RATE: f64 = 100.0;
/// Faces rolled over the trajectory: it ends balanced on an edge, 45 degrees from its start.
const FACES_ROLLED: f64 = 2.5;
/// Screenshot size, px.
const WIDTH: u32 = 800;
const HEIGHT: u32 = 600;
/// The frame's stroke colour in the page, #ff9f1c (the test finds the frame by it).
fn is_frame_pixel(p: [u8; 3]) -> bool {
    let [r, g, b] = p.map(i32::from);
    r >= 150 && r - g >= 40 && g - b >= 40
}

fn rot_y(theta: f64, v: [f64; 3]) -> [f64; 3] {
    let (s, c) = theta.sin_cos();
    [v[0] * c + v[2] * s, v[1], -v[0] * s + v[2] * c]
}

/// A cube rolling along +x over its edges, with a mass circling inside on strings to its eight
/// corners.
fn rolling_cube() -> ReplayScene {
    let h = EDGE / 2.0;
    let quarter = std::f64::consts::FRAC_PI_2;
    let vertices: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            let c = |bit: usize| if i & bit == 0 { -h } else { h };
            [c(1), c(2), c(4)]
        })
        .collect();
    let edges = (0..8usize)
        .flat_map(|a| [1, 2, 4].map(move |bit| (a, bit)))
        .filter(|&(a, bit)| a & bit == 0)
        .map(|(a, bit)| [a, a | bit])
        .collect();
    let n = (DURATION * RATE).round() as usize;
    let samples = (0..=n)
        .map(|i| {
            let t = i as f64 / RATE;
            let theta = FACES_ROLLED * quarter * t / DURATION;
            let k = (theta / quarter + 1e-9).floor();
            let phi = theta - k * quarter;
            let (s, c) = phi.sin_cos();
            // About the pivot edge (x = h + k a, z = 0): the centroid starts at (-h, h) from it.
            let position = [h + k * EDGE - h * c + h * s, 0.0, h * s + h * c];
            let (ms, mc) = (std::f64::consts::TAU * t).sin_cos();
            let m = rot_y(theta, [0.04 * mc, 0.02 * ms, 0.04 * ms]);
            ReplaySample {
                t,
                position,
                orientation: [(theta / 2.0).cos(), 0.0, (theta / 2.0).sin(), 0.0],
                mass: Some([position[0] + m[0], position[1] + m[1], position[2] + m[2]]),
                face: k as usize,
                roll_angle_rad: theta,
            }
        })
        .collect();
    ReplayScene {
        title: "cube <rolling> & \"friends\" </script>".into(),
        anchors: vertices.clone(),
        vertices,
        edges,
        mass_radius: Some(0.025),
        ground_normal: [0.0, 0.0, 1.0],
        samples,
    }
}

/// The first Chromium that answers `--version` (`$CHROMIUM` first if set).
fn find_chromium() -> Option<PathBuf> {
    let mut candidates: Vec<PathBuf> = std::env::var_os("CHROMIUM")
        .map(PathBuf::from)
        .into_iter()
        .collect();
    candidates.extend(["chromium", "chromium-browser", "/usr/bin/chromium"].map(PathBuf::from));
    candidates.into_iter().find(|c| {
        Command::new(c)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    })
}

/// What one headless run produces.
enum Output {
    /// `--dump-dom`: the serialized DOM.
    Dom,
    /// `--screenshot`: a PNG at this path.
    Screenshot(PathBuf),
}

/// Runs headless Chromium on `url` with a fresh profile in `work/name`; returns its stdout.
fn run_chromium(chromium: &Path, work: &Path, name: &str, url: &str, output: &Output) -> String {
    let profile = work.join(format!("profile-{name}"));
    let _ = std::fs::remove_dir_all(&profile);
    std::fs::create_dir_all(&profile).expect("profile dir");
    let (out_path, err_path) = (
        work.join(format!("{name}.stdout")),
        work.join(format!("{name}.stderr")),
    );
    let mut cmd = Command::new(chromium);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-extensions",
        "--disable-dev-shm-usage",
        "--no-first-run",
        "--no-default-browser-check",
        "--hide-scrollbars",
        "--mute-audio",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .arg(format!("--window-size={WIDTH},{HEIGHT}"));
    match output {
        Output::Dom => cmd.arg("--dump-dom"),
        Output::Screenshot(png) => {
            let _ = std::fs::remove_file(png);
            cmd.arg(format!("--screenshot={}", png.display()))
        }
    };
    cmd.arg(url)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).expect("stdout file"))
        .stderr(std::fs::File::create(&err_path).expect("stderr file"));
    let mut child = cmd.spawn().expect("starts chromium");
    let deadline = Instant::now() + Duration::from_secs(60);
    let status = loop {
        if let Some(s) = child.try_wait().expect("waits for chromium") {
            break s;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium ({name}) did not finish within 60 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
    assert!(
        status.success(),
        "chromium ({name}) failed: {status}\n{stderr}"
    );
    let _ = std::fs::remove_dir_all(&profile);
    std::fs::read_to_string(&out_path).unwrap_or_default()
}

/// The text after `marker` up to the next `<` or `"`.
fn after<'a>(dom: &'a str, marker: &str) -> &'a str {
    let start = dom.find(marker).unwrap_or_else(|| {
        panic!(
            "{marker:?} not in the DOM:\n{}",
            &dom[..dom.len().min(3000)]
        )
    }) + marker.len();
    let rest = &dom[start..];
    &rest[..rest.find(['<', '"']).unwrap_or(rest.len())]
}

/// An RGB image.
struct Image {
    width: u32,
    height: u32,
    pixels: Vec<[u8; 3]>,
}

fn decode_png(path: &Path) -> Image {
    let file = std::fs::File::open(path)
        .unwrap_or_else(|e| panic!("no screenshot at {}: {e}", path.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG pixels");
    let channels = match info.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => panic!("indexed PNG after expansion"),
    };
    let pixels = (0..info.height as usize)
        .flat_map(|y| {
            let row = &buf[y * info.line_size..][..info.width as usize * channels];
            row.chunks_exact(channels)
                .map(|p| {
                    if channels < 3 {
                        [p[0]; 3]
                    } else {
                        [p[0], p[1], p[2]]
                    }
                })
                .collect::<Vec<_>>()
        })
        .collect();
    Image {
        width: info.width,
        height: info.height,
        pixels,
    }
}

/// The frame mask inside the drawing area (below the overlay, above the control bar).
fn frame_mask(img: &Image) -> Vec<bool> {
    let (top, bottom) = (70, img.height as usize - 50);
    img.pixels
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let y = i / img.width as usize;
            (top..bottom).contains(&y) && is_frame_pixel(p)
        })
        .collect()
}

fn distinct_colours(img: &Image) -> usize {
    let mut c: Vec<u32> = img
        .pixels
        .iter()
        .map(|p| u32::from_be_bytes([0, p[0], p[1], p[2]]))
        .collect();
    c.sort_unstable();
    c.dedup();
    c.len()
}

/// The page is self-contained and small (no browser needed).
#[test]
fn replay_page_is_self_contained() {
    let scene = rolling_cube();
    let html = replay_html(&scene);
    // Self-contained: no network references, no external scripts or styles.
    assert!(!html.contains("http://") && !html.contains("https://"));
    assert!(!html.contains(" src=") && !html.contains("<link") && !html.contains("@import"));
    // The title's "</script>" is escaped: only the page's own two script elements close.
    assert_eq!(html.matches("</script>").count(), 2);
    assert!(
        html.len() < 100_000,
        "{} bytes for {} samples",
        html.len(),
        scene.samples.len()
    );
}

#[test]
#[ignore = "needs Chromium (apt-get install chromium): cargo test --release --test replay_browser -- --ignored"]
fn replay_plays_in_headless_chromium() {
    let scene = rolling_cube();
    let html = replay_html(&scene);
    let chromium = find_chromium().expect(
        "chromium not installed: install Debian's chromium package (apt-get install chromium)",
    );
    let work = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("replay_browser");
    std::fs::create_dir_all(&work).expect("work dir");
    let page = work.join("replay.html");
    std::fs::write(&page, &html).expect("writes the page");
    let file_url = format!("file://{}", page.display()).replace(' ', "%20");

    let t_mid = 1.5;
    let t_late = DURATION - 0.05;
    let (start_png, late_png) = (work.join("start.png"), work.join("late.png"));
    let began = Instant::now();
    let jobs = [
        ("mid", format!("#t={t_mid}"), Output::Dom),
        ("past-end", "#t=99".to_string(), Output::Dom),
        (
            "start",
            format!("#t={}", scene.samples[0].t),
            Output::Screenshot(start_png.clone()),
        ),
        (
            "late",
            format!("#t={t_late}"),
            Output::Screenshot(late_png.clone()),
        ),
    ];
    let outputs: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = jobs
            .iter()
            .map(|(name, hash, out)| {
                let (chromium, work, url) = (&chromium, &work, format!("{file_url}{hash}"));
                s.spawn(move || run_chromium(chromium, work, name, &url, out))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("chromium job"))
            .collect()
    });
    eprintln!(
        "chromium {} runs in {:.1} s",
        jobs.len(),
        began.elapsed().as_secs_f64()
    );

    // The readout and the slider follow the time in the hash.
    let dom = &outputs[0];
    assert_eq!(
        after(dom, "data-ready=\""),
        "1",
        "the page's script finished"
    );
    let mid = scene
        .samples
        .iter()
        .find(|s| (s.t - t_mid).abs() < 1e-9)
        .expect("a sample at t_mid");
    assert_eq!(after(dom, "id=\"ov-t\">"), "1.500");
    assert_eq!(after(dom, "id=\"ov-face\">"), mid.face.to_string());
    // The embedded roll angle has 5 significant digits; the readout shows 3 decimals.
    let roll: f64 = after(dom, "id=\"ov-roll\">").parse().expect("roll readout");
    assert!(
        (roll - mid.roll_angle_rad).abs() < 1.5e-3,
        "roll {roll} vs {}",
        mid.roll_angle_rad
    );
    assert_eq!(
        after(dom, "aria-valuenow=\""),
        "1.500",
        "slider at t = 1.5 s"
    );
    assert_eq!(after(dom, "aria-valuemax=\""), format!("{DURATION:.3}"));
    assert_eq!(
        after(dom, "id=\"play\" type=\"button\">"),
        "Play",
        "paused at a time from the hash"
    );
    assert!(dom.contains("cube &lt;rolling&gt; &amp; \"friends\" &lt;/script&gt;</h1>"));
    // Past the end: clamped to the last sample.
    let dom = &outputs[1];
    let end = scene.samples.last().expect("samples");
    assert_eq!(after(dom, "aria-valuenow=\""), format!("{DURATION:.3}"));
    assert_eq!(after(dom, "id=\"ov-t\">"), format!("{DURATION:.3}"));
    assert_eq!(after(dom, "id=\"ov-face\">"), end.face.to_string());

    // The screenshots: not blank, and the frame moved between them.
    let (a, b) = (decode_png(&start_png), decode_png(&late_png));
    for (img, path) in [(&a, &start_png), (&b, &late_png)] {
        assert_eq!(
            (img.width, img.height),
            (WIDTH, HEIGHT),
            "{}",
            path.display()
        );
        let colours = distinct_colours(img);
        let frame = frame_mask(img).iter().filter(|&&m| m).count();
        eprintln!(
            "{}: {colours} colours, {frame} frame pixels",
            path.display()
        );
        assert!(
            colours >= 64,
            "{} looks blank: {colours} colours",
            path.display()
        );
        assert!(
            frame >= 400,
            "{}: the frame is not drawn ({frame} px)",
            path.display()
        );
    }
    let (ma, mb) = (frame_mask(&a), frame_mask(&b));
    let union = ma.iter().zip(&mb).filter(|(x, y)| **x || **y).count();
    let changed = ma.iter().zip(&mb).filter(|(x, y)| x != y).count();
    // Pixels that changed colour inside the box where either screenshot draws the frame.
    let w = a.width as usize;
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for (i, _) in ma
        .iter()
        .zip(&mb)
        .enumerate()
        .filter(|(_, (x, y))| **x || **y)
    {
        (x0, y0, x1, y1) = (x0.min(i % w), y0.min(i / w), x1.max(i % w), y1.max(i / w));
    }
    let boxed_diff = (y0..=y1)
        .flat_map(|y| (x0..=x1).map(move |x| y * w + x))
        .filter(|&i| a.pixels[i] != b.pixels[i])
        .count();
    let box_area = (x1 - x0 + 1) * (y1 - y0 + 1);
    eprintln!(
        "frame pixels changed {changed} of {union}; frame box {}x{}, {boxed_diff} pixels differ",
        x1 - x0 + 1,
        y1 - y0 + 1
    );
    assert!(
        changed * 4 >= union,
        "the frame barely moved between t = 0 and t = {t_late}: {changed} of {union} px"
    );
    assert!(
        boxed_diff * 10 >= box_area,
        "{boxed_diff} of {box_area} px differ"
    );
}

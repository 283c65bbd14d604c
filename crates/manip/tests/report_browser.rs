//! The report page in headless Chromium (issue 8): the page loads with no console errors, the
//! slider (set through the URL hash `#frame=N`) changes the replay, and the screenshot is not
//! blank.
//!
//! Chromium is Debian's `chromium`: found at /usr/bin/chromium or on PATH, or installed with
//! `apt-get install -y chromium` when running as root (after `apt-get update` if the first try
//! fails). Where it cannot be had the tests print `SKIPPED: …` and pass. Set
//! `MANIP_SKIP_BROWSER=1` to skip them, `MANIP_NO_BROWSER_INSTALL=1` to forbid the install.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use manip::figure;
use manip::replay;
use manip::report;

mod common;

use common::{cube_corners, demo, TempDir};
use figure::{render, Plot, Series};
use replay::{ObjectKind, Replay};
use report::{Figure, Report, Section};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Longest one Chromium run may take before it is killed.
const BROWSER_TIMEOUT: Duration = Duration::from_secs(45);

fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

fn find_chromium() -> Option<PathBuf> {
    let fixed = PathBuf::from("/usr/bin/chromium");
    if fixed.is_file() {
        return Some(fixed);
    }
    on_path("chromium").or_else(|| on_path("chromium-browser"))
}

fn apt_install() -> Result<(), String> {
    let install = || {
        Command::new("apt-get")
            .args(["install", "-y", "--no-install-recommends", "chromium"])
            .env("DEBIAN_FRONTEND", "noninteractive")
            .stdin(Stdio::null())
            .output()
    };
    let first = install().map_err(|e| format!("cannot run apt-get: {e}"))?;
    if first.status.success() {
        return Ok(());
    }
    let update = Command::new("apt-get")
        .arg("update")
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot run apt-get update: {e}"))?;
    if !update.status.success() {
        return Err(format!(
            "apt-get update failed: {}",
            String::from_utf8_lossy(&update.stderr).trim()
        ));
    }
    let second = install().map_err(|e| format!("cannot run apt-get: {e}"))?;
    if second.status.success() {
        Ok(())
    } else {
        Err(format!(
            "apt-get install chromium failed: {}",
            String::from_utf8_lossy(&second.stderr).trim()
        ))
    }
}

/// Can this Chromium load a trivial page at all? (A browser that cannot start here — missing
/// libraries, no /dev/shm — is "cannot be had", not a failure of our page.)
fn probe(bin: &Path) -> Result<PathBuf, String> {
    let dir = TempDir::new("chromium-probe");
    let page = dir.0.join("probe.html");
    std::fs::write(
        &page,
        "<!DOCTYPE html><p id=\"probe\">chromium-probe-ok</p>",
    )
    .map_err(|e| e.to_string())?;
    let out = Command::new(bin)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .arg(format!(
            "--user-data-dir={}",
            dir.0.join("profile").display()
        ))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot start {}: {e}", bin.display()))?;
    if String::from_utf8_lossy(&out.stdout).contains("chromium-probe-ok") {
        Ok(bin.to_path_buf())
    } else {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err.lines().rev().take(5).collect();
        Err(format!(
            "{} cannot load a page ({}): {}",
            bin.display(),
            out.status,
            tail.join(" | ")
        ))
    }
}

/// The Chromium binary, or why the browser tests are skipped.
fn chromium() -> &'static Result<PathBuf, String> {
    static BIN: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    BIN.get_or_init(|| find_or_install().and_then(|p| probe(&p)))
}

/// Find Chromium, or install it with apt-get where allowed.
fn find_or_install() -> Result<PathBuf, String> {
    if std::env::var_os("MANIP_SKIP_BROWSER").is_some() {
        return Err("MANIP_SKIP_BROWSER is set".into());
    }
    if let Some(p) = find_chromium() {
        return Ok(p);
    }
    if std::env::var_os("MANIP_NO_BROWSER_INSTALL").is_some() {
        return Err("chromium not found and MANIP_NO_BROWSER_INSTALL is set".into());
    }
    let root = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
        .unwrap_or(false);
    if !root || on_path("apt-get").is_none() {
        return Err("chromium not found, and cannot install it (needs root and apt-get)".into());
    }
    eprintln!("report_browser: chromium not found; installing it with apt-get …");
    apt_install()?;
    find_chromium().ok_or_else(|| "apt-get installed chromium but it is not on PATH".into())
}

/// Run the test body with Chromium, or print why it is skipped.
fn with_chromium(test: &str, body: impl FnOnce(&Path)) {
    match chromium() {
        Ok(bin) => body(bin),
        Err(why) => println!("SKIPPED {test}: headless Chromium unavailable: {why}"),
    }
}

/// Output of one headless run.
struct Run {
    stdout: String,
    stderr: String,
}

fn run_chromium(bin: &Path, extra: &[String], url: &str) -> Run {
    let profile = TempDir::new("chromium-profile");
    let mut args: Vec<String> = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-extensions",
        "--enable-logging=stderr",
        "--v=0",
        "--virtual-time-budget=3000",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.push(format!("--user-data-dir={}", profile.0.display()));
    args.extend(extra.iter().cloned());
    args.push(url.to_string());
    let out_path = profile.0.join("stdout.txt");
    let err_path = profile.0.join("stderr.txt");
    let mut child = Command::new(bin)
        .args(&args)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
            assert!(status.success(), "chromium failed ({status}):\n{stderr}");
            break;
        }
        if start.elapsed() > BROWSER_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within {BROWSER_TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Run {
        stdout: std::fs::read_to_string(&out_path).unwrap(),
        stderr: std::fs::read_to_string(&err_path).unwrap(),
    }
}

/// Console messages of the page (Chromium logs each as `…:CONSOLE…] "message", source: …`).
/// The player writes nothing to the console, so every one is a failure (uncaught errors appear
/// here as "Uncaught …").
fn console_lines(stderr: &str) -> Vec<&str> {
    stderr.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

/// Write a report with one figure section above the player (or the player alone).
fn write_report(dir: &Path, replay: Replay) -> PathBuf {
    write_report_with(dir, replay, true)
}

fn write_report_with(dir: &Path, replay: Replay, with_figure: bool) -> PathBuf {
    let points: Vec<(f64, f64)> = (0..40)
        .map(|i| {
            let x = f64::from(i) * 0.2;
            (x, x.cos())
        })
        .collect();
    let report = Report {
        sections: vec![Section {
            id: "demo".into(),
            title: "A figure above the player".into(),
            text: vec!["Test page.".into()],
            figures: vec![Figure {
                file: "demo.svg".into(),
                svg: render(&Plot {
                    title: "cos".into(),
                    x_label: "x".into(),
                    y_label: "y".into(),
                    series: vec![Series::line("cos", points, 0)],
                    equal_aspect: false,
                })
                .unwrap(),
                caption: "demo".into(),
            }],
            table: None,
            results: serde_json::json!({}),
        }],
        replay: Some(replay),
    };
    let mut report = report;
    if !with_figure {
        report.sections.clear();
    }
    let out = dir.join("report");
    report.write(&out).unwrap();
    out.join("index.html")
}

fn file_url(p: &Path, hash: &str) -> String {
    format!("file://{}{hash}", p.display())
}

/// The start tag of the element with this id in a dumped DOM.
fn tag_with_id<'a>(dom: &'a str, id: &str) -> Option<&'a str> {
    let at = dom.find(&format!("id=\"{id}\""))?;
    let start = dom[..at].rfind('<')?;
    let end = at + dom[at..].find('>')?;
    Some(&dom[start..=end])
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let s = tag.find(&key)? + key.len();
    Some(&tag[s..s + tag[s..].find('"')?])
}

fn num(tag: &str, name: &str) -> f64 {
    attr(tag, name)
        .unwrap_or_else(|| panic!("no {name} in {tag}"))
        .parse()
        .unwrap()
}

fn nums(s: &str, sep: char) -> Vec<f64> {
    s.split(sep).map(|v| v.parse().unwrap()).collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs())
}

/// Load the page at `#frame=i` and check what the player drew against frame `i` of the replay.
fn check_frame(bin: &Path, page: &Path, replay: &Replay, i: usize) -> String {
    let run = run_chromium(
        bin,
        &["--dump-dom".into()],
        &file_url(page, &format!("#frame={i}")),
    );
    let console = console_lines(&run.stderr);
    assert!(console.is_empty(), "console messages: {console:#?}");
    let dom = run.stdout;
    let status = tag_with_id(&dom, "replay-status").expect("status element");
    assert_eq!(
        attr(status, "data-replay-ok"),
        Some("true"),
        "player did not run: {status}"
    );
    assert!(attr(status, "data-replay-error").is_none(), "{status}");
    let want = i.min(replay.frames.len() - 1);
    let f = &replay.frames[want];
    assert_eq!(attr(status, "data-frame"), Some(want.to_string().as_str()));
    assert!(close(num(status, "data-t"), f.t));
    let centre = nums(attr(status, "data-object").unwrap(), ',');
    for k in 0..3 {
        assert!(close(centre[k], f.object.centre[k]), "{centre:?}");
    }
    let tips: Vec<Vec<f64>> = attr(status, "data-fingertips")
        .unwrap()
        .split(';')
        .map(|s| nums(s, ','))
        .collect();
    assert_eq!(tips.len(), f.fingertips.len());
    for (got, tip) in tips.iter().zip(&f.fingertips) {
        for k in 0..3 {
            assert!(close(got[k], tip.centre[k]));
        }
    }
    // The drawing itself: the top view maps (x, y) to (x, −y), the side view (x, z) to (x, −z).
    for (view, v) in [("replay-top", 1), ("replay-side", 2)] {
        for (a, arm) in f.arms.iter().enumerate() {
            let tag = tag_with_id(&dom, &format!("{view}-arm-{a}")).expect("arm polyline");
            let pts: Vec<Vec<f64>> = attr(tag, "points")
                .unwrap()
                .split_whitespace()
                .map(|p| nums(p, ','))
                .collect();
            assert_eq!(pts.len(), arm.len());
            for (p, q) in pts.iter().zip(arm) {
                assert!(close(p[0], q[0]) && close(p[1], -q[v]), "{view} arm {a}");
            }
        }
        for (k, tip) in f.fingertips.iter().enumerate() {
            let tag = tag_with_id(&dom, &format!("{view}-tip-{k}")).expect("fingertip");
            assert!(close(num(tag, "cx"), tip.centre[0]));
            assert!(close(num(tag, "cy"), -tip.centre[v]));
            assert!(close(num(tag, "r"), tip.radius));
        }
        let obj = tag_with_id(&dom, &format!("{view}-object")).expect("object");
        match f.object.kind {
            ObjectKind::Ball => {
                assert!(close(num(obj, "cx"), f.object.centre[0]));
                assert!(close(num(obj, "cy"), -f.object.centre[v]));
                assert!(close(num(obj, "r"), f.object.size));
                // The rotation marker sits at the end of the body x axis.
                let m = tag_with_id(&dom, &format!("{view}-marker")).expect("marker");
                let x_axis = [
                    f.object.rotation[0][0],
                    f.object.rotation[1][0],
                    f.object.rotation[2][0],
                ];
                let s = f.object.size;
                assert!(close(num(m, "cx"), f.object.centre[0] + s * x_axis[0]));
                assert!(close(num(m, "cy"), -(f.object.centre[v] + s * x_axis[v])));
            }
            ObjectKind::Cube => {
                let d = attr(obj, "d").unwrap();
                assert_eq!(d.matches('M').count(), 12, "12 edges");
                let corners = cube_corners(&f.object);
                let view_start = dom.find(&format!("id=\"{view}\"")).unwrap();
                let view_dom = &dom[view_start..];
                for (k, c) in corners.iter().enumerate() {
                    let at = view_dom.find(&format!("data-corner=\"{k}\"")).unwrap();
                    let s = view_dom[..at].rfind('<').unwrap();
                    let e = at + view_dom[at..].find('>').unwrap();
                    let tag = &view_dom[s..=e];
                    assert!(close(num(tag, "cx"), c[0]), "corner {k}");
                    assert!(close(num(tag, "cy"), -c[v]), "corner {k}");
                }
            }
        }
    }
    status.to_string()
}

#[test]
fn the_slider_changes_the_replay_and_the_page_logs_no_errors() {
    with_chromium("the_slider_changes_the_replay", |bin| {
        let dir = TempDir::new("browser-dom");
        let replay = demo(ObjectKind::Ball);
        let page = write_report(&dir.0, replay.clone());
        let a = check_frame(bin, &page, &replay, 0);
        let b = check_frame(bin, &page, &replay, 30);
        assert_ne!(a, b, "frames 0 and 30 drew the same");
        // Out of range: the last frame.
        check_frame(bin, &page, &replay, 999);
        // The cube's corners.
        let cube = demo(ObjectKind::Cube);
        let dir = TempDir::new("browser-cube");
        let page = write_report(&dir.0, cube.clone());
        check_frame(bin, &page, &cube, 17);
    });
}

#[test]
fn play_advances_the_frames() {
    with_chromium("play_advances_the_frames", |bin| {
        let dir = TempDir::new("browser-play");
        let replay = demo(ObjectKind::Ball);
        let page = write_report(&dir.0, replay.clone());
        // 3 s of virtual time at the player's speed (the 4 s run plays in 5 s) reach about
        // frame 24; the player stops at the last frame.
        let run = run_chromium(
            bin,
            &["--dump-dom".into()],
            &file_url(&page, "#frame=2&play"),
        );
        assert!(console_lines(&run.stderr).is_empty());
        let status = tag_with_id(&run.stdout, "replay-status").unwrap();
        assert_eq!(attr(status, "data-replay-ok"), Some("true"), "{status}");
        let frame: usize = attr(status, "data-frame").unwrap().parse().unwrap();
        println!("after 3 s of virtual time playing from frame 2: frame {frame}");
        assert!(
            (18..=30).contains(&frame),
            "playing did not advance as timed: {status}"
        );
        let button = tag_with_id(&run.stdout, "replay-play").unwrap();
        let end = run.stdout.find(button).unwrap() + button.len();
        let label = &run.stdout[end..end + run.stdout[end..].find('<').unwrap()];
        if frame < replay.frames.len() - 1 {
            assert_eq!(label, "Pause");
        } else {
            assert_eq!(label, "Play");
        }
    });
}

#[test]
fn a_broken_replay_shows_in_the_status_and_the_console() {
    // Guards the checks above: a page whose script fails must be caught by them.
    with_chromium("a_broken_replay_shows", |bin| {
        let dir = TempDir::new("browser-broken");
        let page = write_report(&dir.0, demo(ObjectKind::Ball));
        let html = std::fs::read_to_string(&page).unwrap();
        // Make the embedded data unparsable.
        let broken = html.replacen("id=\"replay-data\">{", "id=\"replay-data\">{broken", 1);
        assert_ne!(broken, html);
        std::fs::write(&page, broken).unwrap();
        let run = run_chromium(bin, &["--dump-dom".into()], &file_url(&page, ""));
        let status = tag_with_id(&run.stdout, "replay-status").unwrap();
        assert_eq!(attr(status, "data-replay-ok"), Some("false"), "{status}");
        assert!(attr(status, "data-replay-error").is_some(), "{status}");
        assert!(
            !console_lines(&run.stderr).is_empty(),
            "the uncaught error should reach the console log"
        );
    });
}

/// Take a 1200 × 900 screenshot of the player alone at `#frame=20` and check it is not
/// blank: enough non-white pixels, enough saturated ones (arms, fingertips, axes), and arm 0's
/// blue. The PNG is kept at target/tmp/replay-screenshot-{tag}.png for a person to look at.
fn check_screenshot(bin: &Path, tag: &str, replay: Replay) {
    let dir = TempDir::new("browser-shot");
    // The player alone, so that every coloured pixel is the replay's.
    let page = write_report_with(&dir.0, replay, false);
    let shot =
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("replay-screenshot-{tag}.png"));
    let _ = std::fs::remove_file(&shot);
    let run = run_chromium(
        bin,
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1200,900".into(),
            "--hide-scrollbars".into(),
        ],
        &file_url(&page, "#frame=20"),
    );
    let console = console_lines(&run.stderr);
    assert!(console.is_empty(), "console messages: {console:#?}");
    let decoder = png::Decoder::new(std::fs::File::open(&shot).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1200, 900));
    let channels = info.color_type.samples();
    assert!(
        channels >= 3,
        "colour PNG expected, got {:?}",
        info.color_type
    );
    let px: Vec<[u8; 3]> = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let total = px.len();
    let non_white = px.iter().filter(|p| p.iter().any(|&v| v < 240)).count();
    // Saturated pixels: the arms, fingertips and axes, not text or grid.
    let colourful = px
        .iter()
        .filter(|p| {
            let (lo, hi) = (p.iter().min().unwrap(), p.iter().max().unwrap());
            hi - lo > 80
        })
        .count();
    // Arm 0's blue (#1f77b4), give or take antialiasing.
    let blue = px
        .iter()
        .filter(|p| {
            (i32::from(p[0]) - 31).abs() < 40
                && (i32::from(p[1]) - 119).abs() < 40
                && (i32::from(p[2]) - 180).abs() < 40
        })
        .count();
    println!(
        "screenshot {}: {total} px, {non_white} not white, {colourful} colourful, {blue} arm-0 blue",
        shot.display()
    );
    assert!(non_white * 100 > total * 2, "page nearly blank");
    assert!(
        colourful > 2000,
        "replay not drawn ({colourful} colourful px)"
    );
    assert!(blue > 200, "arm 0 not drawn ({blue} px)");
}

#[test]
fn the_screenshot_is_not_blank() {
    with_chromium("the_screenshot_is_not_blank", |bin| {
        check_screenshot(bin, "ball", demo(ObjectKind::Ball));
        check_screenshot(bin, "cube", demo(ObjectKind::Cube));
    });
}

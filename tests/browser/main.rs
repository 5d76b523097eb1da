//! The report page checked in a real browser: headless Chromium, driven over the
//! DevTools protocol ([`cdp`]), loads a page and this suite requires that
//! - no console error is logged and no exception escapes (`Runtime`, `Log`);
//! - no request fails (`Network.loadingFailed`, an HTTP status of 400 or more);
//! - every `<figure>` holds an `<svg>` or `<img>`, each rendered larger than zero
//!   (an `<img>` also decoded);
//! - every in-page link (`href="#…"`) names an element of the page;
//! - the page is no wider than the 1280-px window;
//!
//! and writes a full-page screenshot. Each failure is shown able to fail on a page
//! broken on purpose.
//!
//! Chromium is found at `$QUADSPEC_CHROMIUM`, else as `chromium`, `chromium-browser`,
//! `google-chrome` on the `PATH`. Without one, each test prints a line saying it was
//! skipped and passes, unless `QUADSPEC_REQUIRE_BROWSER=1` (set by `.ci/run`), which
//! makes it fail. `QUADSPEC_REPORT=<dir>` also checks `<dir>/index.html`, the real
//! report written by `quadspec audit`, and writes `<dir>/screenshot.png`.

mod cdp;

use cdp::Browser;
use serde_json::{Value, json};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Duration;

/// Window width, CSS px.
const WIDTH: u32 = 1280;
/// Tallest screenshot taken: beyond that, Chromium's texture limit can blank the image.
const MAX_SHOT_HEIGHT: f64 = 16_000.0;

/// One browser at a time: the machine has two cores, and every test starts its own.
static BROWSER_LOCK: Mutex<()> = Mutex::new(());

/// What the browser saw.
#[derive(Debug, Default)]
struct Findings {
    console_errors: Vec<String>,
    failed_requests: Vec<String>,
    bad_figures: Vec<String>,
    broken_links: Vec<String>,
    /// Figures found, in-page links found.
    figures: usize,
    links: usize,
    /// The page's size in CSS px.
    width: f64,
    height: f64,
    /// Where the screenshot went, and whether the page was taller than it.
    screenshot: PathBuf,
    cut: bool,
}

impl Findings {
    fn problems(&self) -> Vec<String> {
        let mut p = Vec::new();
        let mut add = |what: &str, v: &[String]| p.extend(v.iter().map(|s| format!("{what}: {s}")));
        add("console error", &self.console_errors);
        add("failed request", &self.failed_requests);
        add("figure", &self.bad_figures);
        add("broken in-page link", &self.broken_links);
        if self.width > f64::from(WIDTH) + 0.5 {
            p.push(format!(
                "page is {} px wide, wider than the {WIDTH}-px window",
                self.width
            ));
        }
        p
    }
}

fn find_browser() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("QUADSPEC_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ]
    .iter()
    .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
    .find(|p| p.is_file())
}

/// The browser, or `None` after one line saying the tests are skipped; a panic when
/// `QUADSPEC_REQUIRE_BROWSER` is set.
fn browser_or_skip(test: &str) -> Option<PathBuf> {
    let found = find_browser();
    if found.is_none() {
        let required =
            std::env::var("QUADSPEC_REQUIRE_BROWSER").is_ok_and(|v| !v.is_empty() && v != "0");
        assert!(
            !required,
            "QUADSPEC_REQUIRE_BROWSER is set but no Chromium was found (install it: apt-get install chromium; or set QUADSPEC_CHROMIUM)"
        );
        // Straight to the terminal, past the test harness's output capture.
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED browser test {test}: no Chromium found (apt-get install chromium, or set QUADSPEC_CHROMIUM; QUADSPEC_REQUIRE_BROWSER=1 makes this fail)"
        );
    }
    found
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadspec-browser-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn file_url(path: &Path) -> String {
    let abs = std::fs::canonicalize(path).expect("page exists");
    let mut url = String::from("file://");
    for b in abs.to_string_lossy().bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                url.push(b as char)
            }
            _ => url.push_str(&format!("%{b:02X}")),
        }
    }
    url
}

/// What the page itself reports: figures, links, size.
const PAGE_CHECK: &str = r##"(() => {
  const bad = [];
  const figures = [...document.querySelectorAll('figure')];
  figures.forEach((f, i) => {
    const name = f.id ? '#' + f.id : 'figure ' + (i + 1);
    const media = [...f.querySelectorAll('svg, img')].filter(m => !m.parentElement.closest('svg'));
    if (media.length === 0) { bad.push(name + ': no <svg> or <img>'); return; }
    for (const m of media) {
      const r = m.getBoundingClientRect();
      if (!(r.width > 0 && r.height > 0)) bad.push(name + ': <' + m.tagName.toLowerCase() + '> rendered ' + r.width + ' × ' + r.height + ' px');
      else if (m.tagName === 'IMG' && !(m.complete && m.naturalWidth > 0)) bad.push(name + ': <img> ' + m.getAttribute('src') + ' did not load');
    }
  });
  const links = [...document.querySelectorAll('a[href^="#"]')];
  const broken = [];
  for (const a of links) {
    const href = a.getAttribute('href');
    let id = href.slice(1);
    try { id = decodeURIComponent(id); } catch (e) {}
    if (id === '' || !(document.getElementById(id) || document.getElementsByName(id).length)) broken.push(href + ' ("' + a.textContent.trim().slice(0, 60) + '")');
  }
  const d = document.documentElement;
  return { bad, broken, figures: figures.length, links: links.length,
           width: Math.max(d.scrollWidth, document.body ? document.body.scrollWidth : 0),
           height: Math.max(d.scrollHeight, document.body ? document.body.scrollHeight : 0) };
})()"##;

fn text_of(v: &Value) -> String {
    v.as_str().map_or_else(|| v.to_string(), str::to_string)
}

/// Loads `page` in `exe` and reports what it saw; the screenshot goes to `shot`.
fn check_page(exe: &Path, page: &Path, shot: &Path) -> Findings {
    let _one = BROWSER_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let work = scratch(&format!(
        "run-{}",
        shot.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    ));
    let mut b = Browser::launch(exe, &work).expect("Chromium starts");
    let target = b
        .call(None, "Target.createTarget", json!({ "url": "about:blank" }))
        .expect("a tab");
    let attached = b
        .call(
            None,
            "Target.attachToTarget",
            json!({ "targetId": target["targetId"], "flatten": true }),
        )
        .expect("attached");
    let session = attached["sessionId"]
        .as_str()
        .expect("a session id")
        .to_string();
    let s = Some(session.as_str());
    for domain in [
        "Page.enable",
        "Runtime.enable",
        "Log.enable",
        "Network.enable",
    ] {
        b.call(s, domain, json!({})).expect(domain);
    }
    b.call(
        s,
        "Emulation.setDeviceMetricsOverride",
        json!({ "width": WIDTH, "height": 900, "deviceScaleFactor": 1, "mobile": false }),
    )
    .expect("window size");
    let nav = b
        .call(s, "Page.navigate", json!({ "url": file_url(page) }))
        .expect("navigates");
    let mut f = Findings::default();
    if let Some(e) = nav.get("errorText").and_then(Value::as_str) {
        f.failed_requests.push(format!("{}: {e}", page.display()));
    }
    b.wait_event("Page.loadEventFired", Duration::from_secs(120))
        .expect("the page loads");
    // Messages logged just after load (a timer, a late image).
    b.drain(Duration::from_millis(500)).expect("events");
    let mut urls = std::collections::HashMap::new();
    for e in b
        .events
        .iter()
        .filter(|e| e["sessionId"] == session.as_str())
    {
        let p = &e["params"];
        match e["method"].as_str().unwrap_or("") {
            "Runtime.consoleAPICalled"
                if matches!(p["type"].as_str(), Some("error" | "assert")) =>
            {
                let args: Vec<String> = p["args"]
                    .as_array()
                    .map(|a| {
                        a.iter()
                            .map(|x| text_of(x.get("value").unwrap_or(&x["description"])))
                            .collect()
                    })
                    .unwrap_or_default();
                f.console_errors.push(args.join(" "));
            }
            "Runtime.exceptionThrown" => {
                let d = &p["exceptionDetails"];
                f.console_errors.push(text_of(
                    d["exception"].get("description").unwrap_or(&d["text"]),
                ));
            }
            // Resource failures are logged here too: they count as failed requests.
            "Log.entryAdded"
                if p["entry"]["level"] == "error" && p["entry"]["source"] != "network" =>
            {
                f.console_errors.push(text_of(&p["entry"]["text"]));
            }
            "Network.requestWillBeSent" => {
                urls.insert(text_of(&p["requestId"]), text_of(&p["request"]["url"]));
            }
            "Network.loadingFailed" => {
                let url = urls
                    .get(&text_of(&p["requestId"]))
                    .cloned()
                    .unwrap_or_default();
                f.failed_requests
                    .push(format!("{url}: {}", text_of(&p["errorText"])));
            }
            "Network.responseReceived"
                if p["response"]["status"].as_f64().is_some_and(|s| s >= 400.0) =>
            {
                f.failed_requests.push(format!(
                    "{}: HTTP {}",
                    text_of(&p["response"]["url"]),
                    p["response"]["status"]
                ));
            }
            _ => {}
        }
    }
    let r = b
        .call(
            s,
            "Runtime.evaluate",
            json!({ "expression": PAGE_CHECK, "returnByValue": true }),
        )
        .expect("page check runs");
    let v = &r["result"]["value"];
    assert!(v.is_object(), "page check returned {r}");
    let strings = |k: &str| -> Vec<String> {
        v[k].as_array()
            .map(|a| a.iter().map(text_of).collect())
            .unwrap_or_default()
    };
    f.bad_figures = strings("bad");
    f.broken_links = strings("broken");
    f.figures = v["figures"].as_u64().unwrap_or(0) as usize;
    f.links = v["links"].as_u64().unwrap_or(0) as usize;
    f.width = v["width"].as_f64().unwrap_or(0.0);
    f.height = v["height"].as_f64().unwrap_or(0.0);
    let height = f.height.clamp(1.0, MAX_SHOT_HEIGHT);
    f.cut = f.height > MAX_SHOT_HEIGHT;
    let png = b
        .call(
            s,
            "Page.captureScreenshot",
            json!({ "format": "png", "captureBeyondViewport": true,
                    "clip": { "x": 0, "y": 0, "width": WIDTH, "height": height, "scale": 1 } }),
        )
        .expect("screenshot");
    let bytes = cdp::base64_decode(png["data"].as_str().unwrap_or("")).expect("base64 PNG");
    std::fs::write(shot, bytes).expect("screenshot written");
    if f.cut {
        let _ = writeln!(
            std::io::stderr(),
            "NOTE {}: the screenshot shows the first {MAX_SHOT_HEIGHT} px of a {}-px page",
            shot.display(),
            f.height
        );
    }
    f.screenshot = shot.to_path_buf();
    let _ = b.call(
        None,
        "Target.closeTarget",
        json!({ "targetId": target["targetId"] }),
    );
    drop(b);
    let _ = std::fs::remove_dir_all(&work);
    f
}

fn assert_png(path: &Path) {
    let bytes = std::fs::read(path).expect("screenshot readable");
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 1000,
        "{} is not a PNG",
        path.display()
    );
}

/// Writes `body` as a page in a fresh folder; returns the page and the screenshot path.
fn page(name: &str, body: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(name);
    let html = format!(
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>{name}</title><link rel=\"icon\" href=\"data:,\"></head><body>{body}</body></html>"
    );
    let p = dir.join("index.html");
    std::fs::write(&p, html).expect("page written");
    (p, dir.join("screenshot.png"))
}

const GOOD_FIGURE: &str = r##"<figure id="f1"><svg width="200" height="100" viewBox="0 0 200 100" xmlns="http://www.w3.org/2000/svg"><rect width="200" height="100" fill="#07b"/></svg><figcaption>A figure.</figcaption></figure>"##;

#[test]
fn quick_audit_page_passes() {
    let Some(exe) = browser_or_skip("quick_audit_page_passes") else {
        return;
    };
    let dir = scratch("quick-audit");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quadspec"))
        .args(["audit", "--quick", "--out"])
        .arg(&dir)
        .output()
        .expect("quadspec runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let f = check_page(&exe, &dir.join("index.html"), &dir.join("screenshot.png"));
    assert!(f.problems().is_empty(), "{:#?}", f.problems());
    let d = check_page(
        &exe,
        &dir.join("details.html"),
        &dir.join("screenshot-details.png"),
    );
    assert!(d.problems().is_empty(), "{:#?}", d.problems());
    // Every SVG written beside the pages is inlined in the second page, which shows
    // every figure; the first shows a few of them.
    let svgs = std::fs::read_dir(dir.join("figures"))
        .expect("figures")
        .count();
    assert!(
        svgs > 0 && d.figures == svgs && f.figures > 0 && f.figures < svgs,
        "{} and {} figures on the pages, {svgs} files",
        f.figures,
        d.figures
    );
    assert!(f.links > 0, "no in-page link: {f:?}");
    assert_png(&f.screenshot);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The real report, when `QUADSPEC_REPORT` names its folder (`.ci/run` writes it
/// with `quadspec audit` first): the screenshot goes beside it.
#[test]
fn real_report_page_passes() {
    let Some(exe) = browser_or_skip("real_report_page_passes") else {
        return;
    };
    let Some(dir) = std::env::var_os("QUADSPEC_REPORT").map(PathBuf::from) else {
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED browser test real_report_page_passes: QUADSPEC_REPORT is not set (QUADSPEC_REPORT=report checks report/index.html)"
        );
        return;
    };
    let f = check_page(&exe, &dir.join("index.html"), &dir.join("screenshot.png"));
    assert!(f.problems().is_empty(), "{:#?}", f.problems());
    assert!(f.figures > 0 && f.links > 0, "{f:?}");
    assert_png(&f.screenshot);
    let d = check_page(
        &exe,
        &dir.join("details.html"),
        &dir.join("screenshot-details.png"),
    );
    assert!(d.problems().is_empty(), "{:#?}", d.problems());
    assert!(d.figures > 0 && d.links > 0, "{d:?}");
    // The first page's markdown, folded text included, stays within 60 000 characters.
    let md = std::fs::read_to_string(dir.join("audit.md")).expect("audit.md readable");
    assert!(
        md.chars().count() <= 60_000,
        "audit.md has {} characters",
        md.chars().count()
    );
}

#[test]
fn clean_page_passes() {
    let Some(exe) = browser_or_skip("clean_page_passes") else {
        return;
    };
    let (p, shot) = page(
        "clean",
        &format!(
            r##"<h1 id="top">Clean</h1><a href="#f1">to the figure</a>{GOOD_FIGURE}<a href="#top">up</a>"##
        ),
    );
    let f = check_page(&exe, &p, &shot);
    assert!(f.problems().is_empty(), "{:#?}", f.problems());
    assert_eq!((f.figures, f.links), (1, 2));
    assert!(!f.cut);
    assert_png(&shot);
}

#[test]
fn broken_link_is_found() {
    let Some(exe) = browser_or_skip("broken_link_is_found") else {
        return;
    };
    let (p, shot) = page(
        "broken-link",
        &format!(r##"<a href="#nowhere">lost</a><a href="#f1">ok</a>{GOOD_FIGURE}"##),
    );
    let f = check_page(&exe, &p, &shot);
    assert_eq!(f.broken_links.len(), 1, "{f:#?}");
    assert!(f.broken_links[0].starts_with("#nowhere"), "{f:#?}");
    assert!(
        f.console_errors.is_empty() && f.failed_requests.is_empty() && f.bad_figures.is_empty(),
        "{f:#?}"
    );
}

#[test]
fn missing_and_empty_figures_are_found() {
    let Some(exe) = browser_or_skip("missing_and_empty_figures_are_found") else {
        return;
    };
    let (p, shot) = page(
        "bad-figures",
        r#"<figure id="gone"><figcaption>no image at all</figcaption></figure>
           <figure id="zero"><svg width="0" height="0" xmlns="http://www.w3.org/2000/svg"></svg></figure>
           <figure id="hidden"><svg width="100" height="50" style="display:none" xmlns="http://www.w3.org/2000/svg"></svg></figure>"#,
    );
    let f = check_page(&exe, &p, &shot);
    assert_eq!(f.bad_figures.len(), 3, "{f:#?}");
    for id in ["#gone", "#zero", "#hidden"] {
        assert!(
            f.bad_figures.iter().any(|b| b.starts_with(id)),
            "{id}: {f:#?}"
        );
    }
    assert!(
        f.console_errors.is_empty() && f.failed_requests.is_empty() && f.broken_links.is_empty(),
        "{f:#?}"
    );
}

/// A figure whose image file is missing fails twice: the request, and the figure.
#[test]
fn missing_figure_file_is_found() {
    let Some(exe) = browser_or_skip("missing_figure_file_is_found") else {
        return;
    };
    let (p, shot) = page(
        "missing-file",
        r#"<figure id="lost"><img src="figures/missing.svg" alt="a lost figure" width="300" height="100"></figure>"#,
    );
    let f = check_page(&exe, &p, &shot);
    assert!(
        f.bad_figures
            .iter()
            .any(|b| b.starts_with("#lost") && b.contains("did not load")),
        "{f:#?}"
    );
    assert!(
        f.failed_requests.iter().any(|r| r.contains("missing.svg")),
        "{f:#?}"
    );
}

#[test]
fn console_errors_are_found() {
    let Some(exe) = browser_or_skip("console_errors_are_found") else {
        return;
    };
    let (p, shot) = page(
        "console",
        r#"<script>console.error("something broke"); setTimeout(() => { throw new Error("late failure"); }, 10);</script>"#,
    );
    let f = check_page(&exe, &p, &shot);
    assert!(
        f.console_errors
            .iter()
            .any(|e| e.contains("something broke")),
        "{f:#?}"
    );
    assert!(
        f.console_errors.iter().any(|e| e.contains("late failure")),
        "{f:#?}"
    );
    assert!(
        f.failed_requests.is_empty() && f.bad_figures.is_empty() && f.broken_links.is_empty(),
        "{f:#?}"
    );
}

#[test]
fn failed_request_is_found() {
    let Some(exe) = browser_or_skip("failed_request_is_found") else {
        return;
    };
    let (p, shot) = page(
        "request",
        r#"<link rel="stylesheet" href="style/missing.css"><p>text</p>"#,
    );
    let f = check_page(&exe, &p, &shot);
    assert!(
        f.failed_requests.iter().any(|r| r.contains("missing.css")),
        "{f:#?}"
    );
    assert!(
        f.console_errors.is_empty() && f.bad_figures.is_empty() && f.broken_links.is_empty(),
        "{f:#?}"
    );
}

#[test]
fn page_wider_than_the_window_is_found() {
    let Some(exe) = browser_or_skip("page_wider_than_the_window_is_found") else {
        return;
    };
    let (p, shot) = page(
        "wide",
        r#"<div style="width:2000px">a table that does not fit</div>"#,
    );
    let f = check_page(&exe, &p, &shot);
    assert!(
        f.problems().iter().any(|x| x.contains("wider than")),
        "{f:#?}"
    );
}

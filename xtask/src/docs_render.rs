//! `cargo xtask docs --render`: the built book opened in headless Chromium, as a reader's
//! browser shows it.
//!
//! After `cargo xtask docs` has built the site into `target/docs/`, each page of [`PAGES`] is
//! loaded from a local web server (Python's `http.server` on 127.0.0.1) inside a small check
//! page, which waits for every image and reports those that did not load (a zero natural
//! width) and the KaTeX errors (`.katex-error`: maths the build could not render); Chromium's
//! `--dump-dom` prints the report. Each page is also saved as a screenshot under
//! `target/docs-render/`. Debian's `chromium` package is installed with `apt-get` when
//! `/usr/bin/chromium` is missing (the flags are those a closed network needs: no background
//! networking, component updates or sync).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The pages checked: the widest equations (the r–z page), the most figures (verification),
/// and the gallery's pictures and animations.
pub const PAGES: [&str; 3] = ["axisymmetric.html", "verification.html", "gallery.html"];

/// The check page: loads `?page=` in a frame, waits for its images, writes the report.
const CHECK_PAGE: &str = r#"<!doctype html>
<html><body><pre id="result">pending</pre>
<iframe id="f" style="width:1280px;height:2000px"></iframe>
<script>
const page = new URLSearchParams(location.search).get('page');
const f = document.getElementById('f');
f.onload = () => {
  const d = f.contentDocument;
  const imgs = Array.from(d.images);
  const done = imgs.map(i => i.complete ? Promise.resolve() : new Promise(r => { i.onload = r; i.onerror = r; }));
  Promise.all(done).then(() => {
    const out = ['images ' + imgs.length, 'katex ' + d.querySelectorAll('.katex').length,
                 'katex-errors ' + d.querySelectorAll('.katex-error').length];
    imgs.filter(i => i.naturalWidth === 0).forEach(i => out.push('missing ' + i.getAttribute('src')));
    document.getElementById('result').textContent = out.join('\n');
  });
};
f.src = page;
</script></body></html>
"#;

/// What the check page reported for one page.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Report {
    /// Images on the page.
    pub images: usize,
    /// Rendered formulas.
    pub katex: usize,
    /// KaTeX errors.
    pub katex_errors: usize,
    /// The `src` of each image that did not load.
    pub missing: Vec<String>,
}

/// Parses the check page's report out of Chromium's dumped DOM.
pub fn parse(dom: &str) -> Option<Report> {
    let start = dom.find("<pre id=\"result\">")? + "<pre id=\"result\">".len();
    let body = &dom[start..start + dom[start..].find("</pre>")?];
    if body.trim() == "pending" {
        return None;
    }
    let mut r = Report::default();
    for line in body.lines() {
        let (key, value) = line.split_once(' ')?;
        match key {
            "images" => r.images = value.parse().ok()?,
            "katex" => r.katex = value.parse().ok()?,
            "katex-errors" => r.katex_errors = value.parse().ok()?,
            "missing" => r.missing.push(value.to_string()),
            _ => return None,
        }
    }
    Some(r)
}

/// Renders the built site's pages; Ok(false) on a missing image or a KaTeX error.
pub fn run(root: &Path) -> Result<bool, String> {
    let site = root.join("target/docs");
    if !site.join("index.html").is_file() {
        return Err(format!("{} has no built book (run `cargo xtask docs`)", site.display()));
    }
    let chromium = chromium()?;
    std::fs::write(site.join("render-check.html"), CHECK_PAGE).map_err(|e| e.to_string())?;
    let shots = root.join("target/docs-render");
    std::fs::create_dir_all(&shots).map_err(|e| e.to_string())?;
    let port =
        std::net::TcpListener::bind("127.0.0.1:0").and_then(|l| l.local_addr()).map_err(|e| e.to_string())?.port();
    let server = Server(
        Command::new("python3")
            .args(["-m", "http.server", &port.to_string(), "--bind", "127.0.0.1", "--directory"])
            .arg(&site)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("python3 -m http.server: {e}"))?,
    );
    let started = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        if started.elapsed() > Duration::from_secs(20) {
            return Err("the local web server did not start".into());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let mut ok = true;
    for page in PAGES {
        let url = format!("http://127.0.0.1:{port}/render-check.html?page={page}");
        let out = browse(&chromium, &shots, &["--virtual-time-budget=20000", "--dump-dom", &url])?;
        let report = parse(&out).ok_or_else(|| format!("{page}: no report in the dumped page"))?;
        let shot = shots.join(page.replace(".html", ".png"));
        let arg = format!("--screenshot={}", shot.display());
        browse(
            &chromium,
            &shots,
            &[
                "--window-size=1280,4000",
                "--virtual-time-budget=20000",
                &arg,
                &format!("http://127.0.0.1:{port}/{page}"),
            ],
        )?;
        let bad = report.katex_errors > 0 || !report.missing.is_empty() || report.images == 0 && page == "gallery.html";
        println!(
            "docs render: {page}: {} images, {} formulas, {} KaTeX errors{}; screenshot {}",
            report.images,
            report.katex,
            report.katex_errors,
            report.missing.iter().map(|m| format!(", missing {m}")).collect::<String>(),
            shot.display()
        );
        ok &= !bad;
    }
    drop(server);
    Ok(ok)
}

/// Stops the web server when dropped (also on an early return).
struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// One headless Chromium run with `args`; its standard output.
fn browse(chromium: &Path, scratch: &Path, args: &[&str]) -> Result<String, String> {
    let profile = scratch.join("profile");
    let _ = std::fs::remove_dir_all(&profile);
    let out = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .output()
        .map_err(|e| format!("{}: {e}", chromium.display()))?;
    if !out.status.success() {
        return Err(format!("chromium {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr)));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Debian's Chromium, installed when missing.
fn chromium() -> Result<PathBuf, String> {
    let path = PathBuf::from("/usr/bin/chromium");
    if path.is_file() {
        return Ok(path);
    }
    println!("installing Debian's chromium (apt-get)");
    let apt = |args: &[&str]| Command::new("apt-get").args(args).status().is_ok_and(|s| s.success());
    let installed = apt(&["update", "-qq"]) && apt(&["install", "-y", "-qq", "chromium"]) && path.is_file();
    if !installed {
        return Err("could not install chromium (apt-get install chromium, as root)".into());
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_reads_counts_and_missing_images() {
        let dom = "<html><pre id=\"result\">images 3\nkatex 10\nkatex-errors 1\nmissing figures/a.png</pre></html>";
        let r = parse(dom).unwrap();
        assert_eq!(r, Report { images: 3, katex: 10, katex_errors: 1, missing: vec!["figures/a.png".into()] });
        assert_eq!(parse("<pre id=\"result\">pending</pre>"), None);
        assert_eq!(parse("<html></html>"), None);
    }
}

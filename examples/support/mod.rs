//! Helpers shared by the examples: a tiny SVG plotter and a command-line parser.
//! (Examples only: the library itself neither plots nor parses arguments.)
#![allow(dead_code)]

pub mod cfd_axes;

use std::collections::HashMap;
use std::fmt::Write as _;

/// Runs an example's body: an error is printed with its `Display` form (not `Debug`) and
/// the process exits with status 1.
pub fn exit_on_error(result: Result<(), Box<dyn std::error::Error>>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// Parsed `--key value` / `--flag` arguments.
pub struct Args {
    values: HashMap<String, String>,
}

impl Args {
    /// Parses `std::env::args()`, printing `help` and exiting on `--help`. Every `--name`
    /// that `help` mentions is an option; any other is refused (exit code 2), so that a typo
    /// such as `--flight 10` does not silently run the default.
    pub fn parse(help: &str) -> Self {
        let known: Vec<&str> = help
            .split(|c: char| !(c.is_ascii_alphanumeric() || c == '-' || c == '_'))
            .filter_map(|t| t.strip_prefix("--"))
            .filter(|t| !t.is_empty())
            .collect();
        let mut values = HashMap::new();
        let mut it = std::env::args().skip(1).peekable();
        while let Some(a) = it.next() {
            if a == "--help" || a == "-h" {
                println!("{help}");
                std::process::exit(0);
            }
            let Some(key) = a.strip_prefix("--") else {
                eprintln!("unexpected argument `{a}`\n\n{help}");
                std::process::exit(2);
            };
            if !known.contains(&key) {
                eprintln!("error: unknown option `--{key}` (see --help)\n\n{help}");
                std::process::exit(2);
            }
            let v = match it.peek() {
                Some(n) if !n.starts_with("--") => it.next().unwrap(),
                _ => "true".into(),
            };
            values.insert(key.to_string(), v);
        }
        Self { values }
    }
    /// Value of `--key`, parsed, or `default`.
    pub fn get<T: std::str::FromStr>(&self, key: &str, default: T) -> T {
        match self.values.get(key) {
            None => default,
            Some(v) => v.parse().unwrap_or_else(|_| {
                eprintln!("cannot parse --{key} `{v}`");
                std::process::exit(2)
            }),
        }
    }
    /// Optional value of `--key`.
    pub fn opt<T: std::str::FromStr>(&self, key: &str) -> Option<T> {
        self.values.get(key).map(|v| {
            v.parse().unwrap_or_else(|_| {
                eprintln!("cannot parse --{key} `{v}`");
                std::process::exit(2)
            })
        })
    }
    /// Raw string of `--key`.
    pub fn raw(&self, key: &str) -> Option<&str> {
        self.values.get(key).map(String::as_str)
    }
    /// Comma-separated list of numbers, or `default`.
    pub fn list(&self, key: &str, default: &[f64]) -> Vec<f64> {
        match self.values.get(key) {
            None => default.to_vec(),
            Some(v) => v
                .split(',')
                .map(|s| {
                    s.trim().parse().unwrap_or_else(|_| {
                        eprintln!("cannot parse --{key} `{v}`");
                        std::process::exit(2)
                    })
                })
                .collect(),
        }
    }
}

/// A minimal SVG chart with linear axes.
pub struct Chart {
    w: f64,
    h: f64,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    body: String,
    title: String,
    xlabel: String,
    ylabel: String,
}

const M: (f64, f64, f64, f64) = (60.0, 20.0, 40.0, 50.0); // left, right, top, bottom

impl Chart {
    /// Chart of `w × h` pixels showing x ∈ [x0, x1], y ∈ [y0, y1].
    pub fn new(title: &str, xlabel: &str, ylabel: &str, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Self {
        Self {
            w: 640.0,
            h: 420.0,
            x0,
            x1,
            y0,
            y1,
            body: String::new(),
            title: title.into(),
            xlabel: xlabel.into(),
            ylabel: ylabel.into(),
        }
    }
    fn px(&self, x: f64) -> f64 {
        M.0 + (x - self.x0) / (self.x1 - self.x0) * (self.w - M.0 - M.1)
    }
    fn py(&self, y: f64) -> f64 {
        self.h - M.3 - (y - self.y0) / (self.y1 - self.y0) * (self.h - M.2 - M.3)
    }
    /// Dots.
    pub fn scatter(&mut self, pts: &[(f64, f64)], color: &str, r: f64) {
        for &(x, y) in pts {
            if x.is_finite() && y.is_finite() {
                let _ = write!(
                    self.body,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="{r}" fill="{color}" fill-opacity="0.55"/>"#,
                    self.px(x),
                    self.py(y)
                );
            }
        }
    }
    /// A polyline.
    pub fn line(&mut self, pts: &[(f64, f64)], color: &str, width: f64) {
        let d: Vec<String> = pts
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .map(|&(x, y)| format!("{:.1},{:.1}", self.px(x), self.py(y)))
            .collect();
        let _ = write!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="{width}"/>"#,
            d.join(" ")
        );
    }
    /// Histogram bars of `counts` over equal bins from `lo` to `hi`, scaled as a density.
    pub fn histogram(&mut self, lo: f64, hi: f64, counts: &[usize], color: &str) {
        let n: usize = counts.iter().sum();
        let bw = (hi - lo) / counts.len() as f64;
        for (k, &c) in counts.iter().enumerate() {
            let dens = c as f64 / (n as f64 * bw);
            let (xa, xb) = (self.px(lo + k as f64 * bw), self.px(lo + (k + 1) as f64 * bw));
            let (ya, yb) = (self.py(dens), self.py(0.0));
            let _ = write!(
                self.body,
                r#"<rect x="{xa:.1}" y="{ya:.1}" width="{:.1}" height="{:.1}" fill="{color}" fill-opacity="0.5" stroke="white"/>"#,
                xb - xa,
                yb - ya
            );
        }
    }
    /// An axis-aligned rectangle outline in data coordinates.
    pub fn rect(&mut self, (xa, ya): (f64, f64), (xb, yb): (f64, f64), color: &str) {
        let (l, r) = (self.px(xa.min(xb)), self.px(xa.max(xb)));
        let (t, b) = (self.py(ya.max(yb)), self.py(ya.min(yb)));
        let _ = write!(
            self.body,
            r#"<rect x="{l:.1}" y="{t:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="{color}" stroke-width="1.5"/>"#,
            r - l,
            b - t
        );
    }
    /// A polygon outline in data coordinates.
    pub fn polygon(&mut self, pts: &[(f64, f64)], color: &str) {
        let d: Vec<String> = pts
            .iter()
            .map(|&(x, y)| format!("{:.1},{:.1}", self.px(x), self.py(y)))
            .collect();
        let _ = write!(
            self.body,
            r#"<polygon points="{}" fill="none" stroke="{color}" stroke-width="1.5"/>"#,
            d.join(" ")
        );
    }
    /// A legend entry (row k).
    pub fn legend(&mut self, k: usize, color: &str, text: &str) {
        let (x, y) = (self.w - M.1 - 200.0, M.2 + 16.0 + 18.0 * k as f64);
        let _ = write!(
            self.body,
            r#"<rect x="{x}" y="{}" width="12" height="12" fill="{color}"/><text x="{}" y="{}" font-size="12">{}</text>"#,
            y - 10.0,
            x + 18.0,
            y,
            esc(text)
        );
    }
    /// The finished SVG document.
    pub fn finish(&self) -> String {
        let mut s = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>"#,
            self.w, self.h
        );
        let (l, r, t, b) = (M.0, self.w - M.1, M.2, self.h - M.3);
        let _ = write!(
            s,
            r#"<rect x="{l}" y="{t}" width="{}" height="{}" fill="none" stroke="black"/>"#,
            r - l,
            b - t
        );
        for k in 0..=5 {
            let fx = self.x0 + (self.x1 - self.x0) * k as f64 / 5.0;
            let fy = self.y0 + (self.y1 - self.y0) * k as f64 / 5.0;
            let _ = write!(
                s,
                r#"<text x="{:.1}" y="{}" font-size="11" text-anchor="middle">{}</text>"#,
                self.px(fx),
                b + 16.0,
                tick(fx)
            );
            let _ = write!(
                s,
                r#"<text x="{}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"#,
                l - 6.0,
                self.py(fy) + 4.0,
                tick(fy)
            );
            let _ = write!(
                s,
                r##"<line x1="{l}" x2="{r}" y1="{:.1}" y2="{:.1}" stroke="#ddd"/>"##,
                self.py(fy),
                self.py(fy)
            );
        }
        let _ = write!(
            s,
            r#"<text x="{}" y="22" font-size="14" text-anchor="middle">{}</text>"#,
            self.w / 2.0,
            esc(&self.title)
        );
        let _ = write!(
            s,
            r#"<text x="{}" y="{}" font-size="12" text-anchor="middle">{}</text>"#,
            (l + r) / 2.0,
            self.h - 12.0,
            esc(&self.xlabel)
        );
        let _ = write!(
            s,
            r#"<text x="16" y="{}" font-size="12" text-anchor="middle" transform="rotate(-90 16 {})">{}</text>"#,
            (t + b) / 2.0,
            (t + b) / 2.0,
            esc(&self.ylabel)
        );
        s.push_str(&self.body);
        s.push_str("</svg>\n");
        s
    }
}

fn tick(v: f64) -> String {
    if v.abs() >= 100.0 || v == v.round() {
        format!("{v:.0}")
    } else {
        format!("{v:.2}")
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Histogram counts of `x` over `bins` equal bins in [lo, hi].
pub fn bin_counts(x: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<usize> {
    let mut c = vec![0; bins];
    for &v in x {
        if v >= lo && v <= hi {
            let k = (((v - lo) / (hi - lo)) * bins as f64) as usize;
            c[k.min(bins - 1)] += 1;
        }
    }
    c
}

/// Padded range of the data.
pub fn range_of(x: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in x.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let d = (hi - lo).max(1e-9) * pad;
    (lo - d, hi + d)
}

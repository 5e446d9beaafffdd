//! Line charts as standalone SVG: average per-task cost over a sequence, one line per policy
//! (the paper's Fig. 4/5, right).

use std::fmt::Write;

/// One line of a chart.
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// CSS colour.
    pub colour: &'a str,
    /// y value at x = 1, 2, ...
    pub values: Vec<f64>,
}

/// An SVG chart of `series` against task position, titled `title`, y axis `y_label`.
pub fn line_chart(title: &str, y_label: &str, series: &[Series<'_>]) -> String {
    let (w, h) = (640.0, 360.0);
    let (left, right, top, bottom) = (64.0, 150.0, 36.0, 48.0);
    let n = series.iter().map(|s| s.values.len()).max().unwrap_or(0).max(2);
    let y_max = series.iter().flat_map(|s| s.values.iter().copied()).fold(0.0f64, f64::max);
    let y_top = nice_ceiling(y_max.max(1.0));
    let x = |i: usize| left + (w - left - right) * (i as f64) / ((n - 1) as f64);
    let y = |v: f64| top + (h - top - bottom) * (1.0 - v / y_top);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{}" y="20" text-anchor="middle" font-size="14">{}</text>"#,
        w / 2.0,
        escape(title)
    );
    for k in 0..=4 {
        let v = y_top * k as f64 / 4.0;
        let _ = writeln!(
            out,
            r##"<line x1="{left}" x2="{}" y1="{y:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
            w - right,
            left - 6.0,
            y(v) + 4.0,
            tick(v),
            y = y(v)
        );
    }
    let step = (n / 10).max(1);
    for i in (0..n).step_by(step) {
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"#,
            x(i),
            h - bottom + 16.0,
            i + 1
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle">task in the sequence</text>"#,
        left + (w - left - right) / 2.0,
        h - 10.0
    );
    let _ = writeln!(
        out,
        r#"<text transform="translate(16 {}) rotate(-90)" text-anchor="middle">{}</text>"#,
        top + (h - top - bottom) / 2.0,
        escape(y_label)
    );
    for (k, s) in series.iter().enumerate() {
        let points: Vec<String> =
            s.values.iter().enumerate().map(|(i, &v)| format!("{:.1},{:.1}", x(i), y(v))).collect();
        let _ = writeln!(
            out,
            r#"<polyline fill="none" stroke="{}" stroke-width="2" points="{}"/>"#,
            s.colour,
            points.join(" ")
        );
        let ly = top + 16.0 + 20.0 * k as f64;
        let _ = writeln!(
            out,
            r#"<line x1="{}" x2="{}" y1="{ly}" y2="{ly}" stroke="{}" stroke-width="3"/><text x="{}" y="{}">{}</text>"#,
            w - right + 12.0,
            w - right + 36.0,
            s.colour,
            w - right + 42.0,
            ly + 4.0,
            escape(s.label)
        );
    }
    out.push_str("</svg>\n");
    out
}

/// An axis label: whole numbers as such, others with one decimal (12.5, not 12).
fn tick(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// The smallest of 1, 2, 2.5, 5 x 10^k at or above `v`.
fn nice_ceiling(v: f64) -> f64 {
    let p = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * p).find(|&c| c >= v).unwrap_or(10.0 * p)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chart_has_one_line_per_series_and_scales_to_the_data() {
        let svg = line_chart(
            "t",
            "cost [s]",
            &[
                Series { label: "myopic", colour: "red", values: vec![10.0, 30.0, 20.0] },
                Series { label: "courteous", colour: "blue", values: vec![5.0, 15.0, 12.0] },
            ],
        );
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert!(svg.contains(">myopic<") && svg.contains(">courteous<"));
        assert_eq!(nice_ceiling(30.0), 50.0);
        assert_eq!(nice_ceiling(20.0), 20.0);
        assert_eq!(nice_ceiling(0.7), 1.0);
        assert_eq!((tick(12.5), tick(25.0)), ("12.5".to_string(), "25".to_string()));
    }
}

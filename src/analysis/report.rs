//! Presentation of [`LayoutReport`]s: the JSON object keyed by the thesis' symbols, and the
//! side-by-side text tables laid out like Tables 3.3-3.5 (layouts as rows), optionally with the
//! thesis' printed row under each tabulated layout.

use super::thesis::ThesisComparison;
use super::{FuelIndex, LayoutReport, Summary};
use serde::ser::{Serialize, SerializeMap, Serializer};
use serde_json::{json, Value};
use std::fmt::Write;

/// How the volume is estimated (reported as `I_v_method`).
pub const VOLUME_METHOD: &str =
    "unbiased Monte-Carlo estimate V_ball(m) * mean(d_i^m) from the radial distances of LP 3.12";

fn summary_entries(prefix: &str, summary: Option<&Summary>, out: &mut Vec<(String, Value)>) {
    let field = |f: fn(&Summary) -> f64| summary.map_or(Value::Null, |s| json!(f(s)));
    for (name, getter) in [
        ("min", (|s: &Summary| s.min) as fn(&Summary) -> f64),
        ("max", |s| s.max),
        ("avg", |s| s.avg),
        ("std", |s| s.std),
        ("avg_se", |s| s.avg_se),
        ("std_se", |s| s.std_se),
    ] {
        out.push((format!("{prefix}_{name}"), field(getter)));
    }
}

fn fuel_entries(prefix: &str, index: Option<&FuelIndex>, out: &mut Vec<(String, Value)>) {
    summary_entries(prefix, index.and_then(|f| f.fuel.as_ref()), out);
    let count = |f: fn(&FuelIndex) -> usize| index.map_or(Value::Null, |i| json!(f(i)));
    out.push((format!("{prefix}_outside"), count(|i| i.outside)));
    out.push((format!("{prefix}_samples"), count(|i| i.samples)));
    out.push((format!("{prefix}_lp_failures"), count(|i| i.lp_failures)));
    out.push((
        format!("{prefix}_radius"),
        index.map_or(Value::Null, |i| json!(i.radius)),
    ));
}

impl LayoutReport {
    /// `(symbol, value)` pairs in print order: the thesis' symbols first, then the extras.
    pub fn entries(&self) -> Vec<(String, Value)> {
        let mut out: Vec<(String, Value)> = Vec::new();
        let mut push = |key: &str, value: Value| out.push((key.to_string(), value));
        let m = &self.manipulability;
        push("I_c", json!(self.closure.index));
        push("I_m", json!(m.index));
        push("I_m_f", json!(m.force));
        push("I_m_tau", json!(m.torque));
        push("I_b_Tmax", json!(self.bounds.max));
        push("I_b_Tmin", json!(self.bounds.min));
        let d = self.capability.distances.as_ref();
        summary_entries("I_d", d, &mut out);
        let mut push = |key: &str, value: Value| out.push((key.to_string(), value));
        push("I_T_min", json!(self.capability.weakest_wrench));
        push("I_T_max", json!(self.capability.strongest_wrench));
        push("I_v", json!(self.capability.volume));
        push("I_v_se", json!(self.capability.volume_se));
        push("I_v_method", json!(VOLUME_METHOD));
        fuel_entries("I_f1", self.fuel_sphere.as_ref(), &mut out);
        fuel_entries("I_f2", self.fuel_forces.as_ref(), &mut out);
        fuel_entries("I_f3", self.fuel_torques.as_ref(), &mut out);
        let r = self.redundancy.as_ref();
        let mut push = |key: &str, value: Value| out.push((key.to_string(), value));
        push("I_r", json!(r.map(|r| r.level)));
        push(
            "I_r_failing_combinations",
            json!(r.map(|r| r.failing_combinations)),
        );
        push("I_r_combinations", json!(r.map(|r| r.combinations)));
        push("I_d_min_exact", json!(self.exact.inradius));
        push("I_d_max_exact", json!(self.exact.circumradius));
        push("I_v_exact", json!(self.exact.volume));
        push("I_f1_min_exact", json!(self.exact_fuel_sphere_min));
        push("rank", json!(self.closure.rank));
        push(
            "positively_spanning",
            json!(self.closure.positively_spanning),
        );
        push("span_margins", json!(self.closure.span_margins));
        push("singular_values", json!(m.singular_values));
        push("axis_singular_values", json!(m.axis_singular_values));
        push("n_thrusters", json!(self.n_thrusters));
        push("axes", json!(self.axis_names()));
        push("u_max", json!(self.options.u_max));
        push("samples", json!(self.options.samples));
        push("seed", json!(self.options.seed));
        push("force_weight", json!(self.options.force_weight));
        push("torque_weight", json!(self.options.torque_weight));
        push("backend", json!(self.options.backend.name()));
        push(
            "lp_failures",
            json!(
                self.closure.lp_failures
                    + self.bounds.lp_failures
                    + self.capability.lp_failures
                    + [&self.fuel_sphere, &self.fuel_forces, &self.fuel_torques]
                        .iter()
                        .filter_map(|f| f.as_ref().map(|f| f.lp_failures))
                        .sum::<usize>()
            ),
        );
        out
    }

    /// The value of one symbol.
    pub fn value(&self, symbol: &str) -> Option<Value> {
        self.entries()
            .into_iter()
            .find(|(k, _)| k == symbol)
            .map(|(_, v)| v)
    }

    /// The number behind `symbol` (None for null, vectors or unknown symbols).
    pub fn number(&self, symbol: &str) -> Option<f64> {
        self.value(symbol).and_then(|v| v.as_f64())
    }

    /// Thrusts (or the fuel radius) below 1 N: the distances, wrenches and fuel indices scale
    /// with them, so the tables print small non-zero values in e-notation instead of the 2 fixed
    /// decimals that would show `u_max = 1e-9` N as a row of 0.00.
    fn small_units(&self) -> bool {
        self.options.u_max.min(self.options.radius()) < 1.0
    }
}

impl Serialize for LayoutReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let entries = self.entries();
        let mut map = serializer.serialize_map(Some(entries.len()))?;
        for (key, value) in &entries {
            map.serialize_entry(key, value)?;
        }
        map.end()
    }
}

/// The JSON keys of `reports`: the layout names, the second and later use of a name suffixed
/// `#2`, `#3`, ... (a repeated key would leave all but one report to a JSON reader).
pub fn json_keys(reports: &[LayoutReport]) -> Vec<String> {
    unique_names(reports.iter().map(|r| r.layout.as_str()))
}

/// `names` with the second and later use of a name suffixed `#2`, `#3`, ... (the JSON keys,
/// and the names the plots of `tmf analyze` are written under).
pub fn unique_names<'a>(names: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let mut keys: Vec<String> = Vec::new();
    for name in names {
        let mut key = name.to_string();
        let mut occurrence = 1;
        while keys.contains(&key) {
            occurrence += 1;
            key = format!("{name}#{occurrence}");
        }
        keys.push(key);
    }
    keys
}

/// The JSON document of `tmf analyze --json`: one object per layout, keyed by layout name
/// (made unique by [`json_keys`]).
pub fn to_json(reports: &[LayoutReport]) -> String {
    let mut text = String::from("{\n");
    let keys = json_keys(reports);
    for (i, (report, key)) in reports.iter().zip(&keys).enumerate() {
        let body = serde_json::to_string_pretty(report).expect("reports always serialize");
        let indented = body.replace('\n', "\n  ");
        let name = serde_json::to_string(key).expect("strings serialize");
        let comma = if i + 1 < reports.len() { "," } else { "" };
        let _ = writeln!(text, "  {name}: {indented}{comma}");
    }
    text.push('}');
    text.push('\n');
    text
}

/// Formats a table value the way the thesis prints it: 2 decimals, scientific above 1e5,
/// 4 decimals for I_r, "n/a" for null.
pub fn format_value(symbol: &str, value: Option<&Value>) -> String {
    match value.and_then(|v| v.as_f64()) {
        None => "n/a".to_string(),
        Some(x) if symbol == "I_r" => fixed(x, 4),
        Some(x) if x.abs() >= 1e5 => format!("{x:.3e}"),
        Some(x) => fixed(x, 2),
    }
}

/// `x` with `decimals` decimals; a value that rounds to zero prints as `0.00`, never `-0.00`.
pub fn fixed(x: f64, decimals: usize) -> String {
    let text = format!("{x:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// Columns of the three thesis parts plus an extra part for the exact references and counts.
const PARTS: [(&str, &[&str]); 4] = [
    (
        "Part 1 (as Table 3.3)",
        &[
            "I_c", "I_m", "I_m_f", "I_m_tau", "I_d_min", "I_d_max", "I_d_avg", "I_d_std", "I_v",
        ],
    ),
    (
        "Part 2 (as Table 3.4)",
        &[
            "I_f1_min", "I_f1_max", "I_f1_avg", "I_f1_std", "I_f2_min", "I_f2_max", "I_f2_avg",
            "I_f2_std",
        ],
    ),
    (
        "Part 3 (as Table 3.5)",
        &["I_f3_min", "I_f3_max", "I_f3_avg", "I_f3_std", "I_r"],
    ),
    (
        "Part 4 (exact references and sampling)",
        &[
            "I_d_min_exact",
            "I_d_max_exact",
            "I_v_exact",
            "I_v_se",
            "I_f1_min_exact",
            "I_f1_outside",
            "I_f2_outside",
            "I_f3_outside",
            "lp_failures",
        ],
    ),
];

/// The side-by-side tables; with `with_thesis`, the thesis' printed row follows each layout it
/// tabulates.
pub fn tables(reports: &[LayoutReport], with_thesis: bool) -> String {
    let mut text = String::new();
    let name_width = reports
        .iter()
        .map(|r| r.layout.len() + 2)
        .chain([10])
        .max()
        .unwrap_or(10);
    for (title, symbols) in PARTS {
        let width = symbols
            .iter()
            .map(|s| s.len().max(10) + 1)
            .collect::<Vec<_>>();
        let _ = writeln!(text, "{title}");
        let _ = write!(text, "{:<name_width$}", "layout");
        for (s, w) in symbols.iter().zip(&width) {
            let _ = write!(text, "{s:>w$}");
        }
        text.push('\n');
        for report in reports {
            let entries = report.entries();
            let lookup = |s: &str| entries.iter().find(|(k, _)| k == s).map(|(_, v)| v);
            let small = report.small_units();
            let _ = write!(text, "{:<name_width$}", report.layout);
            for (s, w) in symbols.iter().zip(&width) {
                let cell = if s.ends_with("_outside") || *s == "lp_failures" {
                    lookup(s)
                        .and_then(|v| v.as_u64())
                        .map_or("n/a".into(), |v| v.to_string())
                } else {
                    match lookup(s).and_then(|v| v.as_f64()) {
                        Some(x) if small && x != 0.0 && x.abs() < 0.005 => format!("{x:.3e}"),
                        _ => format_value(s, lookup(s)),
                    }
                };
                let _ = write!(text, "{cell:>w$}");
            }
            text.push('\n');
            let thesis_row = with_thesis
                .then(|| report.thesis.row())
                .flatten()
                .filter(|row| symbols.iter().any(|s| row.printed(s).is_some()));
            if let (true, ThesisComparison::Differs { row, reason }) = (with_thesis, &report.thesis)
            {
                if symbols.iter().any(|s| row.printed(s).is_some()) {
                    let _ = writeln!(text, "  thesis: not comparable, {reason}");
                }
            }
            if let Some(row) = thesis_row {
                let _ = write!(text, "{:<name_width$}", "  thesis");
                for (s, w) in symbols.iter().zip(&width) {
                    let cell = row.printed(s).unwrap_or("");
                    let _ = write!(text, "{cell:>w$}");
                }
                text.push('\n');
            }
        }
        text.push('\n');
    }
    for report in reports {
        if let Some(failures) = report.number("lp_failures").filter(|&f| f > 0.0) {
            let fuel = |f: &Option<FuelIndex>| f.as_ref().map_or(0, |f| f.lp_failures);
            let fallback = match report.options.backend {
                super::LpBackend::Clarabel => "",
                _ => " and its clarabel fallback",
            };
            let _ = writeln!(
                text,
                "warning: {}: {failures} LP solve(s) failed numerically in the {} backend{fallback} \
                 and are left out of the results above (I_d samples {}, I_f1/I_f2/I_f3 samples \
                 {}/{}/{}, wrench bounds {}, closure {})\n",
                report.layout,
                report.options.backend,
                report.capability.lp_failures,
                fuel(&report.fuel_sphere),
                fuel(&report.fuel_forces),
                fuel(&report.fuel_torques),
                report.bounds.lp_failures,
                report.closure.lp_failures,
            );
        }
    }
    text.push_str(&vectors(reports));
    text
}

/// The 6-vector measures (eqs. 3.10, 3.14), one block per layout.
fn vectors(reports: &[LayoutReport]) -> String {
    let mut text = String::from("Wrench bounds (eq. 3.10) and extreme wrenches (eq. 3.14)\n");
    for report in reports {
        let entries = report.entries();
        let small = report.small_units();
        let _ = writeln!(
            text,
            "{} (axes {}):",
            report.layout,
            report.axis_names().join(" ")
        );
        for key in ["I_b_Tmax", "I_b_Tmin", "I_T_min", "I_T_max"] {
            if let Some((_, v)) = entries.iter().find(|(k, _)| k == key) {
                let _ = writeln!(text, "  {key:<9}{}", vector_cells(v, small));
            }
        }
    }
    text
}

/// The cells of a wrench vector: 2 decimals in 8 columns, or with [`LayoutReport::small_units`]
/// e-notation in 10; `n/a` for a missing entry or vector.
fn vector_cells(v: &Value, small: bool) -> String {
    let Some(a) = v.as_array() else {
        return "n/a".into();
    };
    a.iter()
        .map(|x| match (x.as_f64(), small) {
            (Some(x), true) => format!("{:10.3e}", x + 0.0),
            (Some(x), false) => format!("{:8.2}", x + 0.0),
            (None, true) => "n/a".into(),
            (None, false) => format!("{:>8}", "n/a"),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

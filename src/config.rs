//! Thruster layouts: the JSON description of a thruster cluster and its validation.
//!
//! A layout lists `n` thrusters. Each one is given either by its position and the unit direction
//! of the force it exerts on the body (the opposite of its plume), by its position and the
//! azimuth/elevation angles of that direction (thesis eq. 2.1), or by a raw 6-D wrench column
//! (for abstract layouts such as the 1-D pair `line2` of chapter 4). Positions and directions are
//! in the geometry frame G; the optional `frame` gives the rotation `R_G^B` (geometry to body) and
//! the body origin `p_B^G` seen from G, from which `geometry` builds the adjoint of eq. 2.4.
//!
//! Built-in layouts (`ref24`, `cube8`, ...) are shipped as JSON files in `layouts/` and compiled
//! into the binary, so a name works everywhere a file path does.

use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// Names of the six wrench components, in the order used everywhere (force first, eq. 2.3).
pub const WRENCH_AXES: [&str; 6] = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"];

/// Tolerance on the norm of a direction vector and on the orthonormality of a rotation.
const UNIT_TOLERANCE: f64 = 1e-6;

/// Largest magnitude of a coordinate of a thruster position, the body origin and the centre of
/// mass \[m\] (the same bound as the run-time centre of mass of the CLI and the FMU), and of an
/// entry of a raw `column` (per newton of thrust). Beyond it,
/// torque arms dwarf the unit forces and the rank test of the allocation matrix fails with a
/// misleading message, or the adjoint overflows.
pub const MAX_LENGTH: f64 = 1e6;

/// Errors found while reading or validating a layout. Each names the thruster and the field.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    #[error("cannot read layout file '{path}': {message}")]
    Io { path: String, message: String },
    #[error("layout JSON is malformed: {0}")]
    Json(String),
    #[error("unknown layout '{0}': not a built-in name ({builtins}) and not a readable file", builtins = BUILTIN_NAMES.join(", "))]
    UnknownLayout(String),
    #[error("layout has no thrusters")]
    NoThrusters,
    #[error("thruster '{thruster}': field '{field}' is missing ({hint})")]
    MissingField {
        thruster: String,
        field: &'static str,
        hint: &'static str,
    },
    #[error("thruster '{thruster}': fields {fields} cannot be combined")]
    ConflictingFields {
        thruster: String,
        fields: &'static str,
    },
    #[error("thruster '{thruster}': field '{field}' is not finite")]
    NotFinite {
        thruster: String,
        field: &'static str,
    },
    #[error("thruster '{thruster}': {field} = {value:e} m is out of range: positions must be within {max:e} m of the geometry origin per coordinate", max = MAX_LENGTH)]
    PositionOutOfRange {
        thruster: String,
        field: &'static str,
        value: f64,
    },
    #[error("thruster '{thruster}': column[{index}] = {value:e} is out of range: the entries of a raw column must be within {max:e} (newtons and newton-metres per newton of thrust, as a position within {max:e} m gives)", max = MAX_LENGTH)]
    ColumnOutOfRange {
        thruster: String,
        index: usize,
        value: f64,
    },
    #[error("thruster '{thruster}': direction has norm {norm}, it must be a unit vector (norm within {tolerance:e} of 1){}", normalised_hint(direction, *norm), tolerance = UNIT_TOLERANCE)]
    NonUnitDirection {
        thruster: String,
        norm: f64,
        direction: [f64; 3],
    },
    #[error("thruster '{thruster}': {field} = {value} is out of range {range}")]
    AngleOutOfRange {
        thruster: String,
        field: &'static str,
        value: f64,
        range: &'static str,
    },
    #[error("thruster '{thruster}': column is zero, the thruster exerts no wrench")]
    ZeroColumn { thruster: String },
    #[error("thruster name '{0}' is used twice")]
    DuplicateName(String),
    #[error("thruster #{index}: name is empty")]
    EmptyName { index: usize },
    #[error("{what} '{shown}': {reason} (names go into the FMU's modelDescription.xml and messages: use printable characters)", shown = name.escape_debug().to_string())]
    BadName {
        what: &'static str,
        name: String,
        reason: String,
    },
    /// A frame field (`frame.rotation`, `frame.body_origin`) or the top-level `center_of_mass`;
    /// `field` is the key path as written in the layout file.
    #[error("{field}: {message}")]
    BadFrame {
        field: &'static str,
        message: String,
    },
    #[error("axes: unknown or repeated wrench axis '{0}' (use Fx, Fy, Fz, Tx, Ty, Tz)")]
    BadAxis(String),
    #[error("axes is an empty list: give at least one of Fx, Fy, Fz, Tx, Ty, Tz, or leave 'axes' out to control all six")]
    NoAxes,
    #[error("B matrix has rank {rank} over the controlled axes {axes:?}, it needs rank {needed}; the layout cannot produce every wrench")]
    RankDeficient {
        rank: usize,
        needed: usize,
        axes: Vec<String>,
    },
}

/// One thruster as written in a layout file. Exactly one of `direction`,
/// `azimuth_deg`/`elevation_deg` or `column` describes its action.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrusterSpec {
    pub name: String,
    /// Position in the geometry frame \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<[f64; 3]>,
    /// Unit direction of the force on the body (opposite to the plume), geometry frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 3]>,
    /// Azimuth chi of the force direction in degrees (eq. 2.1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub azimuth_deg: Option<f64>,
    /// Elevation gamma of the force direction in degrees (eq. 2.1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elevation_deg: Option<f64>,
    /// Raw wrench column [Fx, Fy, Fz, Tx, Ty, Tz] per newton of thrust, geometry frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column: Option<[f64; 6]>,
}

/// Body frame relative to the geometry frame (eq. 2.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameSpec {
    /// `R_G^B`: maps geometry-frame vectors to body-frame vectors (row-major 3x3).
    #[serde(default = "identity3")]
    pub rotation: [[f64; 3]; 3],
    /// `p_B^G`: the body-frame origin expressed in the geometry frame \[m\].
    #[serde(default)]
    pub body_origin: [f64; 3],
}

fn identity3() -> [[f64; 3]; 3] {
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
}

impl Default for FrameSpec {
    fn default() -> Self {
        FrameSpec {
            rotation: identity3(),
            body_origin: [0.0; 3],
        }
    }
}

/// A thruster layout file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layout {
    pub name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// Controlled wrench axes (default: all six). `line2` controls only `Fx`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axes: Option<Vec<String>>,
    /// Centre of mass in the body frame \[m\]; when given, torques are taken about it instead of
    /// the body origin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center_of_mass: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<FrameSpec>,
    pub thrusters: Vec<ThrusterSpec>,
}

/// Names of the layouts compiled into the crate.
pub const BUILTIN_NAMES: [&str; 9] = [
    "ref24", "cube8", "cube8b", "pyth12", "cube16", "cube16b", "cube24", "cube24b", "line2",
];

fn builtin_json(name: &str) -> Option<&'static str> {
    Some(match name {
        "ref24" => include_str!("../layouts/ref24.json"),
        "line2" => include_str!("../layouts/line2.json"),
        "cube8" => include_str!("../layouts/cube8.json"),
        "cube8b" => include_str!("../layouts/cube8b.json"),
        "pyth12" => include_str!("../layouts/pyth12.json"),
        "cube16" => include_str!("../layouts/cube16.json"),
        "cube16b" => include_str!("../layouts/cube16b.json"),
        "cube24" => include_str!("../layouts/cube24.json"),
        "cube24b" => include_str!("../layouts/cube24b.json"),
        _ => return None,
    })
}

impl Layout {
    /// Parses a layout from JSON text (no validation beyond the schema).
    pub fn from_json(text: &str) -> Result<Layout, ConfigError> {
        serde_json::from_str(text).map_err(|e| ConfigError::Json(e.to_string()))
    }

    /// A built-in layout by name, if there is one.
    pub fn builtin(name: &str) -> Option<Layout> {
        builtin_json(name)
            .map(|text| Layout::from_json(text).expect("built-in layouts are valid JSON"))
    }

    /// Resolves `NAME|FILE` as the CLI and the FMU accept it: a built-in name first, then a path.
    pub fn load(name_or_path: &str) -> Result<Layout, ConfigError> {
        if let Some(layout) = Layout::builtin(name_or_path) {
            return Ok(layout);
        }
        let path = Path::new(name_or_path);
        if !path.exists() {
            return Err(ConfigError::UnknownLayout(name_or_path.to_string()));
        }
        if path.is_dir() {
            return Err(ConfigError::Io {
                path: name_or_path.to_string(),
                message: "is a directory, expected a layout JSON file".into(),
            });
        }
        let bytes = std::fs::read(path).map_err(|e| ConfigError::Io {
            path: name_or_path.to_string(),
            message: e.to_string(),
        })?;
        let text = layout_text(&bytes).map_err(|message| ConfigError::Io {
            path: name_or_path.to_string(),
            message,
        })?;
        Layout::from_json(text)
    }

    /// Number of thrusters.
    pub fn len(&self) -> usize {
        self.thrusters.len()
    }

    /// True when the layout lists no thruster.
    pub fn is_empty(&self) -> bool {
        self.thrusters.is_empty()
    }

    /// Indices (0..6) of the controlled wrench axes, validated.
    pub fn controlled_axes(&self) -> Result<Vec<usize>, ConfigError> {
        let Some(names) = &self.axes else {
            return Ok((0..6).collect());
        };
        let mut axes = Vec::with_capacity(names.len());
        for name in names {
            let index = WRENCH_AXES
                .iter()
                .position(|a| a.eq_ignore_ascii_case(name))
                .ok_or_else(|| ConfigError::BadAxis(name.clone()))?;
            if axes.contains(&index) {
                return Err(ConfigError::BadAxis(name.clone()));
            }
            axes.push(index);
        }
        if axes.is_empty() {
            return Err(ConfigError::NoAxes);
        }
        axes.sort_unstable();
        Ok(axes)
    }

    /// The validated frame (identity and zero offset when absent).
    pub fn frame_or_default(&self) -> Result<FrameSpec, ConfigError> {
        let frame = self.frame.clone().unwrap_or_default();
        validate_rotation(&frame.rotation)?;
        check_length("frame.body_origin", &frame.body_origin)?;
        if let Some(com) = self.center_of_mass {
            check_length("center_of_mass", &com)?;
        }
        Ok(frame)
    }

    /// Wrench columns in the geometry frame (eqs. 2.1-2.3), after validating every thruster.
    pub fn columns(&self) -> Result<Vec<[f64; 6]>, ConfigError> {
        if self.thrusters.is_empty() {
            return Err(ConfigError::NoThrusters);
        }
        check_text("layout name", &self.name, false)?;
        check_text("layout description", &self.description, true)?;
        let mut seen = std::collections::HashSet::new();
        let mut columns = Vec::with_capacity(self.thrusters.len());
        for (index, spec) in self.thrusters.iter().enumerate() {
            if spec.name.trim().is_empty() {
                return Err(ConfigError::EmptyName { index });
            }
            check_text("thruster", &spec.name, false)?;
            if !seen.insert(spec.name.as_str()) {
                return Err(ConfigError::DuplicateName(spec.name.clone()));
            }
            columns.push(spec.column()?);
        }
        Ok(columns)
    }

    /// Serializes the layout as pretty JSON (what `tmf fmu` ships in `resources/`).
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("layouts always serialize")
    }
}

impl ThrusterSpec {
    /// The wrench column of this thruster per newton, geometry frame.
    pub fn column(&self) -> Result<[f64; 6], ConfigError> {
        let name = || self.name.clone();
        let has_angles = self.azimuth_deg.is_some() || self.elevation_deg.is_some();
        if let Some(column) = self.column {
            if self.direction.is_some() || has_angles || self.position.is_some() {
                return Err(ConfigError::ConflictingFields {
                    thruster: name(),
                    fields: "'column' and 'position'/'direction'/'azimuth_deg'/'elevation_deg'",
                });
            }
            check_finite(&column, &self.name, "column")?;
            if let Some(index) = column.iter().position(|v| v.abs() > MAX_LENGTH) {
                return Err(ConfigError::ColumnOutOfRange {
                    thruster: name(),
                    index,
                    value: column[index],
                });
            }
            if column.iter().all(|v| *v == 0.0) {
                return Err(ConfigError::ZeroColumn { thruster: name() });
            }
            return Ok(column);
        }
        let position = self.position.ok_or(ConfigError::MissingField {
            thruster: name(),
            field: "position",
            hint: "give position with direction or azimuth_deg/elevation_deg, or a raw column",
        })?;
        check_finite(&position, &self.name, "position")?;
        if let Some(&value) = position.iter().find(|v| v.abs() > MAX_LENGTH) {
            return Err(ConfigError::PositionOutOfRange {
                thruster: name(),
                field: "position",
                value,
            });
        }
        let direction = match (self.direction, has_angles) {
            (Some(_), true) => {
                return Err(ConfigError::ConflictingFields {
                    thruster: name(),
                    fields: "'direction' and 'azimuth_deg'/'elevation_deg'",
                })
            }
            (Some(d), false) => {
                check_finite(&d, &self.name, "direction")?;
                let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if (norm - 1.0).abs() > UNIT_TOLERANCE {
                    return Err(ConfigError::NonUnitDirection {
                        thruster: name(),
                        norm,
                        direction: d,
                    });
                }
                d
            }
            (None, true) => self.direction_from_angles()?,
            (None, false) => {
                return Err(ConfigError::MissingField {
                    thruster: name(),
                    field: "direction",
                    hint: "give direction, or azimuth_deg and elevation_deg",
                })
            }
        };
        let [rx, ry, rz] = position;
        let [fx, fy, fz] = direction;
        // eq. 2.2: tau = r x F
        Ok([
            fx,
            fy,
            fz,
            ry * fz - rz * fy,
            rz * fx - rx * fz,
            rx * fy - ry * fx,
        ])
    }

    /// Eq. 2.1: force direction from azimuth chi in [-360, 360] (the thesis' ]-180, 180] and its
    /// turns) and elevation gamma in [-90, 90].
    fn direction_from_angles(&self) -> Result<[f64; 3], ConfigError> {
        let missing = |field| ConfigError::MissingField {
            thruster: self.name.clone(),
            field,
            hint: "azimuth_deg and elevation_deg go together",
        };
        let azimuth = self.azimuth_deg.ok_or_else(|| missing("azimuth_deg"))?;
        let elevation = self.elevation_deg.ok_or_else(|| missing("elevation_deg"))?;
        check_finite(&[azimuth], &self.name, "azimuth_deg")?;
        check_finite(&[elevation], &self.name, "elevation_deg")?;
        if !(-360.0..=360.0).contains(&azimuth) {
            return Err(ConfigError::AngleOutOfRange {
                thruster: self.name.clone(),
                field: "azimuth_deg",
                value: azimuth,
                range: "[-360, 360]",
            });
        }
        if !(-90.0..=90.0).contains(&elevation) {
            return Err(ConfigError::AngleOutOfRange {
                thruster: self.name.clone(),
                field: "elevation_deg",
                value: elevation,
                range: "[-90, 90]",
            });
        }
        let (chi, gamma) = (azimuth.to_radians(), elevation.to_radians());
        Ok([
            chi.cos() * gamma.cos(),
            chi.sin() * gamma.cos(),
            gamma.sin(),
        ])
    }
}

/// `; normalised: [x, y, z]` (17 significant digits, ready to paste) for a non-zero direction.
fn normalised_hint(direction: &[f64; 3], norm: f64) -> String {
    if norm > 0.0 && norm.is_finite() {
        let [x, y, z] = direction.map(|v| v / norm);
        format!("; normalised: [{x:?}, {y:?}, {z:?}]")
    } else {
        String::new()
    }
}

/// The JSON text of a layout file: UTF-8, with a leading byte-order mark (as Windows editors
/// save files) dropped. A byte that is not UTF-8 is named by its line and column.
fn layout_text(bytes: &[u8]) -> Result<&str, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let valid = &bytes[..e.valid_up_to()];
        let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
        let line_start = valid.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        format!(
            "line {line}, column {}: byte 0x{:02x} is not UTF-8; save the file as UTF-8",
            valid.len() - line_start + 1,
            bytes[e.valid_up_to()]
        )
    })?;
    Ok(text.strip_prefix('\u{feff}').unwrap_or(text))
}

/// Rejects text XML 1.0 cannot carry and, in names, any control character (`free_text` allows
/// tab, line feed and carriage return, which descriptions may contain).
fn check_text(what: &'static str, text: &str, free_text: bool) -> Result<(), ConfigError> {
    let bad = text.chars().find(|&c| {
        let layout_whitespace = free_text && matches!(c, '\t' | '\n' | '\r');
        (c.is_control() && !layout_whitespace) || matches!(c, '\u{fffe}' | '\u{ffff}')
    });
    match bad {
        None => Ok(()),
        Some(c) => Err(ConfigError::BadName {
            what,
            name: text.to_string(),
            reason: format!("contains the control character U+{:04X}", u32::from(c)),
        }),
    }
}

/// A point of the frame or the centre of mass: finite and within [`MAX_LENGTH`] per coordinate;
/// `field` is its key path in the layout file (`frame.body_origin`, `center_of_mass`).
fn check_length(field: &'static str, point: &[f64; 3]) -> Result<(), ConfigError> {
    if point.iter().any(|v| !v.is_finite()) {
        return Err(ConfigError::BadFrame {
            field,
            message: "is not finite".into(),
        });
    }
    if let Some(value) = point.iter().find(|v| v.abs() > MAX_LENGTH) {
        return Err(ConfigError::BadFrame {
            field,
            message: format!(
                "coordinate {value:e} m is out of range: it must be within {MAX_LENGTH:e} m of the origin"
            ),
        });
    }
    Ok(())
}

fn check_finite(values: &[f64], thruster: &str, field: &'static str) -> Result<(), ConfigError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ConfigError::NotFinite {
            thruster: thruster.to_string(),
            field,
        })
    }
}

fn validate_rotation(r: &[[f64; 3]; 3]) -> Result<(), ConfigError> {
    if r.iter().flatten().any(|v| !v.is_finite()) {
        return Err(ConfigError::BadFrame {
            field: "frame.rotation",
            message: "is not finite".into(),
        });
    }
    let m = nalgebra::Matrix3::from_fn(|i, j| r[i][j]);
    let orthogonality = (m * m.transpose() - nalgebra::Matrix3::identity()).amax();
    if orthogonality > UNIT_TOLERANCE {
        return Err(ConfigError::BadFrame {
            field: "frame.rotation",
            message: format!("is not orthonormal (|R R^T - I| = {orthogonality:.3e})"),
        });
    }
    if m.determinant() < 0.0 {
        return Err(ConfigError::BadFrame {
            field: "frame.rotation",
            message: "is a reflection (det = -1), not a rotation".into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thruster(json: &str) -> ThrusterSpec {
        serde_json::from_str(json).unwrap()
    }

    #[test]
    fn azimuth_elevation_follow_eq_2_1() {
        let t = thruster(r#"{"name":"A","position":[0,0,0],"azimuth_deg":90,"elevation_deg":0}"#);
        let c = t.column().unwrap();
        assert!((c[0]).abs() < 1e-12 && (c[1] - 1.0).abs() < 1e-12 && c[2].abs() < 1e-12);
        let t = thruster(r#"{"name":"A","position":[0,0,0],"azimuth_deg":0,"elevation_deg":90}"#);
        assert!((t.column().unwrap()[2] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn torque_is_r_cross_f() {
        // r = (0, 1, 0), F = (1, 0, 0): tau = r x F = (0, 0, -1)
        let t = thruster(r#"{"name":"A","position":[0,1,0],"direction":[1,0,0]}"#);
        assert_eq!(t.column().unwrap(), [1.0, 0.0, 0.0, 0.0, 0.0, -1.0]);
    }

    #[test]
    fn bad_thrusters_are_named() {
        let e = thruster(r#"{"name":"T7","position":[0,0,0],"direction":[2,0,0]}"#)
            .column()
            .unwrap_err();
        assert!(
            e.to_string().contains("T7") && e.to_string().contains("norm"),
            "{e}"
        );
        // Four decimals (0.7071 for 45 degrees) are refused with the normalised vector to use.
        let e = thruster(r#"{"name":"T7","position":[0,0,0],"direction":[0.7071,0.7071,0]}"#)
            .column()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("T7") && e.contains("normalised: [0.70710678118654") && e.contains(", 0.0]"),
            "{e}"
        );
        let e = thruster(r#"{"name":"T8","position":[0,0,0]}"#)
            .column()
            .unwrap_err();
        assert!(
            e.to_string().contains("T8") && e.to_string().contains("direction"),
            "{e}"
        );
        let e = thruster(r#"{"name":"T9","column":[0,0,0,0,0,0]}"#)
            .column()
            .unwrap_err();
        assert_eq!(
            e,
            ConfigError::ZeroColumn {
                thruster: "T9".into()
            }
        );
        let e = thruster(r#"{"name":"T1","position":[0,0,0],"azimuth_deg":10}"#)
            .column()
            .unwrap_err();
        assert!(e.to_string().contains("elevation_deg"), "{e}");
    }

    #[test]
    fn names_with_control_characters_are_rejected_by_name() {
        let layout = |name: &str, thruster: &str| {
            let mut layout = Layout::builtin("line2").unwrap();
            layout.name = name.into();
            layout.thrusters[1].name = thruster.into();
            layout
        };
        for bad in ["T\u{1}2", "T\n2", "T\t2", "T\u{7f}", "T\u{85}", "T\u{ffff}"] {
            let e = layout("pair", bad).columns().unwrap_err();
            assert!(
                matches!(
                    e,
                    ConfigError::BadName {
                        what: "thruster",
                        ..
                    }
                ),
                "{e}"
            );
            assert!(e.to_string().contains("U+"), "{e}");
            assert!(
                e.to_string().contains(&bad.escape_debug().to_string()),
                "{e}"
            );
        }
        let e = layout("pa\u{1}ir", "T2").columns().unwrap_err();
        assert!(e.to_string().contains("layout name"), "{e}");
        // XML-special but printable characters are fine (they are escaped).
        layout("<pair & \"quotes\">", "T2 <&'\">")
            .columns()
            .unwrap();
        let mut described = layout("pair", "T2");
        described.description = "line one\nline two\ttabbed".into();
        described.columns().unwrap();
        described.description = "bell\u{7}".into();
        assert!(described.columns().is_err());
    }

    #[test]
    fn duplicate_names_are_rejected() {
        let layout = Layout::from_json(
            r#"{"name":"x","thrusters":[{"name":"A","column":[1,0,0,0,0,0]},{"name":"A","column":[-1,0,0,0,0,0]}]}"#,
        )
        .unwrap();
        assert_eq!(
            layout.columns().unwrap_err(),
            ConfigError::DuplicateName("A".into())
        );
    }

    #[test]
    fn unknown_fields_and_nan_are_rejected() {
        assert!(Layout::from_json(r#"{"name":"x","thrusters":[],"bogus":1}"#).is_err());
        // JSON has no NaN literal and serde_json rejects overflowing numbers at parse time;
        // a programmatic NaN is caught by validation.
        assert!(Layout::from_json(
            r#"{"name":"x","thrusters":[{"name":"A","position":[1e999,0,0],"direction":[1,0,0]}]}"#
        )
        .is_err());
        let t = ThrusterSpec {
            name: "A".into(),
            position: Some([f64::NAN, 0.0, 0.0]),
            direction: Some([1.0, 0.0, 0.0]),
            azimuth_deg: None,
            elevation_deg: None,
            column: None,
        };
        assert!(matches!(
            t.column(),
            Err(ConfigError::NotFinite {
                field: "position",
                ..
            })
        ));
    }

    #[test]
    fn far_positions_origins_and_centres_of_mass_are_refused_by_field() {
        // Found by an outside audit: these used to pass validation and fail later as a
        // "rank 4, cannot produce every wrench" layout, naming no field.
        let mut far_com = Layout::builtin("ref24").unwrap();
        far_com.center_of_mass = Some([0.0, -2e6, 0.0]);
        let e = far_com.frame_or_default().unwrap_err().to_string();
        assert!(
            e.contains("center_of_mass") && e.contains("-2e6") && e.contains("1e6"),
            "{e}"
        );
        // The centre of mass is a top-level key of the layout, not a field of `frame`.
        assert!(e.starts_with("center_of_mass: "), "{e}");
        let mut far_origin = Layout::builtin("ref24").unwrap();
        far_origin.frame = Some(FrameSpec {
            body_origin: [1e150, 0.0, 0.0],
            ..FrameSpec::default()
        });
        let e = far_origin.frame_or_default().unwrap_err().to_string();
        assert!(
            e.contains("frame.body_origin") && e.contains("1e150"),
            "{e}"
        );
        let far_thruster = thruster(r#"{"name":"T3","position":[0,0,1.5e6],"direction":[1,0,0]}"#);
        let e = far_thruster.column().unwrap_err().to_string();
        assert!(
            e.contains("'T3'") && e.contains("position") && e.contains("1.5e6"),
            "{e}"
        );
        // A raw column is bounded the same way: entries of 1e9 per newton made LP1 return all
        // zeros with status ok for Fx = 2e9 on the pair [1e9, -1e9] (u = (2, 0) is optimal).
        let far_column = thruster(r#"{"name":"K2","column":[1,0,0,0,-2e6,0]}"#);
        assert_eq!(
            far_column.column().unwrap_err(),
            ConfigError::ColumnOutOfRange {
                thruster: "K2".into(),
                index: 4,
                value: -2e6
            }
        );
        let e = far_column.column().unwrap_err().to_string();
        assert!(
            e.contains("'K2'") && e.contains("column[4]") && e.contains("-2e6"),
            "{e}"
        );
        thruster(r#"{"name":"K2","column":[1,0,0,0,-1e6,0]}"#)
            .column()
            .unwrap();
        // The bound itself is fine.
        let mut at_bound = Layout::builtin("ref24").unwrap();
        at_bound.center_of_mass = Some([1e6, -1e6, 0.0]);
        at_bound.frame_or_default().unwrap();
        thruster(r#"{"name":"T3","position":[1e6,-1e6,0],"direction":[1,0,0]}"#)
            .column()
            .unwrap();
    }

    #[test]
    fn an_empty_axes_list_is_named_as_such() {
        // was "unknown or repeated wrench axis ''"
        let mut layout = Layout::builtin("ref24").unwrap();
        layout.axes = Some(Vec::new());
        let e = layout.controlled_axes().unwrap_err();
        assert_eq!(e, ConfigError::NoAxes);
        assert!(e.to_string().contains("empty list"), "{e}");
        layout.axes = Some(vec!["Fx".into(), "Qz".into()]);
        assert_eq!(
            layout.controlled_axes().unwrap_err(),
            ConfigError::BadAxis("Qz".into())
        );
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_a_non_utf8_byte_is_named_by_line_and_column() {
        // Found by an outside audit: a layout saved with a BOM failed with "expected value at
        // line 1 column 1", a non-UTF-8 byte with "stream did not contain valid UTF-8".
        let dir = std::env::temp_dir().join(format!("tmf-config-bom-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let json = "{\"name\": \"pair\", \"axes\": [\"Fx\"],\r\n \"thrusters\": [\r\n  {\"name\": \"A\", \"column\": [1, 0, 0, 0, 0, 0]}]}\r\n";
        let with_bom = dir.join("bom.json");
        std::fs::write(
            &with_bom,
            [b"\xef\xbb\xbf".as_slice(), json.as_bytes()].concat(),
        )
        .unwrap();
        let layout = Layout::load(with_bom.to_str().unwrap()).unwrap();
        assert_eq!((layout.name.as_str(), layout.len()), ("pair", 1));
        assert_eq!(
            layout.columns().unwrap(),
            vec![[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]]
        );
        let latin1 = dir.join("latin1.json");
        // "A" becomes "A\xfc" ('ü' in Latin-1) on line 3, whose first 13 characters are
        // `  {"name": "A`.
        let bytes = json.replacen("\"A\"", "\"A\u{1}\"", 1).into_bytes();
        let bytes: Vec<u8> = bytes
            .iter()
            .map(|&b| if b == 1 { 0xfc } else { b })
            .collect();
        std::fs::write(&latin1, &bytes).unwrap();
        let e = Layout::load(latin1.to_str().unwrap())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("latin1.json") && e.contains("line 3, column 14") && e.contains("0xfc"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn every_builtin_parses() {
        for name in BUILTIN_NAMES {
            if let Some(layout) = Layout::builtin(name) {
                layout.columns().unwrap_or_else(|e| panic!("{name}: {e}"));
            }
        }
    }
}

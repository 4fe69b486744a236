//! The index values the thesis prints in Tables 3.3, 3.4 and 3.5 for its seven 3-D layouts, kept
//! as printed (text) so that comparisons know the printed precision. `/` means "not given".
//! Used by `tmf analyze --thesis` and by the acceptance tests.

use super::AnalysisOptions;
use crate::geometry::Geometry;

/// Symbols of the columns of Tables 3.3, 3.4 and 3.5, in print order.
pub const SYMBOLS: [&str; 22] = [
    "I_c", "I_m", "I_m_f", "I_m_tau", "I_d_min", "I_d_max", "I_d_avg", "I_d_std", "I_v",
    "I_f1_min", "I_f1_max", "I_f1_avg", "I_f1_std", "I_f2_min", "I_f2_max", "I_f2_avg", "I_f2_std",
    "I_f3_min", "I_f3_max", "I_f3_avg", "I_f3_std", "I_r",
];

/// One layout's row in Tables 3.3-3.5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThesisRow {
    /// Built-in layout name.
    pub layout: &'static str,
    /// The thesis' name (Tables 3.3-3.5 call it B_1 ... B_7).
    pub label: &'static str,
    /// Printed values in the order of [`SYMBOLS`].
    pub printed: [&'static str; 22],
}

/// Tables 3.3 (I_c ... I_v), 3.4 (I_f1, I_f2) and 3.5 (I_f3, I_r).
pub const TABLES_3_3_TO_3_5: [ThesisRow; 7] = [
    ThesisRow {
        layout: "cube8",
        label: "B_1 = B_8Thr,1",
        printed: [
            "1", "0.33", "2.59", "0.86", "6.06", "27.17", "9.64", "2.10", "8.09e6", "10.00",
            "51.63", "29.62", "6.64", "12.47", "40.00", "29.51", "7.01", "15.40", "52.24", "34.08",
            "9.61", "0.00",
        ],
    },
    ThesisRow {
        layout: "cube8b",
        label: "B_2 = B_8Thr,2",
        printed: [
            "1", "0.20", "1.59", "1.84", "5.52", "29.99", "9.58", "2.59", "1.04e7", "8.82",
            "55.25", "28.58", "6.51", "11.58", "40.00", "28.49", "6.70", "11.83", "44.30", "31.27",
            "7.79", "0.00",
        ],
    },
    ThesisRow {
        layout: "pyth12",
        label: "B_3 = B_12Thr,3",
        printed: [
            "1", "1", "/", "/", "14.15", "33.40", "20.51", "2.90", "4.90e8", "7.47", "17.32",
            "14.41", "1.28", "13.76", "16.18", "15.00", "0.59", "13.76", "16.18", "15.00", "0.59",
            "0.00",
        ],
    },
    ThesisRow {
        layout: "cube16",
        label: "B_4 = B_16Thr,4",
        printed: [
            "1", "0.71", "11.31", "11.31", "20.03", "52.10", "29.10", "3.89", "3.88e9", "7.62",
            "19.97", "14.63", "1.98", "10.00", "20.00", "15.24", "2.60", "10.00", "20.00", "15.24",
            "2.61", "1.80",
        ],
    },
    ThesisRow {
        layout: "cube16b",
        label: "B_5 = B_16Thr,5",
        printed: [
            "1", "0.28", "8.00", "17.85", "12.55", "72.01", "26.44", "8.99", "6.12e9", "6.16",
            "35.18", "20.31", "5.76", "10.00", "30.00", "23.48", "5.09", "7.00", "20.00", "13.90",
            "3.62", "1.967",
        ],
    },
    ThesisRow {
        layout: "cube24",
        label: "B_6 = B_24Thr,6",
        printed: [
            "1", "0.71", "22.63", "64", "40.05", "86.33", "58.34", "7.43", "2.41e11", "5.97",
            "17.30", "11.51", "1.95", "10.00", "17.32", "15.00", "1.53", "7.07", "10.00", "8.66",
            "0.65", "3.997",
        ],
    },
    ThesisRow {
        layout: "cube24b",
        label: "B_7 = B_24Thr,7",
        printed: [
            "1", "0.63", "20.00", "18.06", "28.30", "68.84", "49.07", "5.75", "7.84e10", "7.20",
            "23.24", "13.66", "2.64", "10.75", "14.55", "12.44", "0.94", "8.82", "18.48", "12.57",
            "2.33", "3.9998",
        ],
    },
];

/// The thesis row of a built-in layout, if the thesis tabulates it.
pub fn row(layout: &str) -> Option<&'static ThesisRow> {
    TABLES_3_3_TO_3_5.iter().find(|r| r.layout == layout)
}

/// Whether the thesis' printed row can stand beside an analysis of a layout.
#[derive(Debug, Clone, PartialEq)]
pub enum ThesisComparison {
    /// The thesis tabulates no layout of this name.
    NotTabulated,
    /// The same matrix as the built-in layout, analysed with the thesis' settings.
    Comparable(&'static ThesisRow),
    /// A layout of a tabulated name, but its matrix or the settings differ from the thesis'.
    Differs {
        row: &'static ThesisRow,
        reason: String,
    },
}

impl ThesisComparison {
    /// The row to print beside the report, when it is comparable.
    pub fn row(&self) -> Option<&'static ThesisRow> {
        match self {
            ThesisComparison::Comparable(row) => Some(row),
            _ => None,
        }
    }
}

/// The thrust bound of Tables 3.3-3.5 \[N\] (the thesis' nominal thrust; the fuel spheres have
/// the same radius, the distances are unweighted).
pub const THESIS_U_MAX: f64 = 10.0;

/// Largest entry difference between a layout's command-frame matrix and the built-in one of the
/// same name for the two to count as the same layout.
const SAME_MATRIX_TOLERANCE: f64 = 1e-9;

/// Compares an analysis of `geometry` with `options` to the thesis' tables: the row of a
/// tabulated name is comparable only when the layout's command-frame matrix (body axes, torques
/// about the centre of mass, all six axes controlled) is the built-in layout's and the options
/// are the thesis' (u_max = 10 N, unit weights, fuel radius u_max). A layout file that reuses
/// the name `cube8` for another geometry, or `--u-max 1`, gets no thesis row.
pub fn comparison(geometry: &Geometry, options: &AnalysisOptions) -> ThesisComparison {
    let Some(row) = row(&geometry.name) else {
        return ThesisComparison::NotTabulated;
    };
    let differs = |reason: String| ThesisComparison::Differs { row, reason };
    let builtin = Geometry::load(row.layout).expect("tabulated layouts are built in");
    let same_matrix = geometry.axes == builtin.axes
        && geometry.b_body.shape() == builtin.b_body.shape()
        && (&geometry.b_body - &builtin.b_body).amax() <= SAME_MATRIX_TOLERANCE;
    if !same_matrix {
        return differs(format!(
            "its matrix is not the built-in {}'s ({})",
            row.layout, row.label
        ));
    }
    let mut settings = Vec::new();
    if options.u_max != THESIS_U_MAX {
        settings.push(format!("u_max = {} N", options.u_max));
    }
    if options.radius() != THESIS_U_MAX {
        settings.push(format!("fuel radius {}", options.radius()));
    }
    if options.force_weight != 1.0 || options.torque_weight != 1.0 {
        settings.push(format!(
            "weights {} / {}",
            options.force_weight, options.torque_weight
        ));
    }
    if settings.is_empty() {
        ThesisComparison::Comparable(row)
    } else {
        differs(format!(
            "the thesis used u_max = 10 N, fuel radius 10, unit weights, not {}",
            settings.join(", ")
        ))
    }
}

impl ThesisRow {
    /// The printed text of `symbol`.
    pub fn printed(&self, symbol: &str) -> Option<&'static str> {
        SYMBOLS
            .iter()
            .position(|s| *s == symbol)
            .map(|i| self.printed[i])
    }

    /// The printed value of `symbol` (None for `/` or an unknown symbol).
    pub fn value(&self, symbol: &str) -> Option<f64> {
        self.printed(symbol).and_then(|text| text.parse().ok())
    }

    /// Half a unit of the last printed digit of `symbol` (the rounding of the print).
    pub fn half_unit(&self, symbol: &str) -> Option<f64> {
        let text = self.printed(symbol)?;
        let (mantissa, exponent) = match text.split_once('e') {
            Some((m, e)) => (m, e.parse::<i32>().ok()?),
            None => (text, 0),
        };
        let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
        Some(0.5 * 10f64.powi(exponent - decimals))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_precision() {
        let b1 = row("cube8").unwrap();
        assert_eq!(b1.value("I_v"), Some(8.09e6));
        assert!((b1.half_unit("I_v").unwrap() - 5e3).abs() < 1e-6);
        assert!((b1.half_unit("I_m").unwrap() - 0.005).abs() < 1e-15);
        assert_eq!(b1.half_unit("I_c"), Some(0.5));
        assert_eq!(row("pyth12").unwrap().value("I_m_f"), None);
        assert!((row("cube24b").unwrap().half_unit("I_r").unwrap() - 5e-5).abs() < 1e-15);
    }
}

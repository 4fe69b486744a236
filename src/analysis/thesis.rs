//! The index values the thesis prints in Tables 3.3, 3.4 and 3.5 for its seven 3-D layouts, kept
//! as printed (text) so that comparisons know the printed precision. `/` means "not given".
//! Used by `tmf analyze --thesis` and by the acceptance tests.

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

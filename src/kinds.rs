//! The two interface enumerations of the TMF: allocation methods ([`Method`], thesis section 2.3)
//! and modulators ([`ModulatorKind`], section 2.4), with their interface names and order (the FMU
//! enumerations). A leaf module: `settings`, `alloc` and `modulate` import it, it imports none of
//! them, so the core has no import circle (`settings` needs both for its fields and for the
//! per-modulator dead zone, while `alloc` and `modulate` read `settings`).

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Allocation methods. The snake_case names and the order (FMU enumeration) are the interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    Pinv,
    PinvShift,
    PinvDouble,
    Ipi,
    Lp,
    LpRound,
    LpCounter,
    Milp,
    MilpBand,
    MilpTol,
    Qp,
    ThrForceMapping,
}

impl Method {
    /// All methods in interface order.
    pub const ALL: [Method; 12] = [
        Method::Pinv,
        Method::PinvShift,
        Method::PinvDouble,
        Method::Ipi,
        Method::Lp,
        Method::LpRound,
        Method::LpCounter,
        Method::Milp,
        Method::MilpBand,
        Method::MilpTol,
        Method::Qp,
        Method::ThrForceMapping,
    ];

    /// The interface name (`pinv_shift`, `milp`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Method::Pinv => "pinv",
            Method::PinvShift => "pinv_shift",
            Method::PinvDouble => "pinv_double",
            Method::Ipi => "ipi",
            Method::Lp => "lp",
            Method::LpRound => "lp_round",
            Method::LpCounter => "lp_counter",
            Method::Milp => "milp",
            Method::MilpBand => "milp_band",
            Method::MilpTol => "milp_tol",
            Method::Qp => "qp",
            Method::ThrForceMapping => "thr_force_mapping",
        }
    }

    /// The thesis' label (Table 2.1 rows); Basilisk's module name for `thr_force_mapping`.
    pub fn thesis_label(self) -> &'static str {
        match self {
            Method::Pinv => "PI",
            Method::PinvShift => "PI1",
            Method::PinvDouble => "PI2",
            Method::Ipi => "IPI",
            Method::Lp => "LP1",
            Method::LpRound => "LP2",
            Method::LpCounter => "LP3",
            Method::Milp => "MILP1",
            Method::MilpBand => "MILP2",
            Method::MilpTol => "MILP3",
            Method::Qp => "QP",
            Method::ThrForceMapping => "thrForceMapping",
        }
    }

    /// Position in [`Method::ALL`] (the FMU enumeration value minus one).
    pub fn index(self) -> usize {
        Method::ALL
            .iter()
            .position(|m| *m == self)
            .expect("ALL lists every method")
    }

    /// True for the LP- and MILP-type methods that fall back to the QP outside the envelope.
    pub fn is_optimization(self) -> bool {
        matches!(
            self,
            Method::Lp
                | Method::LpRound
                | Method::LpCounter
                | Method::Milp
                | Method::MilpBand
                | Method::MilpTol
        )
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Method::ALL.iter().map(|m| m.name()).collect();
                format!(
                    "unknown allocation method '{s}' (one of: {})",
                    names.join(", ")
                )
            })
    }
}

/// Modulators. The snake_case names and the order (FMU enumeration) are the interface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModulatorKind {
    Ideal,
    BangBang,
    Pwm,
    Pwpf,
    SigmaDelta,
}

impl ModulatorKind {
    /// All modulators in interface order.
    pub const ALL: [ModulatorKind; 5] = [
        ModulatorKind::Ideal,
        ModulatorKind::BangBang,
        ModulatorKind::Pwm,
        ModulatorKind::Pwpf,
        ModulatorKind::SigmaDelta,
    ];

    /// The interface name.
    pub fn name(self) -> &'static str {
        match self {
            ModulatorKind::Ideal => "ideal",
            ModulatorKind::BangBang => "bang_bang",
            ModulatorKind::Pwm => "pwm",
            ModulatorKind::Pwpf => "pwpf",
            ModulatorKind::SigmaDelta => "sigma_delta",
        }
    }

    /// Position in [`ModulatorKind::ALL`] (the FMU enumeration value minus one).
    pub fn index(self) -> usize {
        ModulatorKind::ALL
            .iter()
            .position(|m| *m == self)
            .expect("ALL lists every modulator")
    }
}

impl fmt::Display for ModulatorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ModulatorKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ModulatorKind::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = ModulatorKind::ALL.iter().map(|m| m.name()).collect();
                format!("unknown modulator '{s}' (one of: {})", names.join(", "))
            })
    }
}

//! The thrust pieces of the MILP formulations and their convex envelopes (thesis section 2.3.3).
//!
//! The big-M rows of eqs. 2.25 (flag `z_i = u_dead > u_i`, `M = u_max + c_num` of eq. 2.24),
//! 2.28 (flag `y_i = u_i > 0`) and 2.31 (`w_i = z_i & y_i`) leave each thruster a few *pieces*,
//! one per consistent flag pair ([`thrust_pieces`]); the node relaxations price a thruster with the
//! lower convex envelope of its cost over the pieces it may still take (`Envelope`).

use super::super::{AllocContext, Method};

/// One consistent flag combination of eqs. 2.25, 2.28 and 2.31: a thrust interval and its cost
/// `fixed_cost + k1 u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub lo: f64,
    pub hi: f64,
    /// `k2 y + n u_dead w` (eq. 2.16).
    pub fixed_cost: f64,
    /// `y_i` (eq. 2.27): counted as an active thruster.
    pub active: bool,
    /// `w_i` (eq. 2.30): penalised dead-zone thrust.
    pub dead: bool,
}

impl Piece {
    pub(super) fn cost(&self, k1: f64, u: f64) -> f64 {
        self.fixed_cost + k1 * u
    }

    /// Distance of `u` from the interval.
    pub(super) fn distance(&self, u: f64) -> f64 {
        (self.lo - u).max(u - self.hi).max(0.0)
    }

    /// Thrust this piece hands to the modulator: zero for penalised dead-zone thrust and for
    /// MILP2's unpenalised band (eq. 2.33), the thrust itself otherwise.
    pub(super) fn delivered(&self, u: f64) -> f64 {
        if self.dead || !self.active {
            0.0
        } else {
            u
        }
    }
}

/// The pieces every thruster may take (see the module table), dominated ones removed.
///
/// `z = 0` needs `u >= u_dead`, `z = 1` needs `u <= u_dead - c_num` (eq. 2.25 with
/// `M = u_max + c_num`, eq. 2.24); `y = 0` needs `u <= b5`, `y = 1` needs `u >= c_num`
/// (eq. 2.28, `b5` of eq. 2.29 or 2.33); `w = z y` (eq. 2.31).
pub fn thrust_pieces(
    u_max: f64,
    u_dead: f64,
    c_num: f64,
    band: f64,
    k2: f64,
    dead_penalty: f64,
) -> Vec<Piece> {
    let z_interval = |z: bool| {
        if z {
            (0.0, u_dead - c_num)
        } else {
            (u_dead, u_max)
        }
    };
    let y_interval = |y: bool| if y { (c_num, u_max) } else { (0.0, band) };
    let mut pieces = Vec::with_capacity(4);
    for z in [true, false] {
        for y in [false, true] {
            let (zl, zh) = z_interval(z);
            let (yl, yh) = y_interval(y);
            let (lo, hi) = (zl.max(yl).max(0.0), zh.min(yh).min(u_max));
            if lo <= hi {
                let dead = z && y;
                let fixed_cost = if y { k2 } else { 0.0 } + if dead { dead_penalty } else { 0.0 };
                pieces.push(Piece {
                    lo,
                    hi,
                    fixed_cost,
                    active: y,
                    dead,
                });
            }
        }
    }
    // `p` covers `q` when it allows every thrust of `q` at no higher cost. Of two pieces that
    // cover each other (same interval and cost: MILP2 with u_disc = u_max and k2 = 0), one must
    // stay: the one that delivers its thrust (active, not dead), else the first.
    let covers =
        |p: &Piece, q: &Piece| p.lo <= q.lo && q.hi <= p.hi && p.fixed_cost <= q.fixed_cost;
    let preferred = |p: &Piece| (p.active && !p.dead, !p.dead);
    let dominated = |(b, q): (usize, &Piece)| {
        pieces.iter().enumerate().any(|(a, p)| {
            a != b
                && covers(p, q)
                && (!covers(q, p)
                    || preferred(p) > preferred(q)
                    || (preferred(p) == preferred(q) && a < b))
        })
    };
    pieces
        .iter()
        .enumerate()
        .filter(|&entry| !dominated(entry))
        .map(|(_, piece)| *piece)
        .collect()
}

/// One segment of a convex envelope: `width` newtons at `slope` per newton.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Segment {
    pub(super) width: f64,
    pub(super) slope: f64,
}

/// Lower convex envelope of `cost_p(u) = fixed_p + k1 u` over the union of some pieces: the
/// lower hull of their end points, from its leftmost point `(start_u, start_cost)`.
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct Envelope {
    pub(super) start_u: f64,
    pub(super) start_cost: f64,
    pub(super) segments: Vec<Segment>,
}

impl Envelope {
    pub(super) fn of<'a>(pieces: impl Iterator<Item = &'a Piece>, k1: f64) -> Envelope {
        let mut points: Vec<(f64, f64)> = pieces
            .flat_map(|p| [(p.lo, p.cost(k1, p.lo)), (p.hi, p.cost(k1, p.hi))])
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        points.dedup_by(|later, earlier| later.0 == earlier.0);
        let mut hull: Vec<(f64, f64)> = Vec::with_capacity(points.len());
        for point in points {
            while let [.., o, a] = hull[..] {
                let cross = (a.0 - o.0) * (point.1 - o.1) - (a.1 - o.1) * (point.0 - o.0);
                if cross > 0.0 {
                    break;
                }
                hull.pop();
            }
            hull.push(point);
        }
        let Some(&(start_u, start_cost)) = hull.first() else {
            return Envelope::default();
        };
        let segments = hull
            .windows(2)
            .map(|w| Segment {
                width: w[1].0 - w[0].0,
                slope: (w[1].1 - w[0].1) / (w[1].0 - w[0].0),
            })
            .collect();
        Envelope {
            start_u,
            start_cost,
            segments,
        }
    }

    /// Envelope value at `u` (inside its domain).
    pub(super) fn at(&self, u: f64) -> f64 {
        let mut rest = u - self.start_u;
        let mut value = self.start_cost;
        for s in &self.segments {
            let part = rest.clamp(0.0, s.width);
            value += s.slope * part;
            rest -= part;
        }
        value
    }
}

/// The penalty of a flagged dead-zone thrust (`w_i = 1`). Eq. 2.16 weighs `w` with `n u_dead` so
/// that such an assignment "will never be considered as the optimal option"; that holds only when
/// `n u_dead` exceeds what any other assignment can cost, which fails on small layouts (on
/// `line2`, `2 u_dead` is exactly the counter-thrust fuel, so the two tie). The weight used here
/// adds the largest cost an assignment without dead-zone thrust can have, `n (k1 u_max + k2)`:
/// any assignment with a flagged thruster then costs more than every assignment without one, on
/// every layout, so the dead-zone piece is only taken when nothing else realises the wrench.
pub fn dead_zone_penalty(ctx: &AllocContext) -> f64 {
    let n = ctx.n() as f64;
    n * ctx.u_dead + n * (ctx.settings.k1 * ctx.u_max + ctx.settings.k2)
}

/// The pieces of `method` (MILP2 with its unpenalised band `[0, u_disc]`, eq. 2.33).
pub(super) fn pieces_for(method: Method, ctx: &AllocContext) -> Vec<Piece> {
    let band = if method == Method::MilpBand {
        ctx.u_disc
    } else {
        0.0
    };
    let dead_penalty = dead_zone_penalty(ctx);
    let (u_max, u_dead, c_num, k2) = (ctx.u_max, ctx.u_dead, ctx.c_num(), ctx.settings.k2);
    thrust_pieces(u_max, u_dead, c_num, band, k2, dead_penalty)
}

/// Envelope of every non-empty subset of the pieces, indexed by bit mask (index 0 unused).
pub(super) fn envelopes_of(pieces: &[Piece], k1: f64) -> Vec<Envelope> {
    (0..1usize << pieces.len())
        .map(|mask| {
            let chosen = pieces
                .iter()
                .enumerate()
                .filter(|(p, _)| mask & (1 << p) != 0)
                .map(|(_, piece)| piece);
            Envelope::of(chosen, k1)
        })
        .collect()
}

pub(super) fn columns_per_thruster(envelopes: &[Envelope]) -> usize {
    envelopes
        .iter()
        .map(|e| e.segments.len())
        .max()
        .unwrap_or(0)
        .max(1)
}

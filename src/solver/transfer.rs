//! The results of an analysis as one flat array of `f64`, for a page that analyses a large
//! model in a web worker and must hand the modes, the damped poles and the response back to
//! its main thread (one typed array, transferred to the main thread rather than copied, and
//! no text encoding of a matrix of millions of numbers).
//!
//! The layout is private to this module: [`encode`] writes it, [`decode`] reads it back, and
//! only the same build does both. Counts and indices are stored as `f64` (exact below 2⁵³);
//! a missing value (`None`) as NaN.

use super::harmonic::{Method, Quantity, Response};
use super::modes::{ModeDamping, Modes};
use super::statespace::{DampedPoles, Pole};
use crate::model::C64;
use nalgebra::DMatrix;

/// What a worker sends back: the modes, the damped poles (when computed) and the chart's
/// response.
#[derive(Clone, Debug)]
pub struct Transfer {
    pub modes: Modes,
    pub poles: Option<DampedPoles>,
    pub response: Option<Response>,
}

/// Marks the start of the array, so that something else is not read as results.
const MAGIC: f64 = 5_183_214.0;

/// The results as one flat array, which [`decode`] reads back as a [`Transfer`].
pub fn encode(m: &Modes, poles: Option<&DampedPoles>, response: Option<&Response>) -> Vec<f64> {
    let n = m.len();
    let mut out = Vec::with_capacity(16 + n * n + 10 * n);
    out.push(MAGIC);
    out.push(n as f64);
    out.extend_from_slice(&m.omega);
    out.extend_from_slice(m.shapes.as_slice());
    out.extend(m.rigid.iter().map(|&r| flag(r)));
    out.extend_from_slice(&m.modal_mass);
    out.extend_from_slice(&m.modal_stiffness);
    out.extend_from_slice(&m.modal_damping);
    for d in &m.damping {
        out.push(d.ratio.unwrap_or(f64::NAN));
        out.push(d.damped_omega.unwrap_or(f64::NAN));
        out.push(flag(d.overdamped));
    }
    out.push(flag(m.proportional));
    out.push(flag(m.damping_is_exact()));
    match poles {
        None => out.push(0.0),
        Some(p) => {
            out.push(1.0);
            indices(&mut out, &p.coupled);
            out.push(p.oscillating.len() as f64);
            for pole in &p.oscillating {
                out.extend([pole.omega_n, pole.zeta, pole.omega_d]);
                out.push(pole.mode.map_or(f64::NAN, |i| i as f64));
            }
            out.push(p.real.len() as f64);
            out.extend_from_slice(&p.real);
            indices(&mut out, &p.overdamped);
        }
    }
    match response {
        None => out.push(0.0),
        Some(r) => {
            out.push(1.0);
            out.push(match r.quantity {
                Quantity::Displacement => 0.0,
                Quantity::Velocity => 1.0,
                Quantity::Acceleration => 2.0,
            });
            out.push(match r.method {
                Method::Auto => 0.0,
                Method::Modal => 1.0,
                Method::Direct => 2.0,
            });
            out.push(r.banded_frequencies as f64);
            out.push(r.frequencies_hz.len() as f64);
            out.extend_from_slice(&r.frequencies_hz);
            out.push(r.values.len() as f64);
            for row in &r.values {
                // Each row has one value per frequency.
                for v in row {
                    let c = v.unwrap_or(C64::new(f64::NAN, f64::NAN));
                    out.extend([c.re, c.im]);
                }
            }
        }
    }
    out
}

/// The results [`encode`] wrote, or `None` if `data` is not such an array.
pub fn decode(data: &[f64]) -> Option<Transfer> {
    let mut r = Reader { data, at: 0 };
    if r.one()? != MAGIC {
        return None;
    }
    let n = r.count()?;
    let omega = r.many(n)?.to_vec();
    let shapes = DMatrix::from_column_slice(n, n, r.many(n.checked_mul(n)?)?);
    let rigid = r.many(n)?.iter().map(|&x| x != 0.0).collect();
    let modal_mass = r.many(n)?.to_vec();
    let modal_stiffness = r.many(n)?.to_vec();
    let modal_damping = r.many(n)?.to_vec();
    let damping = r
        .many(n.checked_mul(3)?)?
        .chunks_exact(3)
        .map(|d| ModeDamping {
            ratio: present(d[0]),
            damped_omega: present(d[1]),
            overdamped: d[2] != 0.0,
        })
        .collect();
    let proportional = r.one()? != 0.0;
    let damping_exact = r.one()? != 0.0;
    let modes = Modes {
        omega,
        shapes,
        rigid,
        modal_mass,
        modal_stiffness,
        modal_damping,
        damping,
        proportional,
        damping_exact,
    };
    let poles = if r.one()? != 0.0 {
        let coupled = r.indices()?;
        let k = r.count()?;
        let oscillating = r
            .many(k.checked_mul(4)?)?
            .chunks_exact(4)
            .map(|p| Pole {
                omega_n: p[0],
                zeta: p[1],
                omega_d: p[2],
                mode: present(p[3]).map(|i| i as usize),
            })
            .collect();
        let k = r.count()?;
        let real = r.many(k)?.to_vec();
        let overdamped = r.indices()?;
        Some(DampedPoles {
            coupled,
            oscillating,
            real,
            overdamped,
        })
    } else {
        None
    };
    let response = if r.one()? != 0.0 {
        let quantity = match r.one()? as u8 {
            0 => Quantity::Displacement,
            1 => Quantity::Velocity,
            2 => Quantity::Acceleration,
            _ => return None,
        };
        let method = match r.one()? as u8 {
            0 => Method::Auto,
            1 => Method::Modal,
            2 => Method::Direct,
            _ => return None,
        };
        let banded_frequencies = r.count()?;
        let nf = r.count()?;
        let frequencies_hz = r.many(nf)?.to_vec();
        let rows = r.count()?;
        let mut values = Vec::with_capacity(rows);
        for _ in 0..rows {
            let row = r.many(nf.checked_mul(2)?)?;
            values.push(
                row.chunks_exact(2)
                    .map(|c| (!c[0].is_nan()).then(|| C64::new(c[0], c[1])))
                    .collect(),
            );
        }
        Some(Response {
            quantity,
            frequencies_hz,
            values,
            method,
            banded_frequencies,
        })
    } else {
        None
    };
    (r.at == data.len()).then_some(Transfer {
        modes,
        poles,
        response,
    })
}

fn flag(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

fn present(x: f64) -> Option<f64> {
    (!x.is_nan()).then_some(x)
}

fn indices(out: &mut Vec<f64>, list: &[usize]) {
    out.push(list.len() as f64);
    out.extend(list.iter().map(|&i| i as f64));
}

struct Reader<'a> {
    data: &'a [f64],
    at: usize,
}

impl<'a> Reader<'a> {
    fn many(&mut self, k: usize) -> Option<&'a [f64]> {
        let end = self.at.checked_add(k)?;
        let s = self.data.get(self.at..end)?;
        self.at = end;
        Some(s)
    }

    fn one(&mut self) -> Option<f64> {
        self.many(1).map(|s| s[0])
    }

    /// A count no larger than what is left to read (so a bad array cannot ask for a huge
    /// allocation).
    fn count(&mut self) -> Option<usize> {
        let x = self.one()?;
        let left = (self.data.len() - self.at) as f64;
        (x >= 0.0 && x.fract() == 0.0 && x <= left).then_some(x as usize)
    }

    fn indices(&mut self) -> Option<Vec<usize>> {
        let k = self.count()?;
        let s = self.many(k)?;
        s.iter()
            .map(|&x| (x >= 0.0 && x.fract() == 0.0).then_some(x as usize))
            .collect()
    }
}

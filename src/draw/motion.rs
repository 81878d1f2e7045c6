//! What the model view animates: each body's displacement `(u, v, θ)` at an animation phase,
//! from a mode shape (real) or a forced response (complex), scaled so that the largest motion
//! of any drawn point is a chosen fraction of the model's size.
//!
//! The phase is the animation's, not physical time: a mode or forced response is shown as
//! `Re(X e^{iφ})` with φ going round once per animation cycle, whatever its frequency.

use crate::model::{C64, Model, ModelFile, Shape};
use crate::solver::DofMap;

use super::view::Bounds;

/// The points of body j whose motion decides the scale: its centre and its outline's corners.
pub fn body_points(file: &ModelFile, model: &Model, j: usize) -> Vec<[f64; 2]> {
    let c = model.bodies[j].centre;
    let mut points = vec![c];
    match file.bodies.get(j).and_then(|b| b.shape) {
        Some(Shape::Rect([w, h])) => {
            for (sx, sy) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
                points.push([c[0] + sx * w, c[1] + sy * h]);
            }
        }
        Some(Shape::Circle(r)) => {
            for (dx, dy) in [(r, 0.0), (0.0, r), (-r, 0.0), (0.0, -r)] {
                points.push([c[0] + dx, c[1] + dy]);
            }
        }
        None => {}
    }
    points
}

/// The model's extent: bodies' outlines and every attachment and load point.
pub fn model_bounds(file: &ModelFile, model: &Model) -> Bounds {
    let mut points: Vec<[f64; 2]> = (0..model.bodies.len())
        .flat_map(|j| body_points(file, model, j))
        .collect();
    for s in &file.springs {
        points.extend([s.at, s.from_at, s.to_at].into_iter().flatten());
    }
    for d in &file.dashpots {
        points.extend([d.at, d.from_at, d.to_at].into_iter().flatten());
    }
    points.extend(model.loads.iter().map(|l| l.at));
    Bounds::of(points).unwrap_or(Bounds {
        min: [-0.5, -0.5],
        max: [0.5, 0.5],
    })
}

/// The largest amplitude of the motion of any point of [`body_points`] for the complex DOF
/// vector `x` (m); rotations count through the points' lever arms.
pub fn largest_motion(file: &ModelFile, model: &Model, dofs: &DofMap, x: &[C64]) -> f64 {
    // Motion of another model (results trailing an edit that changed the DOFs): nothing moves.
    if x.len() != dofs.len() {
        return 0.0;
    }
    let mut largest = 0.0f64;
    for j in 0..model.bodies.len() {
        let q = dofs.body_motion(j, x);
        let c = model.bodies[j].centre;
        for p in body_points(file, model, j) {
            let (rx, ry) = (p[0] - c[0], p[1] - c[1]);
            let du = q[0] - q[2] * ry;
            let dv = q[1] + q[2] * rx;
            largest = largest.max((du.norm_sqr() + dv.norm_sqr()).sqrt());
        }
    }
    largest
}

/// Each body's displayed displacement `(u, v, θ)` at phase `phi` for the DOF amplitudes `x`,
/// scaled by `scale` (`Re(x e^{iφ}) · scale`).
pub fn displacements(
    model: &Model,
    dofs: &DofMap,
    x: &[C64],
    phi: f64,
    scale: f64,
) -> Vec<[f64; 3]> {
    let rotor = C64::from_polar(scale, phi);
    let mut real: Vec<f64> = x.iter().map(|v| (v * rotor).re).collect();
    real.resize(dofs.len(), 0.0);
    (0..model.bodies.len())
        .map(|j| dofs.body_motion(j, &real))
        .collect()
}

/// The share of the model's size that the largest drawn motion takes at full amplitude.
pub const LARGEST_MOTION: f64 = 0.12;

/// The largest drawn displacement (m, on the model's scale) at `amplitude` (0..1): what a fit
/// leaves room for around an animated model.
pub fn excursion(file: &ModelFile, model: &Model, amplitude: f64) -> f64 {
    amplitude * LARGEST_MOTION * model_bounds(file, model).size()
}

/// The display scale that makes the largest point motion `amplitude × 12 %` of the model's
/// size (`amplitude` in 0..1); 0 when nothing moves.
pub fn display_scale(
    file: &ModelFile,
    model: &Model,
    dofs: &DofMap,
    x: &[C64],
    amplitude: f64,
) -> f64 {
    let largest = largest_motion(file, model, dofs, x);
    if largest > 0.0 && largest.is_finite() {
        excursion(file, model, amplitude) / largest
    } else {
        0.0
    }
}

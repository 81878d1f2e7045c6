//! The one mapping between model space (metres, y up) and screen space (CSS pixels, y down),
//! used for drawing and hit-testing alike: `screen = origin + scale · (x, −y)`.

/// An axis-aligned box in model space (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

impl Bounds {
    /// The smallest box holding every point, or `None` for no points.
    pub fn of(points: impl IntoIterator<Item = [f64; 2]>) -> Option<Bounds> {
        let mut it = points.into_iter();
        let first = it.next()?;
        let mut b = Bounds {
            min: first,
            max: first,
        };
        for p in it {
            b.include(p);
        }
        Some(b)
    }

    pub fn include(&mut self, p: [f64; 2]) {
        for (k, v) in p.into_iter().enumerate() {
            self.min[k] = self.min[k].min(v);
            self.max[k] = self.max[k].max(v);
        }
    }

    pub fn width(&self) -> f64 {
        self.max[0] - self.min[0]
    }

    pub fn height(&self) -> f64 {
        self.max[1] - self.min[1]
    }

    pub fn centre(&self) -> [f64; 2] {
        [
            0.5 * (self.min[0] + self.max[0]),
            0.5 * (self.min[1] + self.max[1]),
        ]
    }

    /// The larger side, at least a millimetre: the model's size for scaling symbols.
    pub fn size(&self) -> f64 {
        self.width().max(self.height()).max(1e-3)
    }
}

/// Screen = origin + scale · (x, −y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewTransform {
    /// Pixels per metre.
    pub scale: f64,
    /// Screen position of the model origin (px).
    pub origin: [f64; 2],
}

/// Zoom limits relative to the fitted scale: a student can lose the model, but not by a factor
/// of a billion.
pub const MIN_ZOOM: f64 = 0.05;
pub const MAX_ZOOM: f64 = 200.0;

impl ViewTransform {
    pub fn to_screen(&self, p: [f64; 2]) -> [f64; 2] {
        [
            self.origin[0] + self.scale * p[0],
            self.origin[1] - self.scale * p[1],
        ]
    }

    pub fn to_world(&self, s: [f64; 2]) -> [f64; 2] {
        [
            (s[0] - self.origin[0]) / self.scale,
            (self.origin[1] - s[1]) / self.scale,
        ]
    }

    /// Fits `bounds` centred in a `size` (px) viewport with `margin` px on every side.
    pub fn fit(bounds: Bounds, size: [f64; 2], margin: f64) -> ViewTransform {
        let w = (size[0] - 2.0 * margin).max(1.0);
        let h = (size[1] - 2.0 * margin).max(1.0);
        let scale = (w / bounds.width().max(1e-9)).min(h / bounds.height().max(1e-9));
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        let c = bounds.centre();
        ViewTransform {
            scale,
            origin: [0.5 * size[0] - scale * c[0], 0.5 * size[1] + scale * c[1]],
        }
    }

    /// Zooms by `factor` keeping the model point under `screen` where it is; the scale stays
    /// within [MIN_ZOOM, MAX_ZOOM] × `fitted`.
    pub fn zoomed_about(&self, screen: [f64; 2], factor: f64, fitted: f64) -> ViewTransform {
        let scale = (self.scale * factor).clamp(MIN_ZOOM * fitted, MAX_ZOOM * fitted);
        let w = self.to_world(screen);
        ViewTransform {
            scale,
            origin: [screen[0] - scale * w[0], screen[1] + scale * w[1]],
        }
    }

    pub fn panned(&self, delta: [f64; 2]) -> ViewTransform {
        ViewTransform {
            scale: self.scale,
            origin: [self.origin[0] + delta[0], self.origin[1] + delta[1]],
        }
    }

    /// A round length (1, 2 or 5 × 10ᵏ m) no longer than `max_px` on screen, and its length in px.
    pub fn scale_bar(&self, max_px: f64) -> (f64, f64) {
        let max_m = max_px / self.scale;
        let decade = 10f64.powf(max_m.log10().floor());
        let metres = [5.0, 2.0, 1.0]
            .into_iter()
            .map(|m| m * decade)
            .find(|m| *m <= max_m)
            .unwrap_or(decade);
        (metres, metres * self.scale)
    }
}

//! Options of the specular shooting-and-bouncing-rays tracer and the
//! ray-density rule.

use super::lattice::{LaunchCone, lattice_spacing_rad};
use crate::error::Error;

/// Highest number of bounces per ray [`SbrOptions::max_bounces`] allows.
pub const MAX_BOUNCES: usize = 32;

/// Tuning of [`trace_specular`](super::trace_specular).
///
/// # Ray-density rule
/// Without an explicit [`rays`](Self::rays) count the lattice has
/// `N = ⌈4π·(max_length_m / resolution_m)²⌉` points, so that its spacing
/// `δ = √(4π/N)` ([`lattice_spacing_rad`]) spreads to at most
/// `resolution_m` at the unfolded distance `max_length_m`: every specular
/// path not longer than `max_length_m` whose ray tube of half-angle `δ`
/// keeps the path's face sequence and visibility (its reflection points at
/// least `ℓ_i·δ / cos θ_i ≤ resolution_m / cos θ_i` inside their faces,
/// `ℓ_i` the unfolded distance to bounce `i`, and its segments clear of
/// other faces by `resolution_m`) is caught by the lattice ray nearest to
/// its departure direction. Paths through the edge where perpendicular
/// faces meet are caught too (both face orders have the same image).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SbrOptions {
    /// Largest number of reflections per ray (1..=[`MAX_BOUNCES`]).
    pub max_bounces: usize,
    /// Longest unfolded path length traced, m (> 0): a ray is followed
    /// until it has travelled this far, and the density rule guarantees
    /// the paths up to it.
    pub max_length_m: f64,
    /// Lateral spread of neighbouring rays allowed at `max_length_m`, m
    /// (> 0): the ray-density rule's tolerance.
    pub resolution_m: f64,
    /// An explicit number of lattice points over the whole sphere
    /// (≥ 1), overriding the density rule.
    pub rays: Option<usize>,
    /// Launch only the lattice directions inside this cone (`None`: the
    /// whole sphere). The lattice and its spacing are those of the whole
    /// sphere.
    pub launch_cone: Option<LaunchCone>,
    /// Geometric tolerance, m (> 0): as
    /// [`ImageOptions::epsilon_m`](crate::ImageOptions::epsilon_m) for the
    /// faces and the refinement, and the rays' self-intersection margin.
    pub epsilon_m: f64,
    /// Largest `N × (max_bounces + 1)` (ray segments) one trace may cast
    /// before it refuses ([`Error::TooLarge`]).
    pub max_ray_segments: usize,
}

impl Default for SbrOptions {
    fn default() -> Self {
        SbrOptions {
            max_bounces: 10,
            max_length_m: 20.0,
            resolution_m: 0.1,
            rays: None,
            launch_cone: None,
            epsilon_m: 1e-7,
            max_ray_segments: 1_000_000_000,
        }
    }
}

impl SbrOptions {
    /// Checks the fields and returns the lattice size `N` (explicit or by
    /// the density rule) and its spacing `δ`, rad.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] for `max_bounces` outside 1..=32, a
    /// non-positive length, resolution or tolerance, zero rays or a bad
    /// cone; [`Error::NotFinite`] for non-finite values;
    /// [`Error::TooLarge`] when `N × (max_bounces + 1)` exceeds
    /// `max_ray_segments` (checked before anything is allocated).
    pub fn lattice(&self) -> Result<(usize, f64), Error> {
        if !(1..=MAX_BOUNCES).contains(&self.max_bounces) {
            return Err(Error::OutOfRange {
                what: "SBR max_bounces",
                allowed: "in 1..=32",
            });
        }
        for (what, v) in [
            ("SBR max_length_m", self.max_length_m),
            ("SBR resolution_m", self.resolution_m),
            ("SBR epsilon_m", self.epsilon_m),
        ] {
            if !v.is_finite() {
                return Err(Error::NotFinite { what });
            }
            if v <= 0.0 {
                return Err(Error::OutOfRange {
                    what,
                    allowed: "positive",
                });
            }
        }
        if let Some(cone) = &self.launch_cone {
            cone.validate()?;
        }
        let too_large = Error::TooLarge {
            what: "SBR ray segments",
            limit: self.max_ray_segments,
        };
        let n = match self.rays {
            Some(0) => {
                return Err(Error::OutOfRange {
                    what: "SBR rays",
                    allowed: "at least 1",
                });
            }
            Some(n) => n,
            None => {
                let ratio = self.max_length_m / self.resolution_m;
                let n = (4.0 * std::f64::consts::PI * ratio * ratio).ceil();
                if n.is_nan() || n > self.max_ray_segments as f64 {
                    return Err(too_large);
                }
                n as usize
            }
        };
        let segments = n
            .checked_mul(self.max_bounces + 1)
            .ok_or(too_large.clone())?;
        if segments > self.max_ray_segments {
            return Err(too_large);
        }
        Ok((n, lattice_spacing_rad(n)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_density_rule_spreads_to_the_resolution_at_the_longest_length() {
        let o = SbrOptions::default();
        let (n, delta) = o.lattice().unwrap();
        assert_eq!(
            n,
            (4.0 * std::f64::consts::PI * 200.0 * 200.0).ceil() as usize
        );
        assert!(delta * o.max_length_m <= o.resolution_m * (1.0 + 1e-12));
        assert!(delta * o.max_length_m > 0.999 * o.resolution_m);
    }

    #[test]
    fn bad_options_are_typed_errors() {
        let o = SbrOptions::default();
        for bad in [0, 33] {
            let e = SbrOptions {
                max_bounces: bad,
                ..o
            };
            assert!(matches!(e.lattice(), Err(Error::OutOfRange { .. })));
        }
        let e = SbrOptions {
            resolution_m: f64::NAN,
            ..o
        };
        assert!(matches!(e.lattice(), Err(Error::NotFinite { .. })));
        let e = SbrOptions {
            max_length_m: -1.0,
            ..o
        };
        assert!(matches!(e.lattice(), Err(Error::OutOfRange { .. })));
        let e = SbrOptions { rays: Some(0), ..o };
        assert!(matches!(e.lattice(), Err(Error::OutOfRange { .. })));
        // Too many rays: by the rule, by an explicit count, by overflow.
        let e = SbrOptions {
            resolution_m: 1e-9,
            ..o
        };
        assert!(matches!(e.lattice(), Err(Error::TooLarge { .. })));
        let e = SbrOptions {
            rays: Some(usize::MAX),
            ..o
        };
        assert!(matches!(e.lattice(), Err(Error::TooLarge { .. })));
        let e = SbrOptions {
            rays: Some(200_000_000),
            ..o
        };
        assert!(matches!(e.lattice(), Err(Error::TooLarge { .. })));
        let e = SbrOptions {
            max_bounces: 32,
            rays: Some(1000),
            ..o
        };
        assert_eq!(e.lattice().unwrap().0, 1000);
    }
}

//! The propagation path: the unit every scene model produces and every
//! synthesizer consumes.
//!
//! # Conventions
//! - `range_m` is **half the round-trip length** (Tx → scatterers → Rx) of
//!   the echo received at the frame's reference time (the start of the
//!   frame's first ramp), for the reference pair Tx 0 → Rx 0. Its beat
//!   frequency is 2μ·range/c.
//! - `range_rate_mps` is d(range)/dt: **negative when approaching**,
//!   positive when receding (S1 section IV-B). The range at time `t` after
//!   the reference is `range_m + range_rate_mps·t`.
//! - `amplitude_v` is the complex baseband amplitude in volts across the
//!   receiver load, before receiver gain, for the reference pair:
//!   `|a|² / R_load` is the received power (S2 eq 2.67).
//! - `direction` is the unit vector, in the radar frame, from the radar
//!   towards where the echo arrives from (the last scatterer).

use num_complex::Complex;

use crate::array::AntennaArray;
use crate::error::{Error, finite, non_negative};
use crate::geometry::Vec3;

/// How the path's length varies across the array elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PathGeometry {
    /// Monostatic far field: departure and arrival along `direction`.
    FarField,
    /// Far field with a departure direction different from the arrival
    /// direction (bistatic scattering or multi-bounce paths): the Tx-side
    /// phase follows `departure`, the Rx-side phase follows `direction`.
    Bistatic {
        /// Unit vector, radar frame, from the radar towards the first scatterer.
        departure: Vec3,
    },
    /// Near field: exact element-to-scatterer distances. The first
    /// interaction point sets the Tx-side lengths, the last one the Rx-side
    /// lengths (they coincide for a single bounce); the rest of the path is
    /// common to all pairs.
    NearField {
        /// First interaction point, radar frame, m.
        first_point_m: Vec3,
        /// Last interaction point, radar frame, m.
        last_point_m: Vec3,
    },
}

/// One propagation path (see the [module docs](self) for units and signs).
///
/// # Examples
/// ```
/// use beatsim::{Path, Vec3};
/// use num_complex::Complex;
/// let p = Path::far_field(3.3, -1.0, Complex::new(1e-3, 0.0), Vec3::X).unwrap();
/// assert_eq!(p.range_at_m(0.5), 2.8);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path {
    /// Half round-trip length at the reference time, m (≥ 0).
    pub range_m: f64,
    /// Rate of change of `range_m`, m/s (negative = approaching).
    pub range_rate_mps: f64,
    /// Complex amplitude at the reference pair, V.
    pub amplitude_v: Complex<f64>,
    /// Arrival direction, unit vector in the radar frame.
    pub direction: Vec3,
    /// Element-dependent geometry.
    pub geometry: PathGeometry,
}

impl Path {
    /// A monostatic far-field path, validated.
    ///
    /// # Errors
    /// As [`validate`](Self::validate).
    pub fn far_field(
        range_m: f64,
        range_rate_mps: f64,
        amplitude_v: Complex<f64>,
        direction: Vec3,
    ) -> Result<Self, Error> {
        let p = Path {
            range_m,
            range_rate_mps,
            amplitude_v,
            direction,
            geometry: PathGeometry::FarField,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks every field: finite values, non-negative range, unit direction
    /// vectors.
    ///
    /// # Errors
    /// [`Error::NotFinite`], [`Error::Negative`] or [`Error::NotUnitVector`].
    #[inline]
    pub fn validate(&self) -> Result<(), Error> {
        non_negative("path.range_m", self.range_m)?;
        finite("path.range_rate_mps", self.range_rate_mps)?;
        finite("path.amplitude_v", self.amplitude_v.re)?;
        finite("path.amplitude_v", self.amplitude_v.im)?;
        self.direction.check_unit("path.direction")?;
        match self.geometry {
            PathGeometry::FarField => {}
            PathGeometry::Bistatic { departure } => {
                departure.check_unit("path.departure")?;
            }
            PathGeometry::NearField {
                first_point_m,
                last_point_m,
            } => {
                first_point_m.check_finite("path.first_point_m")?;
                last_point_m.check_finite("path.last_point_m")?;
            }
        }
        Ok(())
    }

    /// Range at `t_s` seconds after the reference time, m.
    pub fn range_at_m(&self, t_s: f64) -> f64 {
        self.range_m + self.range_rate_mps * t_s
    }

    /// Half-path offset of the pair (Tx `tx`, Rx `rx`) relative to the
    /// reference pair, m: the pair's range is `range_m + offset`.
    ///
    /// Far field: `−½ (u_dep·(p_tx − p_tx0) + u_arr·(p_rx − p_rx0))`.
    /// Near field: half the difference of the exact element distances.
    /// Indices past the array's ends count as the reference element.
    pub fn half_path_offset_m(&self, array: &AntennaArray, tx: usize, rx: usize) -> f64 {
        self.tx_offset_m(array, tx) + self.rx_offset_m(array, rx)
    }

    /// The transmitter's share of the [half-path
    /// offset](Self::half_path_offset_m), m: every geometry is separable, the
    /// offset of pair `(m, n)` is `tx_offset_m(m) + rx_offset_m(n)`.
    pub fn tx_offset_m(&self, array: &AntennaArray, tx: usize) -> f64 {
        let txs = array.tx_positions_m();
        let t0 = txs[0];
        let t = txs.get(tx).copied().unwrap_or(t0);
        match self.geometry {
            PathGeometry::FarField => plane_wave_offset_m(self.direction, t - t0),
            PathGeometry::Bistatic { departure } => plane_wave_offset_m(departure, t - t0),
            PathGeometry::NearField { first_point_m, .. } => {
                0.5 * (first_point_m.distance(t) - first_point_m.distance(t0))
            }
        }
    }

    /// Departure and arrival directions of a far-field or bistatic path,
    /// whose element offsets are plane-wave ([`plane_wave_offset_m`]);
    /// `None` for a near-field path.
    pub(crate) fn plane_wave_directions(&self) -> Option<(Vec3, Vec3)> {
        match self.geometry {
            PathGeometry::FarField => Some((self.direction, self.direction)),
            PathGeometry::Bistatic { departure } => Some((departure, self.direction)),
            PathGeometry::NearField { .. } => None,
        }
    }

    /// The receiver's share of the [half-path
    /// offset](Self::half_path_offset_m), m.
    pub fn rx_offset_m(&self, array: &AntennaArray, rx: usize) -> f64 {
        let rxs = array.rx_positions_m();
        let r0 = rxs[0];
        let r = rxs.get(rx).copied().unwrap_or(r0);
        match self.geometry {
            PathGeometry::FarField | PathGeometry::Bistatic { .. } => {
                plane_wave_offset_m(self.direction, r - r0)
            }
            PathGeometry::NearField { last_point_m, .. } => {
                0.5 * (last_point_m.distance(r) - last_point_m.distance(r0))
            }
        }
    }
}

/// The plane-wave share `−½u·Δp` of the half-path offset, m, for an element
/// `relative_m` from its side's reference element and the path's direction
/// `u` on that side.
#[inline]
pub(crate) fn plane_wave_offset_m(u: Vec3, relative_m: Vec3) -> f64 {
    -0.5 * u.dot(relative_m)
}

impl Path {
    /// Smallest and largest [half-path offset](Self::half_path_offset_m)
    /// over every Tx–Rx pair of `array`, m.
    pub fn half_path_offset_range(&self, array: &AntennaArray) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        match self.plane_wave_directions() {
            Some((departure, arrival)) => {
                // Separable: −½(u_dep·Δtx + u_arr·Δrx), extremes per side.
                let side = |positions: &[Vec3], u: Vec3| {
                    let p0 = positions[0];
                    positions
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                            let d = plane_wave_offset_m(u, *p - p0);
                            (a.min(d), b.max(d))
                        })
                };
                let (t_lo, t_hi) = side(array.tx_positions_m(), departure);
                let (r_lo, r_hi) = side(array.rx_positions_m(), arrival);
                lo = t_lo + r_lo;
                hi = t_hi + r_hi;
            }
            None => {
                for e in array.virtual_elements() {
                    let d = self.half_path_offset_m(array, e.tx, e.rx);
                    lo = lo.min(d);
                    hi = hi.max(d);
                }
            }
        }
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn amp() -> Complex<f64> {
        Complex::new(1.0, 0.0)
    }

    #[test]
    fn far_field_offset_is_half_the_projected_virtual_position() {
        let lambda = 0.004;
        let a = AntennaArray::ula(2, 4, lambda).unwrap();
        let u = Vec3::from_az_el(0.3, 0.0);
        let p = Path::far_field(5.0, 0.0, amp(), u).unwrap();
        for e in a.virtual_elements() {
            let expect = -0.5 * u.dot(e.position_m);
            assert!((p.half_path_offset_m(&a, e.tx, e.rx) - expect).abs() < 1e-15);
        }
    }

    #[test]
    fn near_field_tends_to_far_field() {
        let lambda = 0.004;
        let a = AntennaArray::ula(2, 4, lambda).unwrap();
        let u = Vec3::from_az_el(-0.4, 0.1);
        let far = Path::far_field(1e4, 0.0, amp(), u).unwrap();
        let near = Path {
            geometry: PathGeometry::NearField {
                first_point_m: u * 1e4,
                last_point_m: u * 1e4,
            },
            ..far
        };
        for e in a.virtual_elements() {
            let d =
                near.half_path_offset_m(&a, e.tx, e.rx) - far.half_path_offset_m(&a, e.tx, e.rx);
            // Curvature term ~ aperture²/(2R) = (0.014)²/2e4 ≈ 1e-8 m.
            assert!(d.abs() < 2e-8, "{d}");
        }
    }

    #[test]
    fn bistatic_uses_departure_on_the_tx_side() {
        let a = AntennaArray::ula(2, 1, 0.004).unwrap();
        let p = Path {
            geometry: PathGeometry::Bistatic { departure: Vec3::Y },
            ..Path::far_field(5.0, 0.0, amp(), Vec3::X).unwrap()
        };
        // Tx 1 is at y = λ/2; departure along +y shortens the path by λ/2 → offset −λ/4.
        assert!((p.half_path_offset_m(&a, 1, 0) + 0.001).abs() < 1e-15);
    }

    #[test]
    fn offset_range_covers_every_pair() {
        let a = AntennaArray::planar(2, 2, 4, 2, 0.004).unwrap();
        let u = Vec3::from_az_el(0.7, -0.3);
        for p in [
            Path::far_field(5.0, 0.0, amp(), u).unwrap(),
            Path {
                geometry: PathGeometry::Bistatic { departure: Vec3::Y },
                ..Path::far_field(5.0, 0.0, amp(), u).unwrap()
            },
            Path {
                geometry: PathGeometry::NearField {
                    first_point_m: u * 0.3,
                    last_point_m: u * 0.3,
                },
                ..Path::far_field(0.3, 0.0, amp(), u).unwrap()
            },
        ] {
            let (lo, hi) = p.half_path_offset_range(&a);
            let all: heapless::Vec<f64, 64> = a
                .virtual_elements()
                .map(|e| p.half_path_offset_m(&a, e.tx, e.rx))
                .collect();
            let (mn, mx) = all
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(x, y), &d| {
                    (x.min(d), y.max(d))
                });
            assert!(
                (lo - mn).abs() < 1e-15 && (hi - mx).abs() < 1e-15,
                "{:?}",
                p.geometry
            );
        }
    }

    #[test]
    fn rejects_negative_range() {
        assert!(matches!(
            Path::far_field(-1.0, 0.0, amp(), Vec3::X),
            Err(Error::Negative { .. })
        ));
    }

    #[test]
    fn rejects_nan_amplitude() {
        assert!(matches!(
            Path::far_field(1.0, 0.0, Complex::new(f64::NAN, 0.0), Vec3::X),
            Err(Error::NotFinite { .. })
        ));
    }

    #[test]
    fn rejects_non_unit_direction() {
        assert!(matches!(
            Path::far_field(1.0, 0.0, amp(), Vec3::new(2.0, 0.0, 0.0)),
            Err(Error::NotUnitVector { .. })
        ));
    }
}

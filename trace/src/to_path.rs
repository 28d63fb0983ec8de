//! Traced paths turned into the core's [`Path`]s: range, exact range rate,
//! [`PathMotion`], near-field geometry, amplitude.
//!
//! # Kinematics through static mirrors
//! Reflections are isometries. For a fixed face sequence with static faces
//! the unfolded length of the pair (Tx `m`, Rx `n`) is
//! `|I(a_tx_m(t)) − a_rx_n(t)|`, `I` the composed reflection (linear part
//! `M`). With the radar translating (no rotation within a frame), position
//! `p(t)`, velocity `v`, constant acceleration `a`, the vector
//! `d(t) = a_rx0(t) − I(a_tx0(t))` has `ḋ = (1 − M)v` and the constant
//! second derivative `(1 − M)a`: the core's single-distance formulas
//! ([`distance_motion`]: `r̈`, `r⃛`, the snap bound) give the path's `R̈`,
//! `R⃛` and snap bound exactly (halved, `range = |d|/2`), and each pair's
//! `d_mn(t) = d(t) + c_mn` (constant `c_mn`) gives the pair spreads exactly.
//!
//! A path through a point scatterer (moving with `v_s`, `a_s`) is two legs
//! whose lengths are exact distances to the scatterer's images: from the Tx
//! side `I_dep⁻¹(s)` (velocity `M_depᵀv_s`), from the Rx side `I_arr(s)`
//! (velocity `M_arr v_s`). The path is exactly separable:
//! [`PathGeometry::NearField`] with those two points.
//!
//! A specular-only path is not separable (its length couples the Tx and Rx
//! element offsets). It becomes [`PathGeometry::NearField`] through virtual
//! points on the unfolded line ([`SpecularModel`]): by default each side
//! sees the other end's image at the full unfolded distance `L`
//! (`first_point = I⁻¹(a_rx0)`, `last_point = I(a_tx0)`), which reproduces
//! the exact pair offset to second order in the element offsets except for
//! the cross term `−Δr⊥·(MΔt)⊥/(2L)` (halved); the alternative puts one
//! point `q` at the middle of the unfolded segment (`last_point = q`,
//! `first_point = I⁻¹(q)`), whose curvature `1/(L/2)` on each side adds
//! `(|Δt⊥|² + |Δr⊥|²)/(4L)`. Both give the same first-order terms and the
//! range (only offsets use the points). The other pairs' offsets and offset
//! rates are compared with the exact ones and the largest differences are
//! reported ([`RadarPath::separability_error_m`],
//! [`RadarPath::separability_rate_error_mps`]) for the caller's error
//! bound. Range rates and motion come from the kinematics, never from
//! differences.
//!
//! # Amplitude
//! Specular: `P_r = P_t·G_t(û_dep)·G_r(û_arr)·(λ/(4πL))²·|Π|²`; through a
//! scatterer: `P_r = P_t G_t G_r λ² σ |Π_dep|²|Π_arr|² / ((4π)³ L_dep² L_arr²)`
//! with `σ` at the bisector of the two directions at the scatterer (as
//! [`beatsim::target`]); amplitude `√(P_r·R_load)` with the phase of `Π`
//! (times the scatterer's phase). `λ` and the Fresnel coefficients at the
//! ADC-window centre frequency; an FDM transmitter's amplitude ratio
//! re-evaluates `λ`, `σ` and `|Π|` at its carrier (the phase of `Π` at the
//! other carriers is not represented).

use beatsim::array::AntennaArray;
use beatsim::target::{DistanceMotion, distance_motion};
use beatsim::{Complex, Path, PathGeometry, PathMotion, Vec3};
use glam::DVec3;
use num_complex::Complex64;

use crate::error::Error;
use crate::image::{
    Leg, ScatterPath, SpecularPath, Traced, leg_polarization, specular_polarization,
};
use crate::scene::{Radar, Scene};

/// Where a specular path's [`PathGeometry::NearField`] points sit on the
/// unfolded line (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SpecularModel {
    /// Each side sees the other end's image at the unfolded distance `L`:
    /// exact to second order but for the Tx–Rx cross term.
    #[default]
    OppositeImages,
    /// One virtual point at the middle of the unfolded segment.
    Midpoint,
}

/// A core [`Path`] with the error of its separable model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadarPath {
    /// The path.
    pub path: Path,
    /// Largest `|exact − modelled|` half-path offset over the Tx–Rx pairs
    /// at the reference time, m (≥ 0; rounding-level for a scatterer path).
    pub separability_error_m: f64,
    /// Largest `|exact − modelled|` offset rate over the pairs, m/s (≥ 0).
    pub separability_rate_error_mps: f64,
}

impl RadarPath {
    /// The separability error over a frame whose last sample is `horizon_s`
    /// after the reference time, m: `error + rate_error·horizon`.
    pub fn separability_bound_m(&self, horizon_s: f64) -> f64 {
        self.separability_error_m + self.separability_rate_error_mps * horizon_s
    }
}

/// The core paths of everything traced, specular paths first.
///
/// # Errors
/// As [`specular_to_path`] and [`scatter_to_path`].
pub fn to_paths(scene: &Scene, traced: &Traced) -> Result<Vec<RadarPath>, Error> {
    let mut out = Vec::with_capacity(traced.specular.len() + traced.scattered.len());
    for s in &traced.specular {
        out.push(specular_to_path(scene, s)?);
    }
    for s in &traced.scattered {
        out.push(scatter_to_path(scene, s)?);
    }
    Ok(out)
}

/// Extremes of a per-element quantity against element 0's.
fn spread(values: &[f64]) -> f64 {
    values
        .iter()
        .map(|v| (v - values[0]).abs())
        .fold(0.0_f64, f64::max)
}

/// The core path of a specular path (see the [module docs](self)).
///
/// # Errors
/// [`Error::Core`] when the core rejects the path (for instance a zero
/// length) or the kinematics.
pub fn specular_to_path(scene: &Scene, traced: &SpecularPath) -> Result<RadarPath, Error> {
    specular_to_path_with(scene, traced, SpecularModel::default())
}

/// [`specular_to_path`] with the virtual points of `model`.
///
/// # Errors
/// As [`specular_to_path`].
pub fn specular_to_path_with(
    scene: &Scene,
    traced: &SpecularPath,
    model: SpecularModel,
) -> Result<RadarPath, Error> {
    let radar = scene.radar();
    let array = radar.config.array();
    let horizon = radar.frame_horizon_s();
    let (o, pl) = (radar.platform.orientation, &radar.platform);
    let i = traced.leg.reflection;
    let (txs, rxs) = (elements(radar, true), elements(radar, false));
    // d = a_rx0 − I(a_tx0), ḋ = (1 − M)v − ṫ, d̈ = (1 − M)a − ẗ, radar frame.
    let (t_rate, t_accel) = reflection_rates(&traced.leg);
    let rel = |x: DVec3| o.to_body(x);
    let vel = rel(pl.velocity_mps - i.vector(pl.velocity_mps) - t_rate);
    let acc = rel(pl.acceleration_mps2 - i.vector(pl.acceleration_mps2) - t_accel);
    let d_of = |m: usize, n: usize| rel(rxs[n] - i.point(txs[m]));
    let motion_of = |m: usize, n: usize| distance_motion(d_of(m, n), vel, acc, horizon);
    let reference = motion_of(0, 0)?;
    let mut pairs: Vec<(usize, usize, DistanceMotion)> = Vec::new();
    for m in 0..txs.len() {
        for n in 0..rxs.len() {
            pairs.push((m, n, motion_of(m, n)?));
        }
    }
    let accs: Vec<f64> = pairs.iter().map(|p| p.2.acceleration_mps2).collect();
    let jerks: Vec<f64> = pairs.iter().map(|p| p.2.jerk_mps3).collect();
    let snap = pairs
        .iter()
        .map(|p| p.2.snap_bound_mps4)
        .fold(0.0_f64, f64::max);
    // The virtual points (scene frame) and their velocities.
    let inv = i.inverse();
    let v = pl.velocity_mps;
    let ((first, first_v), (last, last_v)) = match model {
        SpecularModel::OppositeImages => (
            (inv.point(rxs[0]), inv.vector(v - t_rate)),
            (i.point(txs[0]), i.vector(v) + t_rate),
        ),
        SpecularModel::Midpoint => {
            let q = 0.5 * (i.point(txs[0]) + rxs[0]);
            let q_rate = 0.5 * (i.vector(v) + t_rate + v);
            ((inv.point(q), inv.vector(q_rate - t_rate)), (q, q_rate))
        }
    };
    let last_point = rel(last - pl.position_m);
    let first_point = rel(first - pl.position_m);
    let motion = PathMotion {
        range_acceleration_mps2: 0.5 * reference.acceleration_mps2,
        departure_rate: rel(first_v - v),
        arrival_rate: rel(last_v - v),
        pair_acceleration_spread_mps2: 0.5 * spread(&accs),
        range_jerk_mps3: 0.5 * reference.jerk_mps3,
        pair_jerk_spread_mps3: 0.5 * spread(&jerks),
        range_snap_bound_mps4: 0.5 * snap,
    };
    let o = radar.platform.orientation;
    let (p_tx, p_rx) = (
        o.to_parent(radar.tx_polarization),
        o.to_parent(radar.rx_polarization),
    );
    let amplitude_at = |frequency_hz: f64| -> Complex64 {
        let lambda = radar.wave_speed_mps() / frequency_hz;
        let pi = specular_polarization(&traced.leg, p_tx, p_rx, frequency_hz)
            .unwrap_or(Complex64::new(0.0, 0.0));
        let spread_loss = lambda / (4.0 * std::f64::consts::PI * reference.distance_m);
        let power = radar.config.front_end().tx_power_w()
            * radar.tx_pattern.gain(traced.departure)
            * radar.rx_pattern.gain(traced.arrival)
            * spread_loss
            * spread_loss;
        pi * radar.config.front_end().amplitude_v(power)
    };
    let amplitude_v = amplitude_at(radar.carrier_hz());
    let path = Path {
        range_m: 0.5 * reference.distance_m,
        range_rate_mps: 0.5 * reference.rate_mps,
        amplitude_v: Complex::new(amplitude_v.re, amplitude_v.im),
        direction: traced.arrival,
        geometry: PathGeometry::NearField {
            first_point_m: first_point,
            last_point_m: last_point,
        },
        motion,
        tx_amplitude_ratios: carrier_ratios(radar, amplitude_v, &|m| {
            amplitude_at(radar.tx_carrier_hz(m))
        }),
    };
    path.validate()?;
    let exact = pairs
        .iter()
        .map(|(m, n, dm)| {
            (
                *m,
                *n,
                0.5 * (dm.distance_m - reference.distance_m),
                0.5 * (dm.rate_mps - reference.rate_mps),
            )
        })
        .collect::<Vec<_>>();
    Ok(with_separability(path, array, &exact))
}

/// First and second time derivatives of the translation `t` of a leg's
/// composed reflection `I(x) = M x + t` when its faces move: each mirror
/// `R_j(x) = x − 2(n̂_j·x − o_j)n̂_j` has its plane offset `o_j` move with
/// the normal velocity `n̂_j·v_j` of its material point at the reflection
/// point, so `ṫ_j = M_j ṫ_{j−1} + 2(n̂_j·v_j)n̂_j` (and the same with the
/// accelerations). By Fermat's principle the reflection point's sliding
/// adds nothing to the first derivative: the range rate is exact for any
/// rigid motion, rotation included; the turning of a rotating face's normal
/// within the frame is left out of `ẗ`.
fn reflection_rates(leg: &Leg) -> (DVec3, DVec3) {
    let (mut rate, mut accel) = (DVec3::ZERO, DVec3::ZERO);
    for b in &leg.bounces {
        let n = b.normal;
        let mirror = |x: DVec3| x - 2.0 * n.dot(x) * n;
        rate = mirror(rate) + 2.0 * n.dot(b.velocity_mps) * n;
        accel = mirror(accel) + 2.0 * n.dot(b.acceleration_mps2) * n;
    }
    (rate, accel)
}

/// Scene positions of the Tx (`tx = true`) or Rx elements at the reference
/// time.
fn elements(radar: &Radar, tx: bool) -> Vec<DVec3> {
    let array = radar.config.array();
    let e = if tx {
        array.tx_positions_m()
    } else {
        array.rx_positions_m()
    };
    e.iter()
        .map(|x| radar.platform.position_m + radar.platform.orientation.to_parent(*x))
        .collect()
}

/// `Path::tx_amplitude_ratios` from the amplitude of each Tx's echo at its
/// carrier (`amplitude_of_tx(m)`; only FDM carriers are evaluated).
fn carrier_ratios(
    radar: &Radar,
    reference: Complex64,
    amplitude_of_tx: &dyn Fn(usize) -> Complex64,
) -> [f32; beatsim::array::MAX_TX] {
    let mut ratios = Path::EQUAL_CARRIERS;
    if reference.norm() > 0.0 {
        for (m, r) in ratios
            .iter_mut()
            .enumerate()
            .take(radar.config.array().num_tx())
            .skip(1)
        {
            if radar.config.mimo().carrier_offset_hz(m) != 0.0 {
                *r = (amplitude_of_tx(m).norm() / reference.norm()) as f32;
            }
        }
    }
    ratios
}

/// The record with the largest differences between the exact pair offsets
/// and rates `(m, n, offset, rate)` and the path's separable model.
fn with_separability(
    path: Path,
    array: &AntennaArray,
    exact: &[(usize, usize, f64, f64)],
) -> RadarPath {
    let (mut err, mut rate_err) = (0.0_f64, 0.0_f64);
    for &(m, n, offset, rate) in exact {
        err = err.max((path.half_path_offset_m(array, m, n) - offset).abs());
        rate_err = rate_err.max((path.half_path_offset_rate_mps(array, m, n) - rate).abs());
    }
    RadarPath {
        path,
        separability_error_m: err,
        separability_rate_error_mps: rate_err,
    }
}

/// The core path of a path through a point scatterer (see the [module
/// docs](self)).
///
/// # Errors
/// [`Error::OutOfRange`] for a scatterer index past the scene's,
/// [`Error::Core`] for an RCS the core rejects or an invalid path (the
/// scatterer's image on an antenna).
pub fn scatter_to_path(scene: &Scene, traced: &ScatterPath) -> Result<RadarPath, Error> {
    let radar = scene.radar();
    let o = radar.platform.orientation;
    let target = scene
        .scatterers()
        .get(traced.scatterer)
        .ok_or(Error::OutOfRange {
            what: "scatter path scatterer index",
            allowed: "an index into the scene's scatterers",
        })?;
    let s = target.position_m;
    // The scatterer's images: seen from the Tx side and from the Rx side.
    // Moving faces translate the images: I_dep⁻¹(s) = Mᵀ(s − t) moves at
    // Mᵀ(v_s − ṫ), I_arr(s) = M s + t at M v_s + ṫ.
    let (dep_rate, dep_accel) = reflection_rates(&traced.departure_leg);
    let (arr_rate, arr_accel) = reflection_rates(&traced.arrival_leg);
    let to_tx = traced.departure_leg.reflection.inverse();
    let to_rx = traced.arrival_leg.reflection;
    let first = SeenPoint {
        position_m: to_tx.point(s),
        velocity_mps: to_tx.vector(target.velocity_mps - dep_rate),
        acceleration_mps2: to_tx.vector(target.acceleration_mps2 - dep_accel),
    };
    let last = SeenPoint {
        position_m: to_rx.point(s),
        velocity_mps: to_rx.vector(target.velocity_mps) + arr_rate,
        acceleration_mps2: to_rx.vector(target.acceleration_mps2) + arr_accel,
    };
    // σ for the incidence along the bisector of the directions from the
    // scatterer to its two neighbours on the path, in its body frame.
    let towards = |p: DVec3| (p - s).try_normalize();
    let (prev, next) = traced.neighbours_m();
    let degenerate = Error::Core(beatsim::Error::Inconsistent {
        what: "scatterer coincides with a neighbouring interaction point",
    });
    let (w_in, w_out) = (
        towards(prev).ok_or(degenerate.clone())?,
        towards(next).ok_or(degenerate)?,
    );
    let incidence = target
        .orientation
        .to_body((w_in + w_out).try_normalize().unwrap_or(w_out));
    let (p_tx, p_rx) = (
        o.to_parent(radar.tx_polarization),
        o.to_parent(radar.rx_polarization),
    );
    let back = traced.arrival_leg.reversed();
    let amplitude_at = |frequency_hz: f64, l_dep: f64, l_arr: f64| -> Result<Complex64, Error> {
        let lambda = radar.wave_speed_mps() / frequency_hz;
        let zero = Complex64::new(0.0, 0.0);
        let pi_dep = leg_polarization(&traced.departure_leg, p_tx, frequency_hz).unwrap_or(zero);
        let pi_arr = leg_polarization(&back, p_rx, frequency_hz).unwrap_or(zero);
        let sigma = target.rcs.try_rcs_m2(incidence, lambda)?;
        let power = bistatic_power_w(
            radar,
            traced.departure,
            traced.arrival,
            lambda,
            sigma,
            l_dep,
            l_arr,
        );
        let phase = Complex64::from_polar(1.0, target.scattering_phase_rad);
        Ok(pi_dep * pi_arr * phase * radar.config.front_end().amplitude_v(power))
    };
    separable_path(radar, first, last, traced.arrival, &amplitude_at)
}

/// The bistatic radar equation, W: `P_t·G_t(departure)·G_r(arrival)·λ²·σ /
/// ((4π)³·L_dep²·L_arr²)`, the patterns at the radar-frame departure and
/// arrival directions, `L_dep`, `L_arr` the unfolded lengths of the two
/// legs, m.
pub(crate) fn bistatic_power_w(
    radar: &Radar,
    departure: DVec3,
    arrival: DVec3,
    wavelength_m: f64,
    sigma_m2: f64,
    l_dep_m: f64,
    l_arr_m: f64,
) -> f64 {
    let four_pi = 4.0 * std::f64::consts::PI;
    radar.config.front_end().tx_power_w()
        * radar.tx_pattern.gain(departure)
        * radar.rx_pattern.gain(arrival)
        * wavelength_m
        * wavelength_m
        * sigma_m2
        / (four_pi * four_pi * four_pi * l_dep_m * l_dep_m * l_arr_m * l_arr_m)
}

/// A point as one side of the radar sees it, scene frame: position (m),
/// velocity (m/s) and constant acceleration (m/s²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SeenPoint {
    /// Position, m.
    pub position_m: DVec3,
    /// Velocity, m/s.
    pub velocity_mps: DVec3,
    /// Acceleration, m/s².
    pub acceleration_mps2: DVec3,
}

/// The core path of an exactly separable echo: every Tx element's leg is
/// its distance to `first`, every Rx element's leg its distance to `last`
/// ([`PathGeometry::NearField`] with those points). `amplitude_at(f, L_dep,
/// L_arr)` is the echo's complex amplitude at carrier `f` for the
/// reference elements' leg lengths; `arrival` is the path's radar-frame
/// arrival direction.
pub(crate) fn separable_path(
    radar: &Radar,
    first: SeenPoint,
    last: SeenPoint,
    arrival: DVec3,
    amplitude_at: &dyn Fn(f64, f64, f64) -> Result<Complex64, Error>,
) -> Result<RadarPath, Error> {
    let array = radar.config.array();
    let horizon = radar.frame_horizon_s();
    let pl = &radar.platform;
    let o = pl.orientation;
    let rel = |x: DVec3| o.to_body(x);
    let first_p = rel(first.position_m - pl.position_m);
    let last_p = rel(last.position_m - pl.position_m);
    let first_v = rel(first.velocity_mps - pl.velocity_mps);
    let last_v = rel(last.velocity_mps - pl.velocity_mps);
    let first_a = rel(first.acceleration_mps2 - pl.acceleration_mps2);
    let last_a = rel(last.acceleration_mps2 - pl.acceleration_mps2);
    let side = |point: Vec3, v: Vec3, a: Vec3, elements: &[Vec3]| {
        elements
            .iter()
            .map(|e| distance_motion(point - *e, v, a, horizon))
            .collect::<Result<Vec<_>, _>>()
    };
    let tx_side = side(first_p, first_v, first_a, array.tx_positions_m())?;
    let rx_side = side(last_p, last_v, last_a, array.rx_positions_m())?;
    let (t0, r0) = (tx_side[0], rx_side[0]);
    let of = |side: &[DistanceMotion], f: fn(&DistanceMotion) -> f64| {
        side.iter().map(f).collect::<Vec<f64>>()
    };
    let max_snap = |side: &[DistanceMotion]| {
        side.iter()
            .map(|m| m.snap_bound_mps4)
            .fold(0.0_f64, f64::max)
    };
    let motion = PathMotion {
        range_acceleration_mps2: 0.5 * (t0.acceleration_mps2 + r0.acceleration_mps2),
        departure_rate: first_v,
        arrival_rate: last_v,
        pair_acceleration_spread_mps2: 0.5
            * (spread(&of(&tx_side, |m| m.acceleration_mps2))
                + spread(&of(&rx_side, |m| m.acceleration_mps2))),
        range_jerk_mps3: 0.5 * (t0.jerk_mps3 + r0.jerk_mps3),
        pair_jerk_spread_mps3: 0.5
            * (spread(&of(&tx_side, |m| m.jerk_mps3)) + spread(&of(&rx_side, |m| m.jerk_mps3))),
        range_snap_bound_mps4: 0.5 * (max_snap(&tx_side) + max_snap(&rx_side)),
    };
    let (l_dep, l_arr) = (t0.distance_m, r0.distance_m);
    let amplitude_v = amplitude_at(radar.carrier_hz(), l_dep, l_arr)?;
    let mut carriers = Vec::with_capacity(array.num_tx());
    for m in 0..array.num_tx() {
        carriers.push(amplitude_at(radar.tx_carrier_hz(m), l_dep, l_arr)?);
    }
    let path = Path {
        range_m: 0.5 * (l_dep + l_arr),
        range_rate_mps: 0.5 * (t0.rate_mps + r0.rate_mps),
        amplitude_v: Complex::new(amplitude_v.re, amplitude_v.im),
        direction: arrival,
        geometry: PathGeometry::NearField {
            first_point_m: first_p,
            last_point_m: last_p,
        },
        motion,
        tx_amplitude_ratios: carrier_ratios(radar, amplitude_v, &|m| carriers[m]),
    };
    path.validate()?;
    let mut exact = Vec::with_capacity(tx_side.len() * rx_side.len());
    for (m, tm) in tx_side.iter().enumerate() {
        for (n, rn) in rx_side.iter().enumerate() {
            exact.push((
                m,
                n,
                0.5 * (tm.distance_m - t0.distance_m + rn.distance_m - r0.distance_m),
                0.5 * (tm.rate_mps - t0.rate_mps + rn.rate_mps - r0.rate_mps),
            ));
        }
    }
    Ok(with_separability(path, array, &exact))
}

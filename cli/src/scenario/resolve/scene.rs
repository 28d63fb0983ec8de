//! The scene the radar sees: the platform's motion and orientation, the
//! point targets (position, velocity, orientation, RCS model) and the
//! explicit paths (range, range rate, direction, strength).

use beatsim::Complex;
use beatsim::frontend::FrontEnd;
use beatsim::geometry::{Orientation, RadarVec3, Vec3};
use beatsim::rcs::RcsModel;
use beatsim::target::PointTarget;

use super::{MAX_POSITION_M, MAX_SPEED_MPS, core_err, fields_of};
use crate::scenario::check::{Ctx, KeyPath, join};
use crate::scenario::error::ScenarioError;
use crate::scenario::file;
use crate::scenario::locate::Key;
use crate::scenario::model::{NamedPath, NamedTarget};
use beatsim_trace::{Interpolation, Trajectory, Waypoint};

use Key::{Field as F, Index as I};

/// Largest |cos| of the angle between an orientation's `x_axis` and
/// `y_axis`: they must be orthogonal to this tolerance (the y axis is then
/// re-orthogonalised exactly).
pub const AXES_COS_TOLERANCE: f64 = 1e-6;

/// Largest angular velocity of an object, degrees per second.
pub const MAX_ANGULAR_VELOCITY_DPS: f64 = 1e5;

/// The `interpolation` names, in [`Interpolation`] order.
pub const INTERPOLATIONS: [&str; 2] = ["linear", "catmull_rom"];

/// The trajectory fields of `[platform]` and `[[objects]]`.
pub(super) struct TrajectoryFields<'a> {
    /// `position_m`.
    pub position_m: Option<[f64; 3]>,
    /// `velocity_mps`.
    pub velocity_mps: Option<[f64; 3]>,
    /// `angular_velocity_dps` (objects only).
    pub angular_velocity_dps: Option<[f64; 3]>,
    /// `orientation`.
    pub orientation: Option<&'a file::Orientation>,
    /// `waypoints`.
    pub waypoints: Option<&'a [file::Waypoint]>,
    /// `interpolation`.
    pub interpolation: Option<&'a String>,
}

/// A trajectory from `position_m`, `velocity_mps` (and
/// `angular_velocity_dps`) at constant rates, or through `waypoints`
/// (each with an optional orientation, `orientation` by default) joined as
/// `interpolation` says.
pub(super) fn trajectory(
    ctx: &Ctx<'_>,
    base: &[Key],
    f: TrajectoryFields<'_>,
) -> Result<Trajectory, ScenarioError> {
    let axes = orientation(ctx, &join(base, &[F("orientation")]), f.orientation)?;
    let Some(wps) = f.waypoints else {
        ctx.forbidden(
            base,
            "interpolation",
            &f.interpolation,
            "it joins waypoints",
        )?;
        let position = ctx.bounded3(
            &join(base, &[F("position_m")]),
            f.position_m.unwrap_or([0.0; 3]),
            MAX_POSITION_M,
            " m",
        )?;
        let velocity = ctx.bounded3(
            &join(base, &[F("velocity_mps")]),
            f.velocity_mps.unwrap_or([0.0; 3]),
            MAX_SPEED_MPS,
            " m/s",
        )?;
        let spin = ctx.bounded3(
            &join(base, &[F("angular_velocity_dps")]),
            f.angular_velocity_dps.unwrap_or([0.0; 3]),
            MAX_ANGULAR_VELOCITY_DPS,
            " deg/s",
        )?;
        let spin = Vec3::from_array(spin) * (std::f64::consts::PI / 180.0);
        return Trajectory::constant(
            Vec3::from_array(position),
            Vec3::from_array(velocity),
            axes.to_quat(),
            spin,
        )
        .map_err(|e| ctx.err(base, format!("the trajectory is invalid: {e}"), None));
    };
    let why = "the waypoints set the pose and its rates";
    ctx.forbidden(base, "position_m", &f.position_m, why)?;
    ctx.forbidden(base, "velocity_mps", &f.velocity_mps, why)?;
    ctx.forbidden(base, "angular_velocity_dps", &f.angular_velocity_dps, why)?;
    let wpath = join(base, &[F("waypoints")]);
    if wps.is_empty() {
        return Err(ctx.err(
            &wpath,
            "waypoints is empty".into(),
            Some("give at least one { time_s, position_m }".into()),
        ));
    }
    let interpolation = match f.interpolation {
        Some(name) => {
            match ctx.one_of(&join(base, &[F("interpolation")]), name, &INTERPOLATIONS)? {
                0 => Interpolation::Linear,
                _ => Interpolation::CatmullRom,
            }
        }
        None => Interpolation::Linear,
    };
    let mut list: Vec<Waypoint> = Vec::with_capacity(wps.len());
    for (i, wpt) in wps.iter().enumerate() {
        let e = join(&wpath, &[I(i)]);
        let t = ctx.finite(&join(&e, &[F("time_s")]), wpt.time_s)?;
        if let Some(prev) = list.last() {
            if t <= prev.time_s {
                return Err(ctx.err(
                    &join(&e, &[F("time_s")]),
                    format!(
                        "waypoint time {t} s does not follow the previous {} s",
                        prev.time_s
                    ),
                    Some("waypoint times must be strictly increasing".into()),
                ));
            }
        }
        let p = ctx.bounded3(
            &join(&e, &[F("position_m")]),
            wpt.position_m,
            MAX_POSITION_M,
            " m",
        )?;
        let q = match &wpt.orientation {
            Some(o) => orientation(ctx, &join(&e, &[F("orientation")]), Some(o))?,
            None => axes,
        };
        list.push(Waypoint {
            time_s: t,
            position_m: Vec3::from_array(p),
            orientation: q.to_quat(),
        });
    }
    Trajectory::waypoints(list, interpolation)
        .map_err(|e| ctx.err(&wpath, format!("the waypoints are invalid: {e}"), None))
}

/// The platform's trajectory and its `orientation` (from `position_m` at `velocity_mps`, or
/// through `waypoints`).
pub(super) fn platform(
    ctx: &Ctx<'_>,
    ps: Option<&file::Platform>,
) -> Result<(Trajectory, Orientation), ScenarioError> {
    let ps = ps.cloned().unwrap_or_default();
    let axes = orientation(
        ctx,
        &[F("platform"), F("orientation")],
        ps.orientation.as_ref(),
    )?;
    let t = trajectory(
        ctx,
        &[F("platform")],
        TrajectoryFields {
            position_m: ps.position_m,
            velocity_mps: ps.velocity_mps,
            angular_velocity_dps: None,
            orientation: ps.orientation.as_ref(),
            waypoints: ps.waypoints.as_deref(),
            interpolation: ps.interpolation.as_ref(),
        },
    )?;
    Ok((t, axes))
}

/// The point targets at t = 0, named `target i` where the file gives no
/// name.
pub(super) fn targets(
    ctx: &Ctx<'_>,
    list: &[file::Target],
) -> Result<Vec<NamedTarget>, ScenarioError> {
    let mut targets = Vec::new();
    for (i, t) in list.iter().enumerate() {
        let tp_: KeyPath = vec![F("targets"), I(i)];
        let position = ctx.bounded3(
            &join(&tp_, &[F("position_m")]),
            t.position_m,
            MAX_POSITION_M,
            " m",
        )?;
        let velocity = ctx.bounded3(
            &join(&tp_, &[F("velocity_mps")]),
            t.velocity_mps.unwrap_or([0.0; 3]),
            MAX_SPEED_MPS,
            " m/s",
        )?;
        let phase = ctx.finite(
            &join(&tp_, &[F("scattering_phase_deg")]),
            t.scattering_phase_deg.unwrap_or(0.0),
        )?;
        let o = orientation(
            ctx,
            &join(&tp_, &[F("orientation")]),
            t.orientation.as_ref(),
        )?;
        let rcs = rcs(ctx, &join(&tp_, &[F("rcs")]), &t.rcs)?;
        targets.push(NamedTarget {
            name: t.name.clone().unwrap_or_else(|| format!("target {i}")),
            target: PointTarget {
                position_m: Vec3::from_array(position),
                velocity_mps: Vec3::from_array(velocity),
                acceleration_mps2: Vec3::ZERO,
                orientation: o,
                rcs,
                scattering_phase_rad: phase.to_radians(),
            },
        });
    }
    Ok(targets)
}

/// The explicit paths at t = 0, named `path i` where the file gives no
/// name; a strength in dBm becomes volts through `front_end`.
pub(super) fn paths(
    ctx: &Ctx<'_>,
    list: &[file::ExplicitPath],
    front_end: &FrontEnd,
) -> Result<Vec<NamedPath>, ScenarioError> {
    let mut paths = Vec::new();
    for (i, p) in list.iter().enumerate() {
        let base: KeyPath = vec![F("paths"), I(i)];
        let pat = |f: &'static str| join(&base, &[F(f)]);
        let range = ctx.non_negative(&pat("range_m"), p.range_m)?;
        let rate = ctx.finite(&pat("range_rate_mps"), p.range_rate_mps.unwrap_or(0.0))?;
        let az = ctx.within(
            &pat("azimuth_deg"),
            p.azimuth_deg.unwrap_or(0.0),
            -180.0,
            180.0,
            "°",
        )?;
        let el = ctx.within(
            &pat("elevation_deg"),
            p.elevation_deg.unwrap_or(0.0),
            -90.0,
            90.0,
            "°",
        )?;
        let magnitude = match (p.amplitude_v, p.received_power_dbm) {
            (Some(a), None) => ctx.non_negative(&pat("amplitude_v"), a)?,
            (None, Some(dbm)) => {
                let dbm = ctx.within(&pat("received_power_dbm"), dbm, -300.0, 100.0, " dBm")?;
                front_end.amplitude_v(10f64.powf(dbm / 10.0) * 1e-3)
            }
            (None, None) => {
                return Err(ctx.err(
                    &base,
                    "the path needs its strength".into(),
                    Some("give `amplitude_v` (V) or `received_power_dbm`".into()),
                ));
            }
            (Some(_), Some(_)) => {
                return Err(ctx.err(
                    &pat("received_power_dbm"),
                    "both `amplitude_v` and `received_power_dbm` are given".into(),
                    Some("give exactly one of them".into()),
                ));
            }
        };
        let phase = ctx.finite(&pat("phase_deg"), p.phase_deg.unwrap_or(0.0))?;
        paths.push(NamedPath {
            name: p.name.clone().unwrap_or_else(|| format!("path {i}")),
            range_m: range,
            range_rate_mps: rate,
            direction: Vec3::from_az_el(az.to_radians(), el.to_radians()),
            amplitude_v: Complex::from_polar(magnitude, phase.to_radians()),
        });
    }
    Ok(paths)
}

/// An orientation from yaw/pitch/roll or from two orthogonal body axes;
/// identity when absent.
pub(super) fn orientation(
    ctx: &Ctx<'_>,
    base: &[Key],
    o: Option<&file::Orientation>,
) -> Result<Orientation, ScenarioError> {
    let Some(o) = o else {
        return Ok(Orientation::IDENTITY);
    };
    let angles = o.yaw_deg.is_some() || o.pitch_deg.is_some() || o.roll_deg.is_some();
    match (angles, o.x_axis, o.y_axis) {
        (false, Some(x), Some(y)) => {
            let x = Vec3::from_array(ctx.finite3(&join(base, &[F("x_axis")]), x)?);
            let y = Vec3::from_array(ctx.finite3(&join(base, &[F("y_axis")]), y)?);
            let cos = x.dot(y) / (x.length() * y.length());
            if cos.abs() > AXES_COS_TOLERANCE {
                return Err(ctx.err(
                    &join(base, &[F("y_axis")]),
                    format!(
                        "x_axis and y_axis are {:.6}° apart, not orthogonal",
                        cos.clamp(-1.0, 1.0).acos().to_degrees()
                    ),
                    Some(format!(
                        "the body axes must be orthogonal (|cos| of their angle at most {AXES_COS_TOLERANCE})"
                    )),
                ));
            }
            Orientation::from_axes(x, y).map_err(|e| {
                ctx.err(
                    base,
                    format!("the axes do not define an orientation: {e}"),
                    Some("x_axis and y_axis must be non-zero and orthogonal".into()),
                )
            })
        }
        (true, None, None) => {
            let a = |f: &'static str, v: Option<f64>| {
                ctx.finite(&join(base, &[F(f)]), v.unwrap_or(0.0))
            };
            Ok(Orientation::from_yaw_pitch_roll(
                a("yaw_deg", o.yaw_deg)?.to_radians(),
                a("pitch_deg", o.pitch_deg)?.to_radians(),
                a("roll_deg", o.roll_deg)?.to_radians(),
            ))
        }
        (false, None, None) => Ok(Orientation::IDENTITY),
        _ => Err(ctx.err(
            base,
            "the orientation mixes or half-gives its two forms".into(),
            Some("give either yaw_deg/pitch_deg/roll_deg, or both x_axis and y_axis".into()),
        )),
    }
}

/// The RCS model of a target and its parameters.
fn rcs(ctx: &Ctx<'_>, base: &[Key], r: &file::Rcs) -> Result<RcsModel, ScenarioError> {
    let models = [
        "constant",
        "sphere",
        "flat_plate",
        "trihedral",
        "octahedral",
        "ellipsoid",
    ];
    let kind = ctx.one_of(&join(base, &[F("model")]), &r.model, &models)?;
    let given = [
        ("rcs_m2", r.rcs_m2.is_some()),
        ("rcs_dbsm", r.rcs_dbsm.is_some()),
        ("radius_m", r.radius_m.is_some()),
        ("width_m", r.width_m.is_some()),
        ("height_m", r.height_m.is_some()),
        ("edge_m", r.edge_m.is_some()),
        ("a_m", r.a_m.is_some()),
        ("b_m", r.b_m.is_some()),
        ("c_m", r.c_m.is_some()),
    ];
    let fields: &[&str] = match kind {
        0 => &["rcs_m2", "rcs_dbsm"],
        1 => &["radius_m"],
        2 => &["width_m", "height_m"],
        3 | 4 => &["edge_m"],
        _ => &["a_m", "b_m", "c_m"],
    };
    ctx.only(base, &given, fields, &fields_of("model", &r.model, fields))?;
    let why = format!("for model = \"{}\"", r.model);
    let len = |f: &'static str, v: &Option<f64>| -> Result<f64, ScenarioError> {
        let v = ctx.required(base, f, v, &why)?;
        ctx.positive(&join(base, &[F(f)]), v)
    };
    let map = |e: beatsim::Error| core_err(ctx, base, e);
    match kind {
        0 => {
            let m2 = match (r.rcs_m2, r.rcs_dbsm) {
                (Some(v), None) => ctx.non_negative(&join(base, &[F("rcs_m2")]), v)?,
                (None, Some(db)) => 10f64.powf(
                    ctx.within(&join(base, &[F("rcs_dbsm")]), db, -200.0, 100.0, " dBsm")? / 10.0,
                ),
                _ => {
                    return Err(ctx.err(
                        base,
                        "a constant RCS needs its value".into(),
                        Some("give exactly one of `rcs_m2` and `rcs_dbsm`".into()),
                    ));
                }
            };
            RcsModel::constant(m2).map_err(map)
        }
        1 => RcsModel::sphere(len("radius_m", &r.radius_m)?).map_err(map),
        2 => RcsModel::flat_plate(len("width_m", &r.width_m)?, len("height_m", &r.height_m)?)
            .map_err(map),
        3 => RcsModel::trihedral(len("edge_m", &r.edge_m)?).map_err(map),
        4 => RcsModel::octahedral(len("edge_m", &r.edge_m)?).map_err(map),
        _ => RcsModel::ellipsoid(
            len("a_m", &r.a_m)?,
            len("b_m", &r.b_m)?,
            len("c_m", &r.c_m)?,
        )
        .map_err(map),
    }
}

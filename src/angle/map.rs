//! Range-angle maps from a range-transformed virtual cube.

use num_complex::Complex;
use num_traits::Float;

use super::covariance::{covariance_at_range_bin, forward_backward_average};
use super::spectrum::{bartlett_spectrum, capon_scratch_len, capon_spectrum};
use super::steering::{ScanGrid, Steering};
use crate::error::{Error, buffer_len, checked_size};
use crate::mimo::CubeShape;

type C64 = Complex<f64>;

/// Which beamformer a range-angle map uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Beamformer {
    /// Conventional beamformer, `aᴴRa/N²`.
    Bartlett,
    /// Capon/MVDR with diagonal loading `δ = loading·tr(R)/N`.
    Capon {
        /// Loading as a fraction of the average channel power `tr(R)/N`.
        loading: f64,
    },
}

/// Options of [`range_angle_map`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeAngleOptions {
    /// The beamformer.
    pub beamformer: Beamformer,
    /// Apply [`forward_backward_average`] to each bin's covariance
    /// (centro-symmetric arrays only).
    pub forward_backward: bool,
}

impl Default for RangeAngleOptions {
    /// Capon with loading 10⁻², no forward–backward averaging.
    fn default() -> Self {
        RangeAngleOptions {
            beamformer: Beamformer::Capon { loading: 1e-2 },
            forward_backward: false,
        }
    }
}

/// Scratch length (complex elements) of [`range_angle_map`]:
/// `N²` for the covariance plus [`capon_scratch_len`]`(N)`.
pub const fn range_angle_scratch_len(channels: usize) -> usize {
    channels
        .saturating_mul(channels)
        .saturating_add(capon_scratch_len(channels))
}

/// Range-angle map: for every range bin `k` of a virtual cube
/// `[chirp][virtual channel][range bin]` that has already been range
/// transformed, the sample covariance over the chirps
/// ([`covariance_at_range_bin`]) and its Bartlett or Capon spectrum over the
/// azimuths `azimuths_deg` (degrees, elevation 0), into
/// `out[k·n_az + i_az]` (power, linear).
///
/// Each bin is independent, so a caller can run it on a sub-range of bins by
/// passing a sub-cube. The channel count of `shape` must be the steering's N.
///
/// # Errors
/// [`Error::BufferSize`] for a wrong cube, scratch or output length, or a
/// `shape.channels` different from the steering's N; [`Error::ZeroCount`]
/// for no chirp or no range bin; as [`covariance_at_range_bin`],
/// [`forward_backward_average`], [`bartlett_spectrum`] and
/// [`capon_spectrum`] (a NaN sample is [`Error::NotFinite`]).
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, Complex};
/// use beatsim::angle::{range_angle_map, range_angle_scratch_len, Beamformer, RangeAngleOptions, Steering};
/// use beatsim::mimo::CubeShape;
/// let lambda = 0.004;
/// let array = AntennaArray::ula(1, 4, lambda).unwrap();
/// let s = Steering::new(&array, lambda).unwrap();
/// // 2 chirps, 4 channels, 3 range bins; a plane wave from 20° in bin 1.
/// let shape = CubeShape { chirps: 2, channels: 4, samples: 3 };
/// let mut a = [Complex::new(0.0, 0.0); 4];
/// s.vector_az_el_deg(20.0, 0.0, &mut a).unwrap();
/// let mut cube = vec![Complex::new(0.0, 0.0); shape.len()];
/// for l in 0..2 { for c in 0..4 { cube[shape.index(l, c, 1)] = a[c]; } }
/// let az = [0.0, 20.0];
/// let mut scratch = vec![Complex::new(0.0, 0.0); range_angle_scratch_len(4)];
/// let mut map = [0.0; 6];
/// let opts = RangeAngleOptions { beamformer: Beamformer::Bartlett, forward_backward: false };
/// range_angle_map(&s, &cube, shape, opts, &az, &mut scratch, &mut map).unwrap();
/// assert!((map[3] - 1.0).abs() < 1e-12 && map[2] < 0.5 && map[1] == 0.0);
/// ```
pub fn range_angle_map<F: Float>(
    steering: &Steering<'_>,
    cube: &[Complex<F>],
    shape: CubeShape,
    options: RangeAngleOptions,
    azimuths_deg: &[f64],
    scratch: &mut [C64],
    out: &mut [f64],
) -> Result<(), Error> {
    let n = steering.channels();
    buffer_len("cube channels", n, shape.channels)?;
    if shape.chirps == 0 {
        return Err(Error::ZeroCount {
            parameter: "chirps",
        });
    }
    if shape.samples == 0 {
        return Err(Error::ZeroCount {
            parameter: "range bins",
        });
    }
    buffer_len("cube", shape.len(), cube.len())?;
    buffer_len("scratch", range_angle_scratch_len(n), scratch.len())?;
    let grid = ScanGrid::azimuth_cut(azimuths_deg);
    grid.validate()?;
    let n_az = azimuths_deg.len();
    let out_len = checked_size("range-angle map", &[shape.samples, n_az])?;
    buffer_len("range-angle map", out_len, out.len())?;
    let (r, work) = scratch.split_at_mut(n * n);
    for (bin, row) in out.chunks_exact_mut(n_az).enumerate() {
        covariance_at_range_bin(cube, shape, bin, r)?;
        if options.forward_backward {
            forward_backward_average(steering.array(), r)?;
        }
        match options.beamformer {
            Beamformer::Bartlett => bartlett_spectrum(steering, r, grid, &mut work[..n], row)?,
            Beamformer::Capon { loading } => {
                capon_spectrum(steering, r, loading, grid, work, row)?;
            }
        }
    }
    Ok(())
}

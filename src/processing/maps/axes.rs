//! Physical axes of the FFT maps, from the radar configuration.

use crate::config::RadarConfig;
use crate::error::{Error, buffer_len};
use crate::waveform::VelocityFigures;

/// An evenly spaced axis: `value(i) = first + i·step` for `i < len`.
///
/// # Examples
/// ```
/// use beatsim::processing::maps::LinearAxis;
/// let a = LinearAxis { first: -2.0, step: 0.5, len: 8 };
/// assert_eq!(a.value(4), 0.0);
/// assert_eq!(a.nearest_index(0.6), Some(5));
/// assert_eq!(a.nearest_index(9.0), None);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearAxis {
    /// Value at index 0.
    pub first: f64,
    /// Spacing between neighbouring indices.
    pub step: f64,
    /// Number of points.
    pub len: usize,
}

impl LinearAxis {
    /// `first + index·step` (also past the end, as an extrapolation).
    pub fn value(&self, index: usize) -> f64 {
        self.first + index as f64 * self.step
    }

    /// Fractional index of `value`: `(value − first)/step`.
    pub fn position(&self, value: f64) -> f64 {
        (value - self.first) / self.step
    }

    /// Index of the point nearest `value`, `None` when it is more than half
    /// a step outside the axis (or NaN).
    pub fn nearest_index(&self, value: f64) -> Option<usize> {
        let p = libm::round(self.position(value));
        (p >= 0.0 && p < self.len as f64).then_some(p as usize)
    }

    /// Writes every value into `out`.
    ///
    /// # Errors
    /// [`Error::BufferSize`] unless `out.len() == self.len`.
    pub fn fill(&self, out: &mut [f64]) -> Result<(), Error> {
        buffer_len("axis", self.len, out.len())?;
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.value(i);
        }
        Ok(())
    }

    /// Every value, as a vector.
    #[cfg(feature = "alloc")]
    pub fn to_vec(&self) -> alloc::vec::Vec<f64> {
        (0..self.len).map(|i| self.value(i)).collect()
    }
}

/// Range axis of a range FFT of `fft_len` points, m: bin `k` is at
/// `k·Δr·Ns/N_fft` (complex sampling: every bin is a positive beat
/// frequency `k·fs/N_fft`, range `c·f_b/(2μ)`).
///
/// # Errors
/// [`Error::ZeroCount`] for `fft_len = 0`.
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Waveform, WaveformSpec};
/// use beatsim::processing::maps::range_axis;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let cfg = RadarConfig::new(w, AntennaArray::siso(), MimoScheme::Tdm,
///     FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
/// let ns = w.samples_per_chirp();
/// // Zero-padding by 2 halves the bin spacing, not the resolution.
/// let axis = range_axis(&cfg, 2 * ns).unwrap();
/// assert!((axis.step - w.range_resolution_m() / 2.0).abs() < 1e-12);
/// ```
pub fn range_axis(config: &RadarConfig, fft_len: usize) -> Result<LinearAxis, Error> {
    crate::error::nonzero("fft_len", fft_len)?;
    let w = config.waveform();
    Ok(LinearAxis {
        first: 0.0,
        step: w.range_resolution_m() * w.samples_per_chirp() as f64 / fft_len as f64,
        len: fft_len,
    })
}

/// Velocity axis of the decoded virtual channels' Doppler FFT of
/// `fft_len` points after [`fftshift`](beatsim_kernels::fft::fftshift), m/s:
/// index `i` is the signed bin `b = i − ⌊N_fft/2⌋` at `b·λ/(2·N_fft·T)`
/// with λ and the virtual chirp interval `T` of
/// [`RadarConfig::velocity`] (MIMO-aware). Positive is receding.
///
/// For the raw chirp train (every chirp of one receiver) use
/// [`velocity_axis_for`] with `config.waveform().velocity()`.
///
/// # Errors
/// [`Error::ZeroCount`] for `fft_len = 0`.
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Waveform, WaveformSpec};
/// use beatsim::processing::maps::velocity_axis;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let a = AntennaArray::ula(2, 4, w.wavelength_m()).unwrap();
/// let cfg = RadarConfig::new(w, a, MimoScheme::Tdm, FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
/// let n = cfg.virtual_shape().chirps;
/// let v = velocity_axis(&cfg, n).unwrap();
/// // Unpadded: the TDM virtual channels' FFT velocity grid.
/// assert!((v.value(0) - cfg.velocity().min_mps()).abs() < 1e-12);
/// assert!((v.value(n - 1) - cfg.velocity().max_mps()).abs() < 1e-12);
/// ```
pub fn velocity_axis(config: &RadarConfig, fft_len: usize) -> Result<LinearAxis, Error> {
    velocity_axis_for(&config.velocity(), fft_len)
}

/// Velocity axis of an fftshifted `fft_len`-point Doppler FFT over a chirp
/// train with the given figures; see [`velocity_axis`].
///
/// # Errors
/// [`Error::ZeroCount`] for `fft_len = 0`.
pub fn velocity_axis_for(figures: &VelocityFigures, fft_len: usize) -> Result<LinearAxis, Error> {
    crate::error::nonzero("fft_len", fft_len)?;
    let step = figures.wavelength_m / (2.0 * figures.interval_s * fft_len as f64);
    Ok(LinearAxis {
        first: -((fft_len / 2) as f64) * step,
        step,
        len: fft_len,
    })
}

/// Angle axis of the [angle FFT](super::angle_fft): linear in
/// `u_y = sin(az)·cos(el)` (the sine of the azimuth in the horizontal
/// plane), with degrees by `asin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleAxis {
    /// `u_y` of each index (unitless); outside `[−1, 1]` the index lies in
    /// the invisible region (element spacing below λ/2).
    pub sine: LinearAxis,
}

impl AngleAxis {
    /// Azimuth of index `index` for a target at zero elevation, degrees;
    /// NaN where `|u_y| > 1`.
    pub fn angle_deg(&self, index: usize) -> f64 {
        let s = self.sine.value(index);
        if s.abs() <= 1.0 {
            libm::asin(s).to_degrees()
        } else {
            f64::NAN
        }
    }

    /// Writes [`angle_deg`](Self::angle_deg) of every index into `out`.
    ///
    /// # Errors
    /// [`Error::BufferSize`] unless `out.len() == self.sine.len`.
    pub fn fill_deg(&self, out: &mut [f64]) -> Result<(), Error> {
        buffer_len("axis", self.sine.len, out.len())?;
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.angle_deg(i);
        }
        Ok(())
    }
}

/// Spacing `d` of the virtual array when it is a uniform line along y in
/// channel order (virtual offset of channel `c` = `c·d·ŷ` within 10⁻⁶·|d|),
/// m.
///
/// # Errors
/// [`Error::Inconsistent`] for fewer than two virtual channels or any
/// other geometry.
pub fn ula_spacing_m(config: &RadarConfig) -> Result<f64, Error> {
    let array = config.array();
    let not_ula = Error::Inconsistent {
        what: "the angle FFT needs a uniform linear virtual array along y in channel order",
    };
    let d = array.virtual_offset_m(1).ok_or(not_ula)?.y;
    if d == 0.0 {
        return Err(not_ula);
    }
    for c in 0..array.virtual_channels() {
        let o = array.virtual_offset_m(c).ok_or(not_ula)?;
        let dy = o.y - c as f64 * d;
        if libm::sqrt(o.x * o.x + dy * dy + o.z * o.z) > 1e-6 * d.abs() {
            return Err(not_ula);
        }
    }
    Ok(d)
}

/// Angle axis of an `fft_len`-point [angle FFT](super::angle_fft) over the
/// virtual ULA: index `i` is the signed bin `b = i − ⌊N_fft/2⌋` at
/// `u_y = b·λ_c/(N_fft·d)`, λ_c the wavelength at the centre of the ADC
/// window ([`Waveform::centre_frequency_hz`](crate::Waveform::centre_frequency_hz),
/// the carrier the array phases effectively see) and `d` the
/// [element spacing](ula_spacing_m). For the λ₀/2 ULA of
/// [`AntennaArray::ula`](crate::AntennaArray::ula) the step is
/// `(2/N_fft)·f₀/f_c`. Positive `u_y` is positive azimuth (towards +y).
///
/// # Errors
/// [`Error::ZeroCount`] for `fft_len = 0`; as [`ula_spacing_m`].
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, FrontEnd, FrontEndSpec, MimoScheme, RadarConfig, Waveform, WaveformSpec};
/// use beatsim::processing::maps::angle_axis;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let a = AntennaArray::ula(2, 4, w.wavelength_m()).unwrap();
/// let cfg = RadarConfig::new(w, a, MimoScheme::Tdm, FrontEnd::new(FrontEndSpec::default()).unwrap()).unwrap();
/// let axis = angle_axis(&cfg, 64).unwrap();
/// assert_eq!(axis.angle_deg(32), 0.0);
/// let step = 2.0 / 64.0 * w.start_frequency_hz() / w.centre_frequency_hz();
/// assert!((axis.sine.step - step).abs() < 1e-15);
/// ```
pub fn angle_axis(config: &RadarConfig, fft_len: usize) -> Result<AngleAxis, Error> {
    crate::error::nonzero("fft_len", fft_len)?;
    let d = ula_spacing_m(config)?;
    let w = config.waveform();
    let lambda = w.wave_speed_mps() / w.centre_frequency_hz();
    let step = lambda / (fft_len as f64 * d);
    Ok(AngleAxis {
        sine: LinearAxis {
            first: -((fft_len / 2) as f64) * step,
            step,
            len: fft_len,
        },
    })
}

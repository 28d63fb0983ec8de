//! The complete radar description: waveform, antenna array, MIMO scheme and
//! front end, validated together.

use crate::array::AntennaArray;
use crate::error::Error;
use crate::frontend::FrontEnd;
use crate::mimo::{CubeShape, MimoScheme};
use crate::waveform::{VelocityFigures, Waveform};

/// A validated radar configuration.
///
/// # Examples
/// ```
/// use beatsim::{AntennaArray, RadarConfig, Waveform, WaveformSpec};
/// use beatsim::frontend::{FrontEnd, FrontEndSpec};
/// use beatsim::mimo::MimoScheme;
/// let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
/// let a = AntennaArray::ula(2, 4, w.wavelength_m()).unwrap();
/// let fe = FrontEnd::new(FrontEndSpec::default()).unwrap();
/// let cfg = RadarConfig::new(w, a, MimoScheme::Tdm, fe).unwrap();
/// assert_eq!(cfg.virtual_shape().chirps, 16);
/// // TDM with 2 Tx halves the unambiguous velocity of every channel.
/// assert!((cfg.velocity().nyquist_speed_mps() - w.velocity().nyquist_speed_mps() / 2.0).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RadarConfig {
    waveform: Waveform,
    array: AntennaArray,
    mimo: MimoScheme,
    front_end: FrontEnd,
}

impl RadarConfig {
    /// Combines validated parts and checks them against each other.
    ///
    /// # Errors
    /// As [`MimoScheme::validate`] for the array size and chirp count.
    pub fn new(
        waveform: Waveform,
        array: AntennaArray,
        mimo: MimoScheme,
        front_end: FrontEnd,
    ) -> Result<Self, Error> {
        mimo.validate(array.num_tx(), waveform.chirps_per_frame())?;
        Ok(RadarConfig {
            waveform,
            array,
            mimo,
            front_end,
        })
    }

    /// The waveform.
    pub fn waveform(&self) -> &Waveform {
        &self.waveform
    }

    /// The antenna array.
    pub fn array(&self) -> &AntennaArray {
        &self.array
    }

    /// The MIMO scheme.
    pub fn mimo(&self) -> MimoScheme {
        self.mimo
    }

    /// The front end.
    pub fn front_end(&self) -> &FrontEnd {
        &self.front_end
    }

    /// Shape of the raw cube the ADCs deliver: L chirps × raw channels × Ns.
    pub fn raw_shape(&self) -> CubeShape {
        CubeShape {
            chirps: self.waveform.chirps_per_frame(),
            channels: self
                .mimo
                .raw_channels(self.array.num_tx(), self.array.num_rx()),
            samples: self.waveform.samples_per_chirp(),
        }
    }

    /// Shape of the decoded virtual cube: virtual chirps × M·N × Ns.
    pub fn virtual_shape(&self) -> CubeShape {
        CubeShape {
            chirps: self
                .mimo
                .virtual_chirps(self.array.num_tx(), self.waveform.chirps_per_frame()),
            channels: self.array.virtual_channels(),
            samples: self.waveform.samples_per_chirp(),
        }
    }

    /// Interval between the chirps of one virtual channel, s (M·Tp for
    /// TDM and CDM, Tp for FDM).
    pub fn virtual_chirp_interval_s(&self) -> f64 {
        self.mimo.virtual_interval_chirps(self.array.num_tx()) as f64
            * self.waveform.chirp_interval_s()
    }

    /// Doppler figures of the decoded virtual channels (resolution,
    /// unambiguous interval): the MIMO scheme's slow-time sampling, not the
    /// raw chirp train's.
    pub fn velocity(&self) -> VelocityFigures {
        VelocityFigures::new(
            self.waveform.wavelength_m(),
            self.virtual_chirp_interval_s(),
            self.virtual_shape().chirps,
        )
    }

    /// Start time of raw chirp `chirp` after the frame's reference time, s.
    pub fn chirp_start_s(&self, chirp: usize) -> f64 {
        chirp as f64 * self.waveform.chirp_interval_s()
    }

    /// Start time of the last chirp of the frame, s.
    pub fn last_chirp_start_s(&self) -> f64 {
        self.chirp_start_s(self.waveform.chirps_per_frame() - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frontend::FrontEndSpec;
    use crate::waveform::WaveformSpec;

    fn parts(num_tx: usize) -> (Waveform, AntennaArray, FrontEnd) {
        let w = Waveform::new(WaveformSpec::s2_table_2_1()).unwrap();
        let a = AntennaArray::ula(num_tx, 4, w.wavelength_m()).unwrap();
        (w, a, FrontEnd::new(FrontEndSpec::default()).unwrap())
    }

    #[test]
    fn fdm_keeps_every_chirp_and_has_one_raw_channel_per_pair() {
        let (w, a, fe) = parts(2);
        let c = RadarConfig::new(
            w,
            a,
            MimoScheme::Fdm {
                carrier_step_hz: 2e9,
            },
            fe,
        )
        .unwrap();
        assert_eq!(c.raw_shape().channels, 8);
        assert_eq!(c.virtual_shape().chirps, 32);
        assert_eq!(c.velocity(), w.velocity());
    }

    #[test]
    fn rejects_tdm_with_chirps_not_divisible_by_tx() {
        let (w, a, fe) = parts(3);
        assert!(matches!(
            RadarConfig::new(w, a, MimoScheme::Tdm, fe),
            Err(Error::ChirpsNotDivisible {
                chirps: 32,
                transmitters: 3
            })
        ));
    }
}

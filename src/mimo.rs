//! MIMO multiplexing schemes: which transmitters radiate in which chirp,
//! with which code or carrier, and how the receivers' data is decoded into
//! the virtual array.
//!
//! | scheme | raw channels | virtual chirps | virtual chirp interval | decoding |
//! |---|---|---|---|---|
//! | TDM (S1 eqs 9–11, 20–23) | N_rx | L/M | M·Tp | slot `l mod M` is Tx `l mod M` (eq 22) |
//! | DDM (S1 eq 26) | N_rx | L/M | M·Tp | block code, generalising eqs 32–33 |
//! | BPM (S1 eqs 27–28) | N_rx | L/M | M·Tp | block code (Hadamard) |
//! | FDM (S1 eqs 34–39) | M·N_rx | L | Tp | none: one dechirp stream per Tx |
//!
//! CDM decoding assumes the channel is constant over the M chirps of a code
//! block. A target moving at range rate v rotates by φ = 2π·(2v/λ)·Tp per
//! chirp, which leaks every Tx into every other decoded channel; see
//! [`MimoScheme::cdm_crosstalk`] and [`MimoScheme::cdm_crosstalk_bound`].
//! The decoded channels also hold only L/M chirps at M·Tp, so the
//! unambiguous velocity is divided by M. Neither limit is hidden.

use num_complex::Complex;
use num_traits::Float;

use crate::error::{Error, buffer_len, positive};

/// How the transmitters share the chirp sequence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MimoScheme {
    /// Time division: in each block of M chirps, Tx `m` radiates in slot `m`.
    Tdm,
    /// Doppler division: all Tx radiate every chirp; on chirp `l` the beat of
    /// Tx `m` carries `exp(+j2π·m·l/M)` (S1 eq 26), so under the dechirp
    /// convention `ref · conj(received)` Tx `m` radiates `exp(−j2π·m·l/M)`.
    /// In the raw slow-time spectrum Tx `m` sits `m·L/M` bins above the
    /// target's Doppler bin.
    Ddm,
    /// Binary phase: all Tx radiate every chirp, Tx `m` with sign
    /// `H[m][l mod M]` of the Sylvester–Hadamard matrix (S1 eqs 27–28);
    /// M must be a power of two.
    Bpm,
    /// Frequency division: all Tx radiate every chirp, Tx `m` with its
    /// carrier offset by `m·carrier_step_hz` (S1 eq 35 uses the bandwidth B),
    /// each dechirped by its own reference.
    Fdm {
        /// Carrier offset between consecutive transmitters, Hz.
        carrier_step_hz: f64,
    },
}

impl MimoScheme {
    /// Checks the scheme against the array size and chirp count.
    ///
    /// # Errors
    /// [`Error::ChirpsNotDivisible`] for TDM/DDM/BPM when L is not a multiple
    /// of M; [`Error::NotPowerOfTwo`] for BPM; [`Error::NotPositive`] /
    /// [`Error::NotFinite`] for a bad FDM step (a single-Tx FDM may use 0).
    pub fn validate(&self, num_tx: usize, chirps_per_frame: usize) -> Result<(), Error> {
        match *self {
            MimoScheme::Tdm | MimoScheme::Ddm | MimoScheme::Bpm => {
                if chirps_per_frame % num_tx != 0 {
                    return Err(Error::ChirpsNotDivisible {
                        chirps: chirps_per_frame,
                        transmitters: num_tx,
                    });
                }
                if *self == MimoScheme::Bpm && !num_tx.is_power_of_two() {
                    return Err(Error::NotPowerOfTwo {
                        parameter: "number of transmitters (BPM)",
                        value: num_tx,
                    });
                }
            }
            MimoScheme::Fdm { carrier_step_hz } => {
                if num_tx > 1 {
                    positive("carrier_step_hz", carrier_step_hz)?;
                } else {
                    crate::error::non_negative("carrier_step_hz", carrier_step_hz)?;
                }
            }
        }
        Ok(())
    }

    /// True for the code-division schemes (DDM, BPM).
    pub fn is_cdm(&self) -> bool {
        matches!(self, MimoScheme::Ddm | MimoScheme::Bpm)
    }

    /// Raw channels per chirp delivered by the front end.
    pub fn raw_channels(&self, num_tx: usize, num_rx: usize) -> usize {
        match self {
            MimoScheme::Fdm { .. } => num_tx * num_rx,
            _ => num_rx,
        }
    }

    /// Chirps per virtual channel after decoding.
    pub fn virtual_chirps(&self, num_tx: usize, chirps_per_frame: usize) -> usize {
        match self {
            MimoScheme::Fdm { .. } => chirps_per_frame,
            _ => chirps_per_frame / num_tx,
        }
    }

    /// Interval between consecutive chirps of one virtual channel, in units
    /// of the chirp interval Tp.
    pub fn virtual_interval_chirps(&self, num_tx: usize) -> usize {
        match self {
            MimoScheme::Fdm { .. } => 1,
            _ => num_tx,
        }
    }

    /// Carrier offset of transmitter `tx`, Hz (non-zero only for FDM).
    pub fn carrier_offset_hz(&self, tx: usize) -> f64 {
        match *self {
            MimoScheme::Fdm { carrier_step_hz } => tx as f64 * carrier_step_hz,
            _ => 0.0,
        }
    }

    /// Complex weight of Tx `tx` on chirp `chirp` (M = `num_tx`) as it
    /// appears in the dechirped beat: TDM 1 in its slot and 0 elsewhere, DDM
    /// `exp(j2π·tx·chirp/M)` (the transmitter radiates its conjugate), BPM
    /// ±1, FDM 1.
    pub fn code(&self, tx: usize, chirp: usize, num_tx: usize) -> Complex<f64> {
        let k = chirp % num_tx;
        match self {
            MimoScheme::Tdm => {
                if k == tx {
                    Complex::new(1.0, 0.0)
                } else {
                    Complex::new(0.0, 0.0)
                }
            }
            MimoScheme::Ddm => {
                // Exact integer reduction of the phase m·l/M before the trig call.
                let turns = ((tx * k) % num_tx) as f64 / num_tx as f64;
                let (s, c) = libm::sincos(core::f64::consts::TAU * turns);
                Complex::new(c, s)
            }
            MimoScheme::Bpm => Complex::new(hadamard_sign(tx, k), 0.0),
            MimoScheme::Fdm { .. } => Complex::new(1.0, 0.0),
        }
    }

    /// CDM crosstalk coefficient `C[m][m']`: the decoded channel `m` holds
    /// `Σ_m' C[m][m']·h_m'` when the true Tx→Rx channels `h_m'` rotate by
    /// `phase_per_chirp_rad` from one chirp to the next (φ = 2π·(2v/λ)·Tp):
    /// `C[m][m'] = (1/M) Σ_k conj(w[m][k]) w[m'][k] e^{jkφ}`. Without motion
    /// `C` is the identity. Returns 0 for non-CDM schemes off the diagonal
    /// and 1 on it.
    pub fn cdm_crosstalk(
        &self,
        m: usize,
        m_prime: usize,
        num_tx: usize,
        phase_per_chirp_rad: f64,
    ) -> Complex<f64> {
        if !self.is_cdm() {
            return Complex::new(if m == m_prime { 1.0 } else { 0.0 }, 0.0);
        }
        let mut acc = Complex::new(0.0, 0.0);
        for k in 0..num_tx {
            let (s, c) = libm::sincos(k as f64 * phase_per_chirp_rad);
            acc +=
                self.code(m, k, num_tx).conj() * self.code(m_prime, k, num_tx) * Complex::new(c, s);
        }
        acc / num_tx as f64
    }

    /// Upper bound on every CDM decoding error coefficient, `|C[m][m']|` for
    /// m ≠ m' and `|C[m][m] − 1|`: `(1/M) Σ_k |e^{jkφ} − 1| ≤ (M − 1)·|φ|/2`.
    /// Zero for TDM and FDM, whose decoding is exact.
    pub fn cdm_crosstalk_bound(&self, num_tx: usize, phase_per_chirp_rad: f64) -> f64 {
        if !self.is_cdm() {
            return 0.0;
        }
        (num_tx as f64 - 1.0) * libm::fabs(phase_per_chirp_rad) / 2.0
    }
}

/// Sign of the Sylvester–Hadamard matrix entry `H[row][col]` =
/// (−1)^popcount(row & col), which equals S1 eq 27's Kronecker construction.
pub fn hadamard_sign(row: usize, col: usize) -> f64 {
    if (row & col).count_ones() % 2 == 0 {
        1.0
    } else {
        -1.0
    }
}

/// Shape of a cube stored chirp-major: `[chirp][channel][sample]`, the
/// order an ADC delivers (per chirp, each receiver's samples contiguous).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct CubeShape {
    /// Chirps (slow time).
    pub chirps: usize,
    /// Channels (receivers or virtual channels).
    pub channels: usize,
    /// Samples per chirp (fast time).
    pub samples: usize,
}

impl CubeShape {
    /// Number of complex elements, saturating at `usize::MAX` (a length no
    /// buffer has, so a length check against it fails rather than wraps);
    /// [`checked_len`](Self::checked_len) tells overflow apart.
    ///
    /// # Examples
    /// ```
    /// use beatsim::mimo::CubeShape;
    /// let huge = CubeShape { chirps: 1 << 32, channels: 1, samples: 1 << 32 };
    /// assert_eq!(huge.len(), usize::MAX);
    /// assert_eq!(huge.checked_len(), None);
    /// assert_eq!(CubeShape { chirps: 2, channels: 3, samples: 4 }.checked_len(), Some(24));
    /// ```
    pub fn len(&self) -> usize {
        self.checked_len().unwrap_or(usize::MAX)
    }

    /// Number of complex elements, `None` if `chirps·channels·samples`
    /// overflows `usize`.
    pub fn checked_len(&self) -> Option<usize> {
        self.chirps
            .checked_mul(self.channels)?
            .checked_mul(self.samples)
    }

    /// True when the cube holds no element.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Linear index of `(chirp, channel, sample)`.
    pub fn index(&self, chirp: usize, channel: usize, sample: usize) -> usize {
        (chirp * self.channels + channel) * self.samples + sample
    }
}

/// Options for decoding raw data into virtual channels.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum TdmCompensation {
    /// Leave the Doppler phase between TDM slots in the data, as a real
    /// radar's raw decode does.
    #[default]
    None,
    /// Remove the phase `2π·(2v/λ)·m·Tp` a target at this range rate
    /// accumulates between slot 0 and slot `m`, with λ the start wavelength.
    RangeRate {
        /// Assumed range rate, m/s.
        range_rate_mps: f64,
    },
}

/// Decodes a raw cube (`[chirp][raw channel][sample]`) into the virtual
/// cube (`[virtual chirp][tx·N_rx + rx][sample]`).
///
/// `wavelength_m` and `chirp_interval_s` are only used by
/// [`TdmCompensation::RangeRate`].
///
/// # Errors
/// [`Error::BufferSize`] when a buffer does not match the shapes implied by
/// `scheme`, `num_tx`, `num_rx`, `chirps`, `samples`;
/// [`Error::ChirpsNotDivisible`] etc. as [`MimoScheme::validate`].
///
/// # Examples
/// ```
/// use beatsim::mimo::{decode, MimoScheme, TdmCompensation};
/// use num_complex::Complex;
/// // 2 Tx, 1 Rx, 2 chirps, 1 sample: TDM puts chirp 0 in channel 0, chirp 1 in channel 1.
/// let raw = [Complex::new(1.0, 0.0), Complex::new(2.0, 0.0)];
/// let mut virt = [Complex::new(0.0, 0.0); 2];
/// decode(MimoScheme::Tdm, 2, 1, 2, 1, &raw, &mut virt, TdmCompensation::None, 0.004, 1e-4).unwrap();
/// assert_eq!(virt[1].re, 2.0);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn decode<F: Float>(
    scheme: MimoScheme,
    num_tx: usize,
    num_rx: usize,
    chirps: usize,
    samples: usize,
    raw: &[Complex<F>],
    virtual_cube: &mut [Complex<F>],
    compensation: TdmCompensation,
    wavelength_m: f64,
    chirp_interval_s: f64,
) -> Result<(), Error> {
    scheme.validate(num_tx, chirps)?;
    let raw_shape = CubeShape {
        chirps,
        channels: scheme.raw_channels(num_tx, num_rx),
        samples,
    };
    let virt_shape = CubeShape {
        chirps: scheme.virtual_chirps(num_tx, chirps),
        channels: num_tx * num_rx,
        samples,
    };
    buffer_len("raw cube", raw_shape.len(), raw.len())?;
    buffer_len("virtual cube", virt_shape.len(), virtual_cube.len())?;
    let cast = |x: f64| F::from(x).unwrap_or_else(F::zero);
    match scheme {
        MimoScheme::Fdm { .. } => virtual_cube.copy_from_slice(raw),
        MimoScheme::Tdm => {
            for m in 0..num_tx {
                let rot = match compensation {
                    TdmCompensation::None => Complex::new(F::one(), F::zero()),
                    TdmCompensation::RangeRate { range_rate_mps } => {
                        let phase = -core::f64::consts::TAU * 2.0 * range_rate_mps / wavelength_m
                            * m as f64
                            * chirp_interval_s;
                        let (s, c) = libm::sincos(phase);
                        Complex::new(cast(c), cast(s))
                    }
                };
                for lv in 0..virt_shape.chirps {
                    for n in 0..num_rx {
                        let src = raw_shape.index(lv * num_tx + m, n, 0);
                        let dst = virt_shape.index(lv, m * num_rx + n, 0);
                        for s in 0..samples {
                            virtual_cube[dst + s] = raw[src + s] * rot;
                        }
                    }
                }
            }
        }
        MimoScheme::Ddm | MimoScheme::Bpm => {
            let inv_m = cast(1.0 / num_tx as f64);
            for lv in 0..virt_shape.chirps {
                for m in 0..num_tx {
                    for n in 0..num_rx {
                        let dst = virt_shape.index(lv, m * num_rx + n, 0);
                        virtual_cube[dst..dst + samples].fill(Complex::new(F::zero(), F::zero()));
                        for k in 0..num_tx {
                            let w = scheme.code(m, k, num_tx).conj();
                            let w = Complex::new(cast(w.re) * inv_m, cast(w.im) * inv_m);
                            let src = raw_shape.index(lv * num_tx + k, n, 0);
                            for s in 0..samples {
                                virtual_cube[dst + s] = virtual_cube[dst + s] + raw[src + s] * w;
                            }
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hadamard_rows_are_orthogonal() {
        for order in [2usize, 4, 8] {
            for a in 0..order {
                for b in 0..order {
                    let dot: f64 = (0..order)
                        .map(|k| hadamard_sign(a, k) * hadamard_sign(b, k))
                        .sum();
                    assert_eq!(dot, if a == b { order as f64 } else { 0.0 });
                }
            }
        }
        // S1 eq 28.
        assert_eq!(hadamard_sign(1, 1), -1.0);
        assert_eq!(hadamard_sign(0, 1), 1.0);
    }

    #[test]
    fn two_tx_ddm_and_bpm_share_their_code() {
        // S1 Appendix B: "the two-Tx DDM and two-Tx BPM share the same code".
        for m in 0..2 {
            for l in 0..6 {
                let d = MimoScheme::Ddm.code(m, l, 2);
                let b = MimoScheme::Bpm.code(m, l, 2);
                assert!((d - b).norm() < 1e-15);
            }
        }
    }

    #[test]
    fn crosstalk_is_identity_without_motion_and_bounded_with_it() {
        for scheme in [MimoScheme::Ddm, MimoScheme::Bpm] {
            for m in 0..4 {
                for mp in 0..4 {
                    let c = scheme.cdm_crosstalk(m, mp, 4, 0.0);
                    let expect = if m == mp { 1.0 } else { 0.0 };
                    assert!((c - Complex::new(expect, 0.0)).norm() < 1e-12);
                    for phi in [0.01, 0.3, -1.0] {
                        let c = scheme.cdm_crosstalk(m, mp, 4, phi);
                        let err = (c - Complex::new(expect, 0.0)).norm();
                        assert!(err <= scheme.cdm_crosstalk_bound(4, phi) + 1e-12, "{err}");
                    }
                }
            }
        }
        // Two Tx: |C[0][1]| = |sin(φ/2)| exactly.
        let phi = 0.7;
        let c = MimoScheme::Ddm.cdm_crosstalk(0, 1, 2, phi).norm();
        assert!((c - libm::sin(phi / 2.0).abs()).abs() < 1e-12);
    }

    #[test]
    fn rejects_tdm_chirps_not_divisible() {
        assert_eq!(
            MimoScheme::Tdm.validate(3, 128),
            Err(Error::ChirpsNotDivisible {
                chirps: 128,
                transmitters: 3
            })
        );
    }

    #[test]
    fn rejects_bpm_with_three_tx() {
        assert!(matches!(
            MimoScheme::Bpm.validate(3, 12),
            Err(Error::NotPowerOfTwo { .. })
        ));
    }

    #[test]
    fn rejects_fdm_zero_step_with_two_tx() {
        assert!(matches!(
            MimoScheme::Fdm {
                carrier_step_hz: 0.0
            }
            .validate(2, 8),
            Err(Error::NotPositive { .. })
        ));
    }

    #[test]
    fn decode_rejects_wrong_buffer_sizes() {
        let raw = [Complex::new(0.0f64, 0.0); 8];
        let mut virt = [Complex::new(0.0f64, 0.0); 7];
        assert!(matches!(
            decode(
                MimoScheme::Tdm,
                2,
                2,
                2,
                2,
                &raw,
                &mut virt,
                TdmCompensation::None,
                1.0,
                1.0
            ),
            Err(Error::BufferSize { .. })
        ));
    }

    #[test]
    fn bpm_decode_inverts_the_code_exactly_for_static_channels() {
        // 4 Tx, 1 Rx, 4 chirps (one block), 1 sample; channel h_m = m + 1 + j.
        let h: [Complex<f64>; 4] = core::array::from_fn(|m| Complex::new(m as f64 + 1.0, 1.0));
        let raw: [Complex<f64>; 4] =
            core::array::from_fn(|l| (0..4).map(|m| MimoScheme::Bpm.code(m, l, 4) * h[m]).sum());
        let mut virt = [Complex::new(0.0, 0.0); 4];
        decode(
            MimoScheme::Bpm,
            4,
            1,
            4,
            1,
            &raw,
            &mut virt,
            TdmCompensation::None,
            1.0,
            1.0,
        )
        .unwrap();
        for m in 0..4 {
            assert!((virt[m] - h[m]).norm() < 1e-12);
        }
    }
}

//! ADC quantization and the TI DCA1000 capture layout (`adc.bin`).
//!
//! # Quantization
//! Each rail (I and Q) of a sample `x` (volts at the ADC) becomes the code
//! `round(x / LSB)` clamped to `[−2^(b−1), 2^(b−1) − 1]`, with
//! `LSB = full_scale_v / 2^(b−1)`; a sample is *clipped* when either rail
//! hit a limit. Codes are stored as int16 whatever `b` (as the DCA1000 does
//! for 12- and 14-bit captures: sign-extended to 16 bits).
//!
//! # Dither (`radar.adc.dither = true`)
//! Before rounding, each rail gets `d·LSB` with `d = u₁ + u₂ − 1`, `u₁`,
//! `u₂` independent and uniform on `[0, 1)`: triangular (TPDF) dither on
//! `(−1, 1)` LSB, variance LSB²/6. It makes the mean and variance of the
//! quantization error independent of the signal, so an undithered ADC's
//! harmonic spurs (with `noise = false`, codes that repeat chirp after
//! chirp) spread into a noise floor. The uniforms are SplitMix64 outputs
//! (top 53 bits) from a state seeded with the run's seed and the frame
//! index ([`Dither::new`]): deterministic with the seed.
//!
//! # Layout (xWR16xx complex capture through the DCA1000, two LVDS lanes)
//! Little-endian int16; frames, then chirps in time order, then receivers
//! (raw channels) with each receiver's `Ns` samples contiguous. Within a
//! receiver the samples go in pairs on the two lanes, stored
//! `I0 I1 Q0 Q1 I2 I3 Q2 Q3 …` (TI's `readDCA1000` reads it as
//! `LVDS(1:2:end) = d(1,:) + j·d(3,:)`, `LVDS(2:2:end) = d(2,:) + j·d(4,:)`
//! of the 4-row reshape). `Ns` must be even.

use num_complex::Complex32;

/// The ADC's resolution and scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantizer {
    /// Bits, 2 to 16.
    pub bits: u32,
    /// One LSB, V.
    pub lsb_v: f64,
}

impl Quantizer {
    /// The code of one rail and whether it clipped.
    pub fn code(&self, x: f32) -> (i16, bool) {
        self.code_dithered(x, 0.0)
    }

    /// The voltage of a code.
    pub fn volts(&self, code: i16) -> f32 {
        (code as f64 * self.lsb_v) as f32
    }

    /// The code of one rail with `dither_lsb` added before rounding, and
    /// whether it clipped.
    pub fn code_dithered(&self, x: f32, dither_lsb: f64) -> (i16, bool) {
        let half = (1i32 << (self.bits - 1)) as f64;
        let q = (x as f64 / self.lsb_v + dither_lsb).round();
        if q < -half {
            (-half as i16, true)
        } else if q > half - 1.0 {
            ((half - 1.0) as i16, true)
        } else {
            (q as i16, false)
        }
    }

    /// Quantizes `cube` into `codes` (I, Q interleaved per sample) and
    /// returns the number of clipped samples; with `dither`, each rail gets
    /// its triangular dither first.
    pub fn quantize(
        &self,
        cube: &[Complex32],
        codes: &mut Vec<[i16; 2]>,
        mut dither: Option<&mut Dither>,
    ) -> u64 {
        let mut clipped = 0;
        codes.clear();
        codes.extend(cube.iter().map(|x| {
            let ((i, ci), (q, cq)) = match dither.as_deref_mut() {
                Some(d) => (
                    self.code_dithered(x.re, d.next_lsb()),
                    self.code_dithered(x.im, d.next_lsb()),
                ),
                None => (self.code(x.re), self.code(x.im)),
            };
            clipped += u64::from(ci || cq);
            [i, q]
        }));
        clipped
    }
}

/// The triangular dither generator of one frame (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Dither {
    state: u64,
}

impl Dither {
    /// The generator of frame `frame` of a run with seed `seed`: SplitMix64
    /// from `seed ⊕ (frame + 1)·0x9E3779B97F4A7C15 ⊕ 0xD1B54A32D192ED03`.
    pub fn new(seed: u64, frame: u64) -> Self {
        Dither {
            state: seed
                ^ frame.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15)
                ^ 0xD1B5_4A32_D192_ED03,
        }
    }

    /// The next SplitMix64 output.
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform deviate on `[0, 1)` (53 bits).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// One triangular deviate on `(−1, 1)`, LSB.
    pub fn next_lsb(&mut self) -> f64 {
        self.uniform() + self.uniform() - 1.0
    }
}

/// Appends the samples of one frame (`[chirp][rx][sample]` codes) in the
/// DCA1000 layout to `out`.
///
/// # Errors
/// A message when `samples` is odd or the codes do not fill whole rows.
pub fn write_dca1000(codes: &[[i16; 2]], samples: usize, out: &mut Vec<u8>) -> Result<(), String> {
    if samples % 2 != 0 || samples == 0 || codes.len() % samples != 0 {
        return Err(format!(
            "DCA1000 layout needs whole rows of an even sample count, got {samples}"
        ));
    }
    out.reserve(codes.len() * 4);
    for row in codes.chunks_exact(samples) {
        for pair in row.chunks_exact(2) {
            for v in [pair[0][0], pair[1][0], pair[0][1], pair[1][1]] {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
    }
    Ok(())
}

/// Reads a DCA1000 complex two-lane capture back into `[I, Q]` codes in
/// `[frame][chirp][rx][sample]` order: the inverse of [`write_dca1000`],
/// written from TI's description of the layout.
///
/// # Errors
/// A message when the byte count is not a whole number of rows.
pub fn read_dca1000(bytes: &[u8], samples: usize) -> Result<Vec<[i16; 2]>, String> {
    if samples % 2 != 0 || samples == 0 || bytes.len() % (4 * samples) != 0 {
        return Err(format!(
            "{} bytes are not whole rows of {samples} complex int16 samples",
            bytes.len()
        ));
    }
    let words: Vec<i16> = bytes
        .chunks_exact(2)
        .map(|b| i16::from_le_bytes([b[0], b[1]]))
        .collect();
    let mut out = Vec::with_capacity(words.len() / 2);
    for quad in words.chunks_exact(4) {
        out.push([quad[0], quad[2]]);
        out.push([quad[1], quad[3]]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantizer_rounds_saturates_and_counts_clipping() {
        let q = Quantizer {
            bits: 4,
            lsb_v: 0.5,
        };
        assert_eq!(q.code(1.24), (2, false));
        assert_eq!(q.code(-1.26), (-3, false));
        assert_eq!(q.code(3.5), (7, false));
        assert_eq!(q.code(3.8), (7, true));
        assert_eq!(q.code(-4.0), (-8, false));
        assert_eq!(q.code(-4.3), (-8, true));
        let mut codes = Vec::new();
        let n = q.quantize(
            &[Complex32::new(0.0, 10.0), Complex32::new(0.1, 0.2)],
            &mut codes,
            None,
        );
        assert_eq!(n, 1);
        assert_eq!(codes, vec![[0, 7], [0, 0]]);
    }

    #[test]
    fn dither_is_triangular_on_one_lsb_and_repeats_with_the_seed() {
        let mut d = Dither::new(7, 3);
        let n = 200_000;
        let draws: Vec<f64> = (0..n).map(|_| d.next_lsb()).collect();
        assert!(draws.iter().all(|x| (-1.0..1.0).contains(x)));
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // TPDF on (−1, 1): mean 0, variance 1/6; 5 sigma of the estimates.
        assert!(mean.abs() < 5.0 * (1.0 / 6.0 / n as f64).sqrt(), "{mean}");
        assert!((var - 1.0 / 6.0).abs() < 5.0 * 0.0004, "{var}");
        // Triangular: |x| < 1/2 holds 3/4 of the mass (uniform: 1/2).
        let inner = draws.iter().filter(|x| x.abs() < 0.5).count() as f64 / n as f64;
        assert!((inner - 0.75).abs() < 0.005, "{inner}");
        let mut again = Dither::new(7, 3);
        assert_eq!(again.next_lsb(), draws[0]);
        assert_ne!(Dither::new(7, 4).next_lsb(), draws[0]);
    }

    #[test]
    fn dither_linearises_a_tone_below_one_lsb() {
        // A constant 0.3 LSB: undithered it is always code 0 (error 0.3 LSB);
        // dithered, the codes average to 0.3.
        let q = Quantizer {
            bits: 8,
            lsb_v: 1.0,
        };
        let cube = vec![Complex32::new(0.3, -0.3); 100_000];
        let mut codes = Vec::new();
        q.quantize(&cube, &mut codes, None);
        assert!(codes.iter().all(|c| *c == [0, 0]));
        let mut d = Dither::new(1, 0);
        q.quantize(&cube, &mut codes, Some(&mut d));
        let mean = codes.iter().map(|c| c[0] as f64).sum::<f64>() / codes.len() as f64;
        assert!((mean - 0.3).abs() < 0.01, "{mean}");
    }

    #[test]
    fn layout_puts_lane_pairs_as_i0_i1_q0_q1() {
        let codes = [[1, -1], [2, -2], [3, -3], [4, -4]];
        let mut bytes = Vec::new();
        write_dca1000(&codes, 4, &mut bytes).unwrap();
        let words: Vec<i16> = bytes
            .chunks_exact(2)
            .map(|b| i16::from_le_bytes([b[0], b[1]]))
            .collect();
        assert_eq!(words, vec![1, 2, -1, -2, 3, 4, -3, -4]);
        assert_eq!(read_dca1000(&bytes, 4).unwrap(), codes.to_vec());
        assert!(write_dca1000(&codes, 3, &mut bytes).is_err());
    }
}

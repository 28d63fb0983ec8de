//! The plots' colour map: five anchor colours of increasing lightness
//! (night blue, violet, crimson, amber, pale yellow), linearly
//! interpolated in RGB, so dB levels read as brightness even in greyscale.

const ANCHORS: [[f32; 3]; 5] = [
    [10.0, 8.0, 40.0],
    [72.0, 22.0, 122.0],
    [182.0, 52.0, 92.0],
    [245.0, 142.0, 42.0],
    [252.0, 246.0, 162.0],
];

/// The colour of `t ∈ [0, 1]` (clamped; NaN is the darkest colour).
pub fn color(t: f32) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (ANCHORS.len() - 1) as f32;
    let i = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |k: usize| (a[k] + (b[k] - a[k]) * f).round() as u8;
    [mix(0), mix(1), mix(2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_monotone_lightness() {
        assert_eq!(color(0.0), [10, 8, 40]);
        assert_eq!(color(1.0), [252, 246, 162]);
        assert_eq!(color(f32::NAN), color(-3.0));
        let luma = |c: [u8; 3]| 0.299 * c[0] as f32 + 0.587 * c[1] as f32 + 0.114 * c[2] as f32;
        let mut last = -1.0;
        for i in 0..=100 {
            let l = luma(color(i as f32 / 100.0));
            assert!(l > last, "lightness must grow at {i}");
            last = l;
        }
    }
}

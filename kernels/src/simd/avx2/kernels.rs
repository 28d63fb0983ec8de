//! The kernel bodies compiled on AVX2 lane types (entered only through the
//! `#[target_feature]` entry points of [`super`]).

#[path = "lanes.rs"]
mod lanes;

#[path = "../body/factored.rs"]
pub(super) mod factored;
#[path = "../body/noise.rs"]
pub(super) mod noise;
#[path = "../body/oscillator.rs"]
pub(super) mod oscillator;
#[path = "../body/resonator.rs"]
pub(super) mod resonator;
#[path = "../body/spread.rs"]
pub(super) mod spread;
#[path = "../body/tone.rs"]
mod tone;

pub(super) use tone::{
    accumulate_tones_from, sincos_turns_fixed_slice, sincos_turns_slice, tones_to_tiled,
};
use tone::{load8, store8};
